#include "gp/lapack.hpp"

#include <algorithm>
#include <cstddef>
#include <mutex>

#include "auf/core/error.hpp"

extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dtrtri_(const char* uplo, const char* diag, const int* n, double* a, const int* lda, int* info);
void dlauum_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dtrmm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c, const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
void strsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const float* alpha, const float* a, const int* lda, float* b, const int* ldb);
void openblas_set_num_threads(int threads);
}

namespace auf::gp::detail {

namespace {
void SingleThreaded() {
  static std::once_flag once;
  std::call_once(once, [] { openblas_set_num_threads(1); });
}
}  // namespace

bool CholeskyInPlace(Eigen::MatrixXd& a) {
  SingleThreaded();
  AUF_CHECK(a.rows() == a.cols()) << "Cholesky of a " << a.rows() << " x " << a.cols() << " matrix";
  const int n = static_cast<int>(a.rows());
  if (n == 0) return true;
  int info = 0;
  dpotrf_("L", &n, a.data(), &n, &info);
  return info == 0;
}

namespace {

// Inverts the lower-triangular n x n block at `a` in place, by halves:
//   [A 0; B C]^-1 = [A^-1 0; -C^-1 B A^-1 C^-1],
// two triangular products per level. OpenBLAS's dtrtri works column by column with
// matrix-vector products, which on this machine kind made it the GP's slowest step; this form
// is all matrix-matrix work and takes about half the time (measured at 64-750 rows). The
// recursion stops at 16 rows: with 48, a 64-row block ended in two 32-row dtrtri calls, and the
// factor-and-invert of 50-150 rows took 4-13 % longer.
void InvertLowerInPlace(double* a, int n, int lda) {
  constexpr int kDirect = 16;
  if (n <= kDirect) {
    int info = 0;
    dtrtri_("L", "N", &n, a, &lda, &info);
    AUF_CHECK(info == 0) << "dtrtri failed (" << info << ") on a factor that dpotrf accepted";
    return;
  }
  const int n1 = n / 2, n2 = n - n1;
  double* top = a;
  double* below = a + n1;
  double* bottom = a + n1 + static_cast<std::ptrdiff_t>(n1) * lda;
  InvertLowerInPlace(top, n1, lda);
  InvertLowerInPlace(bottom, n2, lda);
  const double one = 1.0, minus_one = -1.0;
  dtrmm_("R", "L", "N", "N", &n2, &n1, &one, top, &lda, below, &lda);
  dtrmm_("L", "L", "N", "N", &n2, &n1, &minus_one, bottom, &lda, below, &lda);
}

// The triangular inverse of the factor in the lower triangle of the square `a`, in place.
// Returns the order n.
int InvertFactorInPlace(Eigen::MatrixXd& a) {
  SingleThreaded();
  AUF_CHECK(a.rows() == a.cols()) << "inverse of a " << a.rows() << " x " << a.cols() << " matrix";
  const int n = static_cast<int>(a.rows());
  if (n > 0) InvertLowerInPlace(a.data(), n, n);
  return n;
}

}  // namespace

void InverseLowerFromCholesky(Eigen::MatrixXd& a) {
  // K^-1 = L^-T L^-1: the triangular inverse, then dlauum's product (the two steps of dpotri).
  const int n = InvertFactorInPlace(a);
  if (n == 0) return;
  int info = 0;
  dlauum_("L", &n, a.data(), &n, &info);
  AUF_CHECK(info == 0) << "dlauum failed (" << info << ")";
}

void InvertLowerTriangular(Eigen::MatrixXd& a) {
  InvertFactorInPlace(a);
  a.triangularView<Eigen::StrictlyUpper>().setZero();
}

void InverseFromCholesky(Eigen::MatrixXd& a) {
  InverseLowerFromCholesky(a);
  a.triangularView<Eigen::StrictlyUpper>() = a.transpose();
}

namespace {
// b = L^-1 b through the BLAS triangular solve of b's precision.
template <typename Matrix, typename Trsm>
void SolveLower(const Matrix& l, Matrix& b, Trsm trsm) {
  SingleThreaded();
  AUF_CHECK(l.rows() == l.cols() && l.rows() == b.rows()) << "solve of " << l.rows() << " x " << l.cols() << " with "
                                                          << b.rows() << " x " << b.cols();
  const int m = static_cast<int>(b.rows()), n = static_cast<int>(b.cols());
  if (m == 0 || n == 0) return;
  const typename Matrix::Scalar one = 1;
  trsm("L", "L", "N", "N", &m, &n, &one, l.data(), &m, b.data(), &m);
}
}  // namespace

void SolveLowerInPlace(const Eigen::MatrixXd& l, Eigen::MatrixXd& b) { SolveLower(l, b, dtrsm_); }

void SolveLowerInPlace(const Eigen::MatrixXf& l, Eigen::MatrixXf& b) { SolveLower(l, b, strsm_); }

void MultiplyAdd(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& c, double alpha, double beta) {
  SingleThreaded();
  AUF_CHECK(a.cols() == b.rows()) << "product of " << a.rows() << " x " << a.cols() << " and " << b.rows() << " x " << b.cols();
  if (beta == 0.0) c.resize(a.rows(), b.cols());
  AUF_CHECK(c.rows() == a.rows() && c.cols() == b.cols()) << "result " << c.rows() << " x " << c.cols();
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(b.cols()), k = static_cast<int>(a.cols());
  if (m == 0 || n == 0) return;
  if (k == 0) {
    c *= beta;
    return;
  }
  const int lda = std::max(1, m), ldb = std::max(1, k), ldc = std::max(1, m);
  dgemm_("N", "N", &m, &n, &k, &alpha, a.data(), &lda, b.data(), &ldb, &beta, c.data(), &ldc);
}

}  // namespace auf::gp::detail
