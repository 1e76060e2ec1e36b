#include "gp/lapack.hpp"

#include <mutex>

#include "auf/core/error.hpp"

extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info);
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

}  // namespace auf::gp::detail
