#include "gp/lapack.hpp"

#include <algorithm>
#include <mutex>

#include "auf/core/error.hpp"

extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c, const int* ldc);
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

void InverseFromCholesky(Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  if (n == 0) return;
  int info = 0;
  dpotri_("L", &n, a.data(), &n, &info);
  AUF_CHECK(info == 0) << "dpotri failed (" << info << ") on a factor that dpotrf accepted";
  a.triangularView<Eigen::StrictlyUpper>() = a.transpose();
}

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
