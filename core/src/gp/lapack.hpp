#pragma once
/// \file
/// Private: the two LAPACK routines the GP needs, through OpenBLAS (single-threaded: auf runs
/// its independent GP tasks in parallel itself).

#include <Eigen/Core>

namespace auf::gp::detail {

/// Replaces the lower triangle of the symmetric positive-definite `a` by its Cholesky factor L
/// (dpotrf). Returns false when `a` is not positive definite.
bool CholeskyInPlace(Eigen::MatrixXd& a);

/// From a Cholesky factor in the lower triangle (CholeskyInPlace), the lower triangle of the
/// inverse (dpotri); the upper triangle is then mirrored so `a` holds the full inverse.
void InverseFromCholesky(Eigen::MatrixXd& a);

}  // namespace auf::gp::detail
