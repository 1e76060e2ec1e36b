#pragma once
/// \file
/// Private: the GP's exp-heavy inner loops on plain arrays, in a translation unit of their own
/// that the build may compile for the machine's vector unit (AUF_NATIVE: -march=native, so
/// AVX2 / AVX-512 with FMA). Only pointers and scalars cross this interface, never an Eigen
/// object: Eigen's alignment of fixed-size members and heap blocks follows the instruction set a
/// translation unit is built for, and the rest of auf (and Debian's PCL) is built for baseline
/// x86-64, so an Eigen object built on one side and used or freed on the other would not agree.

#include <cstddef>

namespace auf::gp::detail {

/// k[i] = sf2 exp(-c d2[i]) and a[i] = k[i] d2[i] s for i < len: a squared-exponential kernel
/// column from squared distances, and its derivative with respect to log l (c = 1 / 2l^2,
/// s = 1 / l^2). `a` may be null (then only k).
void SeKernelFromSquares(const double* d2, std::ptrdiff_t len, double sf2, double c, double s, double* k, double* a);

/// out[i] = scale exp(-c ((x[i] - px)^2 + (y[i] - py)^2)) for i < len.
void SeKernelToPoint(const double* x, const double* y, std::ptrdiff_t len, double px, double py, double scale, double c,
                     double* out);

/// out[i] = scale exp(-c (v[i] - p)^2) for i < len (one factor of a separable kernel).
void SeKernel1d(const double* v, std::ptrdiff_t len, double p, double scale, double c, double* out);

/// The sum of a[i] b[i] for i < len.
double Dot(const double* a, const double* b, std::ptrdiff_t len);

/// out[i] = a[i] b[i] for i < len.
void Multiply(const double* a, const double* b, std::ptrdiff_t len, double* out);

}  // namespace auf::gp::detail
