#include "auf/core/recovery/abnormal_detection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "auf/core/error.hpp"
#include "gp/lapack.hpp"

namespace auf::recovery {

void AbnormalDetectionParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) {
      throw ConfigError(std::string("AbnormalDetectionParams.") + field + " = " + std::to_string(value) + ": " + rule);
    }
  };
  require(threshold > 0, "threshold", threshold, "must be > 0");
  require(max_remove_fraction >= 0 && max_remove_fraction < 1, "max_remove_fraction", max_remove_fraction,
          "must be in [0, 1)");
  require(min_readings >= 3, "min_readings", min_readings, "must be >= 3");
  fit.Validate();
}

namespace {

Eigen::MatrixXd InverseKernel(const std::vector<Point2d>& x, const gp::Hyperparameters& hyper) {
  Eigen::MatrixXd k = gp::KernelMatrix(x, hyper);
  AUF_CHECK(gp::detail::CholeskyInPlace(k)) << "kernel matrix not positive definite (sigma_n " << hyper.noise_sigma_db << ")";
  gp::detail::InverseFromCholesky(k);
  return k;
}

}  // namespace

AbnormalDetection DetectAbnormal(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db,
                                 const AbnormalDetectionParams& params) {
  params.Validate();
  AbnormalDetection out;
  if (x_m.size() != static_cast<std::size_t>(y_db.size())) {
    throw InputError("<abnormal detection>", 0, "readings",
                     "= " + std::to_string(y_db.size()) + " for " + std::to_string(x_m.size()) + " locations");
  }
  if (y_db.size() < params.min_readings) return out;
  const gp::HyperparameterFit first = gp::FitHyperparameters(x_m, y_db, params.fit);  // checks the values
  out.tested = true;
  out.fits = 1;
  out.first_fit = first.hyperparameters;
  gp::Hyperparameters hyper = out.first_fit;
  const auto n = static_cast<std::size_t>(y_db.size());
  const auto cap = static_cast<std::size_t>(std::ceil(params.max_remove_fraction * static_cast<double>(n)));

  // Removed readings stay in place with zero rows and columns in P = K^-1 (the Schur complement
  // leaves exactly that), so nothing is copied around.
  std::vector<bool> kept(n, true);
  std::size_t kept_count = n;
  Eigen::MatrixXd P = InverseKernel(x_m, hyper);
  gp::MeanModel mean;
  Eigen::VectorXd alpha;
  std::vector<Point2d> kept_x;
  Eigen::VectorXd kept_y;
  auto collect_kept = [&]() {
    kept_x.clear();
    kept_y.resize(static_cast<Eigen::Index>(kept_count));
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      kept_y(static_cast<Eigen::Index>(kept_x.size())) = y_db(static_cast<Eigen::Index>(i));
      kept_x.push_back(x_m[i]);
    }
  };
  auto update_posterior = [&]() {
    collect_kept();
    mean = gp::FitMean(kept_x, kept_y, params.fit);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      if (kept[i]) r(static_cast<Eigen::Index>(i)) = y_db(static_cast<Eigen::Index>(i)) - mean.At(x_m[i]);
    }
    alpha.noalias() = P.selfadjointView<Eigen::Lower>() * r;
  };
  // ML-II on the readings kept (warm-started), then P = K^-1 over them, zeros elsewhere.
  auto refit_on_kept = [&]() {
    collect_kept();
    gp::FitParams warm = params.fit;
    warm.initial = hyper;
    warm.restarts = 0;
    hyper = gp::FitHyperparameters(kept_x, kept_y, warm).hyperparameters;
    ++out.fits;
    const Eigen::MatrixXd inverse = InverseKernel(kept_x, hyper);
    P.setZero();
    std::vector<Eigen::Index> at;
    for (std::size_t i = 0; i < n; ++i) {
      if (kept[i]) at.push_back(static_cast<Eigen::Index>(i));
    }
    for (std::size_t c = 0; c < at.size(); ++c) {
      for (std::size_t r = 0; r < at.size(); ++r) {
        P(at[r], at[c]) = inverse(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      }
    }
  };
  update_posterior();
  while (true) {
    // At a training point: y - mu* = sigma_n^2 alpha, Sigma* = 2 sigma_n^2 - sigma_n^4 P_ii.
    const double sn2 = hyper.noise_sigma_db * hyper.noise_sigma_db;
    std::size_t worst = 0;
    double worst_r = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      const auto k = static_cast<Eigen::Index>(i);
      const double variance = std::max(2 * sn2 - sn2 * sn2 * P(k, k), 1e-12);
      const double r = std::abs(sn2 * alpha(k)) / std::sqrt(variance);
      if (r > worst_r) {
        worst_r = r;
        worst = i;
      }
    }
    if (worst_r <= params.threshold) {
      if (params.refit != RefitRule::kOnceOnInliers || out.fits > 1 || out.abnormal.empty()) break;
      refit_on_kept();
      update_posterior();
      continue;
    }
    if (out.abnormal.size() >= cap || kept_count <= static_cast<std::size_t>(params.min_readings)) {
      out.cap_hit = true;
      break;
    }
    out.abnormal.push_back(worst);
    out.residuals.push_back(worst_r);
    kept[worst] = false;
    --kept_count;
    if (params.refit != RefitRule::kReoptimise) {
      // The Schur complement: O(n^2), and row and column `worst` become zero.
      const auto j = static_cast<Eigen::Index>(worst);
      const Eigen::VectorXd p = P.col(j);
      P.noalias() -= (p / p(j)) * p.transpose();
      P.row(j).setZero();
      P.col(j).setZero();
    } else {
      refit_on_kept();
    }
    update_posterior();
  }
  out.final_fit = hyper;
  // The final posterior's mean at the removed readings.
  const double sf2 = hyper.signal_sigma_db * hyper.signal_sigma_db;
  const double inv_2l2 = 0.5 / (hyper.length_scale_m * hyper.length_scale_m);
  for (const std::size_t removed : out.abnormal) {
    double mu = mean.At(x_m[removed]);
    for (std::size_t i = 0; i < n; ++i) {
      if (kept[i]) mu += sf2 * std::exp(-inv_2l2 * (x_m[i] - x_m[removed]).squaredNorm()) * alpha(static_cast<Eigen::Index>(i));
    }
    out.predicted_db.push_back(mu);
  }
  return out;
}

}  // namespace auf::recovery
