#include "auf/core/recovery/svr.hpp"

#include <libsvm/svm.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <string>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"
#include "gp/kernel_loops.hpp"

namespace auf::recovery {

void SvrSettings::Validate() const {
  auto require = [](bool ok, const char* field, double value) {
    if (!ok) throw ConfigError(std::string("SvrSettings.") + field + " = " + std::to_string(value) + ": must be > 0");
  };
  require(c > 0, "c", c);
  require(gamma_per_m2 > 0, "gamma_per_m2", gamma_per_m2);
  require(epsilon_db > 0, "epsilon_db", epsilon_db);
  require(tolerance_db > 0, "tolerance_db", tolerance_db);
  if (max_precomputed_samples < 0) {
    throw ConfigError("SvrSettings.max_precomputed_samples = " + std::to_string(max_precomputed_samples) +
                      ": must be >= 0");
  }
}

namespace {
void Quiet(const char*) {}
}  // namespace

SvrModel SvrModel::Train(const std::vector<Point2d>& x_m, const std::vector<double>& y, const SvrSettings& settings) {
  settings.Validate();
  if (x_m.size() != y.size() || x_m.empty()) {
    throw InputError("<svr>", 0, "targets", "= " + std::to_string(y.size()) + " for " + std::to_string(x_m.size()) +
                                                " locations: must be one per location, at least one");
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]) || !x_m[i].allFinite()) throw InputError("<svr>", 0, "sample " + std::to_string(i), "is not finite");
  }
  static std::once_flag quiet;
  std::call_once(quiet, [] { svm_set_print_string_function(&Quiet); });
  const std::size_t n = x_m.size();
  std::vector<double> xs(n), ys(n);
  for (std::size_t i = 0; i < n; ++i) {
    xs[i] = x_m[i].x();
    ys[i] = x_m[i].y();
  }
  // Precomputed (settings.max_precomputed_samples), row i is (0, i + 1), then (j + 1, K(x_i, x_j))
  // for every j, then the terminator; else libsvm's sparse rows (1, x), (2, y), terminator.
  const bool precomputed = n <= static_cast<std::size_t>(settings.max_precomputed_samples);
  const std::size_t width = precomputed ? n + 2 : 3;
  std::vector<svm_node> nodes(width * n);
  std::vector<svm_node*> rows(n);
  std::vector<double> targets(y);
  std::vector<double> kernel_row(precomputed ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    svm_node* row = &nodes[width * i];
    rows[i] = row;
    if (precomputed) {
      gp::detail::SeKernelToPoint(xs.data(), ys.data(), static_cast<std::ptrdiff_t>(n), xs[i], ys[i], 1.0,
                                  settings.gamma_per_m2, kernel_row.data());
      row[0] = {0, static_cast<double>(i + 1)};
      for (std::size_t j = 0; j < n; ++j) row[j + 1] = {static_cast<int>(j + 1), kernel_row[j]};
      row[n + 1] = {-1, 0.0};
    } else {
      row[0] = {1, xs[i]};
      row[1] = {2, ys[i]};
      row[2] = {-1, 0.0};
    }
  }
  svm_problem problem{static_cast<int>(n), targets.data(), rows.data()};
  svm_parameter param{};
  param.svm_type = EPSILON_SVR;
  param.kernel_type = precomputed ? PRECOMPUTED : RBF;
  param.gamma = settings.gamma_per_m2;
  param.cache_size = 64;
  param.eps = settings.tolerance_db;
  param.C = settings.c;
  param.p = settings.epsilon_db;
  param.shrinking = 1;
  param.probability = 0;
  if (const char* problem_text = svm_check_parameter(&problem, &param)) {
    throw ConfigError(std::string("SvrSettings: libsvm rejects the parameters: ") + problem_text);
  }
  svm_model* model = svm_train(&problem, &param);
  SvrModel out;
  out.settings_ = settings;
  out.rho_ = model->rho[0];
  for (int i = 0; i < model->l; ++i) {
    // A precomputed model's support vector is its sample's 1-based index.
    const Point2d at = precomputed ? x_m[static_cast<std::size_t>(model->SV[i][0].value) - 1]
                                   : Point2d(model->SV[i][0].value, model->SV[i][1].value);
    out.support_x_.push_back(at.x());
    out.support_y_.push_back(at.y());
    out.coefficient_.push_back(model->sv_coef[0][i]);
  }
  svm_free_and_destroy_model(&model);
  return out;
}

double SvrModel::Predict(const Point2d& x) const {
  const auto m = static_cast<std::ptrdiff_t>(coefficient_.size());
  thread_local std::vector<double> kernel;
  kernel.resize(coefficient_.size());
  gp::detail::SeKernelToPoint(support_x_.data(), support_y_.data(), m, x.x(), x.y(), 1.0, settings_.gamma_per_m2,
                              kernel.data());
  return gp::detail::Dot(coefficient_.data(), kernel.data(), m) - rho_;
}

double CrossValidationRmse(const std::vector<Point2d>& x_m, const std::vector<double>& y, const SvrSettings& settings,
                           int folds, std::uint64_t seed) {
  AUF_CHECK(folds >= 2 && static_cast<std::size_t>(folds) <= y.size()) << folds << " folds for " << y.size() << " samples";
  std::vector<std::size_t> order(y.size());
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  for (std::size_t i = order.size(); i > 1; --i) {
    std::swap(order[i - 1], order[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(i) - 1))]);
  }
  double squared = 0;
  for (int fold = 0; fold < folds; ++fold) {
    std::vector<Point2d> train_x, test_x;
    std::vector<double> train_y, test_y;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t i = order[k];
      if (static_cast<int>(k % static_cast<std::size_t>(folds)) == fold) {
        test_x.push_back(x_m[i]);
        test_y.push_back(y[i]);
      } else {
        train_x.push_back(x_m[i]);
        train_y.push_back(y[i]);
      }
    }
    const SvrModel model = SvrModel::Train(train_x, train_y, settings);
    for (std::size_t k = 0; k < test_x.size(); ++k) {
      const double e = model.Predict(test_x[k]) - test_y[k];
      squared += e * e;
    }
  }
  return std::sqrt(squared / static_cast<double>(y.size()));
}

}  // namespace auf::recovery
