#include "auf/core/recovery/abnormal_detection.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "auf/core/error.hpp"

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

// Removes row and column j of a square matrix.
void RemoveRowAndColumn(Eigen::MatrixXd& m, Eigen::Index j) {
  const Eigen::Index n = m.rows();
  if (j + 1 < n) {
    m.block(j, 0, n - 1 - j, n) = m.block(j + 1, 0, n - 1 - j, n).eval();
    m.block(0, j, n, n - 1 - j) = m.block(0, j + 1, n, n - 1 - j).eval();
  }
  m.conservativeResize(n - 1, n - 1);
}

Eigen::MatrixXd InverseKernel(const std::vector<Point2d>& x, const gp::Hyperparameters& hyper) {
  const Eigen::LLT<Eigen::MatrixXd> llt(gp::KernelMatrix(x, hyper));
  AUF_CHECK(llt.info() == Eigen::Success) << "kernel matrix not positive definite (sigma_n " << hyper.noise_sigma_db << ")";
  return llt.solve(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(x.size()), static_cast<Eigen::Index>(x.size())));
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
  const gp::GaussianProcess first = gp::GaussianProcess::Fit(x_m, y_db, params.fit);  // checks the values
  out.tested = true;
  out.fits = 1;
  out.first_fit = first.hyperparameters();
  gp::Hyperparameters hyper = out.first_fit;
  const auto cap = static_cast<std::size_t>(std::ceil(params.max_remove_fraction * static_cast<double>(y_db.size())));

  std::vector<std::size_t> index(x_m.size());
  std::iota(index.begin(), index.end(), 0);
  std::vector<Point2d> x = x_m;
  Eigen::VectorXd y = y_db;
  Eigen::MatrixXd P = InverseKernel(x, hyper);
  gp::MeanModel mean;
  Eigen::VectorXd alpha;
  auto update_posterior = [&]() {
    mean = gp::FitMean(x, y, params.fit);
    Eigen::VectorXd r(y.size());
    for (Eigen::Index i = 0; i < y.size(); ++i) r(i) = y(i) - mean.At(x[static_cast<std::size_t>(i)]);
    alpha.noalias() = P * r;
  };
  update_posterior();
  while (true) {
    // At a training point: y - mu* = sigma_n^2 alpha, Sigma* = 2 sigma_n^2 - sigma_n^4 P_ii.
    const double sn2 = hyper.noise_sigma_db * hyper.noise_sigma_db;
    Eigen::Index worst = 0;
    double worst_r = -1;
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      const double variance = std::max(2 * sn2 - sn2 * sn2 * P(i, i), 1e-12);
      const double r = std::abs(sn2 * alpha(i)) / std::sqrt(variance);
      if (r > worst_r) {
        worst_r = r;
        worst = i;
      }
    }
    if (worst_r <= params.threshold) break;
    if (out.abnormal.size() >= cap || y.size() <= params.min_readings) {
      out.cap_hit = true;
      break;
    }
    out.abnormal.push_back(index[static_cast<std::size_t>(worst)]);
    out.residuals.push_back(worst_r);
    // Remove the reading.
    const Eigen::Index n = y.size();
    Eigen::VectorXd p = P.col(worst);
    const double pjj = p(worst);
    if (worst + 1 < n) p.segment(worst, n - 1 - worst) = p.tail(n - 1 - worst).eval();
    p.conservativeResize(n - 1);
    if (worst + 1 < n) y.segment(worst, n - 1 - worst) = y.tail(n - 1 - worst).eval();
    y.conservativeResize(n - 1);
    x.erase(x.begin() + worst);
    index.erase(index.begin() + worst);
    if (params.refit == RefitRule::kFixed) {
      RemoveRowAndColumn(P, worst);
      P.noalias() -= (p / pjj) * p.transpose();  // the Schur complement: O(n^2)
    } else {
      gp::FitParams warm = params.fit;
      warm.initial = hyper;
      warm.restarts = 0;
      hyper = gp::GaussianProcess::Fit(x, y, warm).hyperparameters();
      ++out.fits;
      P = InverseKernel(x, hyper);
    }
    update_posterior();
  }
  out.final_fit = hyper;
  // The final posterior's mean at the removed readings.
  const double sf2 = hyper.signal_sigma_db * hyper.signal_sigma_db;
  const double inv_2l2 = 0.5 / (hyper.length_scale_m * hyper.length_scale_m);
  for (const std::size_t removed : out.abnormal) {
    double mu = mean.At(x_m[removed]);
    for (std::size_t i = 0; i < x.size(); ++i) {
      mu += sf2 * std::exp(-inv_2l2 * (x[i] - x_m[removed]).squaredNorm()) * alpha(static_cast<Eigen::Index>(i));
    }
    out.predicted_db.push_back(mu);
  }
  return out;
}

}  // namespace auf::recovery
