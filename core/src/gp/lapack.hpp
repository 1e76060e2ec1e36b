#pragma once
/// \file
/// Private: the BLAS and LAPACK routines core needs, through OpenBLAS (single-threaded: auf runs
/// its independent GP tasks in parallel itself): the GP's factorisation and inverse, and the
/// localizers' matrix products (OpenBLAS picks the CPU's widest kernels at run time, which the
/// portable build of Eigen's own product cannot).

#include <Eigen/Core>

namespace auf::gp::detail {

/// Replaces the lower triangle of the symmetric positive-definite `a` by its Cholesky factor L
/// (dpotrf). Returns false when `a` is not positive definite.
bool CholeskyInPlace(Eigen::MatrixXd& a);

/// From a Cholesky factor in the lower triangle (CholeskyInPlace), the inverse (as dpotri: a
/// blocked triangular inverse, then dlauum), mirrored so `a` holds the full matrix.
void InverseFromCholesky(Eigen::MatrixXd& a);
/// The same without the mirroring: only the lower triangle of `a` holds the inverse.
void InverseLowerFromCholesky(Eigen::MatrixXd& a);

/// From a Cholesky factor L in the lower triangle (CholeskyInPlace), W = L^-1 in the lower
/// triangle and zeros above it, so that the inverse is W^T W (a third less work than the inverse
/// itself, for callers that need only some of its columns and its diagonal).
void InvertLowerTriangular(Eigen::MatrixXd& a);

/// b = L^-1 b for the lower-triangular factor L in the lower triangle of `l` (dtrsm).
void SolveLowerInPlace(const Eigen::MatrixXd& l, Eigen::MatrixXd& b);
/// The same in single precision (strsm), twice as fast.
void SolveLowerInPlace(const Eigen::MatrixXf& l, Eigen::MatrixXf& b);

/// c = alpha a b + beta c (dgemm). \pre the shapes agree; c is resized when beta == 0.
void MultiplyAdd(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& c, double alpha, double beta);

}  // namespace auf::gp::detail
