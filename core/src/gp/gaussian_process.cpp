#include "auf/core/gp/gaussian_process.hpp"

#include <LBFGSB.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "auf/core/error.hpp"
#include "gp/lapack.hpp"

namespace auf::gp {

void FitParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("gp::FitParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(signal_sigma_min_db > 0 && signal_sigma_min_db < signal_sigma_max_db, "signal_sigma_min_db",
          signal_sigma_min_db, "must be in (0, signal_sigma_max_db)");
  require(length_scale_min_m > 0 && length_scale_min_m < length_scale_max_m, "length_scale_min_m",
          length_scale_min_m, "must be in (0, length_scale_max_m)");
  require(noise_sigma_min_db > 0 && noise_sigma_min_db < noise_sigma_max_db, "noise_sigma_min_db",
          noise_sigma_min_db, "must be in (0, noise_sigma_max_db)");
  require(restarts >= 0 && restarts <= 20, "restarts", restarts, "must be in [0, 20]");
  require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  require(max_fit_points == 0 || max_fit_points >= 8, "max_fit_points", max_fit_points, "must be 0 (all) or >= 8");
  require(gradient_tolerance > 0, "gradient_tolerance", gradient_tolerance, "must be > 0");
  if (initial) {
    require(initial->signal_sigma_db > 0 && initial->length_scale_m > 0 && initial->noise_sigma_db > 0,
            "initial.noise_sigma_db", initial->noise_sigma_db, "initial hyperparameters must all be > 0");
  }
  if (mean == MeanFunction::kLogDistance && !ap_position_m) {
    throw ConfigError("gp::FitParams.ap_position_m: required by the log-distance mean");
  }
}

namespace {

Eigen::MatrixXd SquaredDistances(const std::vector<Point2d>& x) {
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd d2(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    d2(i, i) = 0;
    for (Eigen::Index j = 0; j < i; ++j) {
      d2(i, j) = d2(j, i) = (x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]).squaredNorm();
    }
  }
  return d2;
}

// Factorises K + jitter I, raising the jitter from 1e-10 of the mean diagonal by tens until it
// succeeds (at most 1e-4 of it). Returns the jitter, or a negative value when it failed.
double FactoriseWithJitter(Eigen::MatrixXd K, Eigen::LLT<Eigen::MatrixXd>& llt) {
  llt.compute(K);
  if (llt.info() == Eigen::Success) return 0.0;
  const double scale = K.diagonal().mean();
  for (double jitter = 1e-10 * scale; jitter <= 1e-4 * scale * 1.0001; jitter *= 10) {
    Eigen::MatrixXd Kj = K;
    Kj.diagonal().array() += jitter;
    llt.compute(Kj);
    if (llt.info() == Eigen::Success) return jitter;
  }
  return -1.0;
}

constexpr const char* kSource = "<gaussian process>";

void CheckInputs(const std::vector<Point2d>& x, const Eigen::VectorXd& y) {
  if (x.size() != static_cast<std::size_t>(y.size())) {
    throw InputError(kSource, 0, "readings", "= " + std::to_string(y.size()) + " for " + std::to_string(x.size()) +
                                                 " locations: must be one per location");
  }
  if (x.size() < 2) throw InputError(kSource, 0, "readings", "= " + std::to_string(x.size()) + ": needs at least 2");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!x[i].allFinite()) throw InputError(kSource, 0, "location " + std::to_string(i), "is not finite");
    if (!std::isfinite(y(static_cast<Eigen::Index>(i)))) {
      throw InputError(kSource, 0, "reading " + std::to_string(i), "is not finite");
    }
  }
}

// The log marginal likelihood and its gradient for one data set, with the squared distances
// computed once and every n x n buffer kept between evaluations (a fresh allocation per
// evaluation is a fresh mmap above glibc's threshold, and page faults then cost as much as the
// arithmetic).
class LikelihoodWorkspace {
 public:
  LikelihoodWorkspace(const std::vector<Point2d>& x, const Eigen::VectorXd& r)
      : r_(r), d2_(SquaredDistances(x)), kf_(d2_.rows(), d2_.cols()), k_(d2_.rows(), d2_.cols()) {}

  double Evaluate(const Eigen::Vector3d& log_hyper, Eigen::Vector3d* gradient) {
    const auto n = r_.size();
    const double sf2 = std::exp(2 * log_hyper(0)), l2 = std::exp(2 * log_hyper(1)), sn2 = std::exp(2 * log_hyper(2));
    kf_ = sf2 * (-0.5 / l2 * d2_.array()).exp().matrix();
    k_ = kf_;
    k_.diagonal().array() += sn2;
    if (!detail::CholeskyInPlace(k_)) return -std::numeric_limits<double>::infinity();
    alpha_ = r_;
    k_.triangularView<Eigen::Lower>().solveInPlace(alpha_);
    k_.triangularView<Eigen::Lower>().transpose().solveInPlace(alpha_);
    const double log_det = 2 * k_.diagonal().array().log().sum();
    const double lml = -0.5 * r_.dot(alpha_) - 0.5 * log_det - 0.5 * static_cast<double>(n) * std::log(2 * M_PI);
    if (gradient) {
      // d lml / d theta_j = 1/2 tr((alpha alpha^T - K^-1) dK/dtheta_j)   (R&W eq. 5.9), with
      // dK/dlog sigma_f = 2 Kf, dK/dlog l = Kf o D2 / l^2, dK/dlog sigma_n = 2 sigma_n^2 I.
      detail::InverseFromCholesky(k_);
      const Eigen::MatrixXd& inverse_ = k_;
      const double akfa = alpha_.dot(kf_ * alpha_);
      (*gradient)(0) = akfa - (inverse_.array() * kf_.array()).sum();
      kf_.array() *= d2_.array() / l2;  // now Kf o D2 / l^2
      (*gradient)(1) = 0.5 * (alpha_.dot(kf_ * alpha_) - (inverse_.array() * kf_.array()).sum());
      (*gradient)(2) = sn2 * (alpha_.squaredNorm() - inverse_.trace());
    }
    return lml;
  }

 private:
  const Eigen::VectorXd& r_;
  Eigen::MatrixXd d2_, kf_, k_;  // k_: K, then its factor, then its inverse
  Eigen::VectorXd alpha_;
};

// The L-BFGS-B objective: minus the log marginal likelihood over log hyperparameters.
class Objective {
 public:
  Objective(const std::vector<Point2d>& x, const Eigen::VectorXd& r) : workspace_(x, r) {}
  double operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& gradient) {
    ++evaluations;
    Eigen::Vector3d g;
    const double lml = workspace_.Evaluate(theta.head<3>(), &g);
    if (!std::isfinite(lml)) {
      // Unfactorisable corner: a steep wall pushing back towards more noise.
      gradient = Eigen::Vector3d(0, 0, -1e3);
      return 1e30;
    }
    gradient = -g;
    return -lml;
  }
  int evaluations = 0;

 private:
  LikelihoodWorkspace workspace_;
};

}  // namespace

double LogMarginalLikelihood(const std::vector<Point2d>& x_m, const Eigen::VectorXd& residual_db,
                             const Eigen::Vector3d& log_hyper, Eigen::Vector3d* gradient) {
  LikelihoodWorkspace workspace(x_m, residual_db);
  return workspace.Evaluate(log_hyper, gradient);
}

GaussianProcess GaussianProcess::WithHyperparameters(std::vector<Point2d> x_m, Eigen::VectorXd y_db,
                                                     const Hyperparameters& hyper, const FitParams& params) {
  params.Validate();
  CheckInputs(x_m, y_db);
  if (!(hyper.signal_sigma_db > 0 && hyper.length_scale_m > 0 && hyper.noise_sigma_db >= 0) ||
      !std::isfinite(hyper.signal_sigma_db + hyper.length_scale_m + hyper.noise_sigma_db)) {
    throw ConfigError("gp::Hyperparameters: sigma_f and l must be > 0 and sigma_n >= 0, all finite");
  }
  GaussianProcess gp;
  gp.x_ = std::move(x_m);
  gp.y_ = std::move(y_db);
  gp.mean_ = FitMean(gp.x_, gp.y_, params);
  const auto n = gp.y_.size();
  gp.residual_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) gp.residual_(i) = gp.y_(i) - gp.MeanAt(gp.x_[static_cast<std::size_t>(i)]);
  gp.hyper_ = hyper;
  gp.Factorise();
  return gp;
}

void GaussianProcess::Factorise() {
  const double jitter = FactoriseWithJitter(KernelMatrix(x_, hyper_), llt_);
  if (jitter < 0) {
    throw InputError(kSource, 0, "kernel matrix",
                     "of " + std::to_string(x_.size()) +
                         " readings cannot be factorised even with jitter (duplicate locations and no noise?)");
  }
  summary_.jitter = jitter;
  alpha_ = llt_.solve(residual_);
  const double log_det = 2 * llt_.matrixLLT().diagonal().array().log().sum();
  summary_.log_marginal_likelihood = -0.5 * residual_.dot(alpha_) - 0.5 * log_det -
                                     0.5 * static_cast<double>(residual_.size()) * std::log(2 * M_PI);
}

HyperparameterFit FitHyperparameters(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db, const FitParams& params) {
  params.Validate();
  CheckInputs(x_m, y_db);
  // The mean function first, then ML-II on its residuals.
  HyperparameterFit fit;
  fit.mean = FitMean(x_m, y_db, params);
  Eigen::VectorXd residual(y_db.size());
  for (Eigen::Index i = 0; i < y_db.size(); ++i) residual(i) = y_db(i) - fit.mean.At(x_m[static_cast<std::size_t>(i)]);
  const Eigen::Vector3d lower(std::log(params.signal_sigma_min_db), std::log(params.length_scale_min_m),
                              std::log(params.noise_sigma_min_db));
  const Eigen::Vector3d upper(std::log(params.signal_sigma_max_db), std::log(params.length_scale_max_m),
                              std::log(params.noise_sigma_max_db));
  // The data-driven start: the residuals' spread, a quarter of the extent, a third of the spread.
  const double spread = std::max(std::sqrt((residual.array() - residual.mean()).square().mean()), 1.0);
  Point2d lo = x_m.front(), hi = x_m.front();
  for (const Point2d& p : x_m) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max((hi - lo).norm(), 1.0);
  const Eigen::Vector3d first = params.initial ? Eigen::Vector3d(std::log(params.initial->signal_sigma_db),
                                                                 std::log(params.initial->length_scale_m),
                                                                 std::log(params.initial->noise_sigma_db))
                                               : Eigen::Vector3d(std::log(spread), std::log(extent / 4), std::log(spread / 3));
  std::vector<Eigen::Vector3d> starts{first};
  const double factors[] = {1.0 / 3, 3.0};
  for (int k = 0; k < params.restarts; ++k) {
    Eigen::Vector3d s = first;
    s(1) += std::log(factors[k % 2]);
    s(2) += std::log(k / 2 % 2 == 0 ? 0.5 : 2.0);
    starts.push_back(s);
  }
  LBFGSpp::LBFGSBParam<double> solver_params;
  solver_params.max_iterations = params.max_iterations;
  solver_params.epsilon = params.gradient_tolerance;
  solver_params.epsilon_rel = 0;
  solver_params.max_linesearch = 40;
  solver_params.past = 1;        // also stop when the likelihood no longer improves...
  solver_params.delta = 1e-9;    // ...by this relative amount
  // The readings ML-II sees: all, or an evenly strided subsample.
  std::vector<Point2d> fit_x;
  Eigen::VectorXd fit_r;
  const auto n = static_cast<std::size_t>(residual.size());
  if (params.max_fit_points > 0 && n > static_cast<std::size_t>(params.max_fit_points)) {
    const auto m = static_cast<std::size_t>(params.max_fit_points);
    fit_r.resize(static_cast<Eigen::Index>(m));
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = k * n / m;
      fit_x.push_back(x_m[i]);
      fit_r(static_cast<Eigen::Index>(k)) = residual(static_cast<Eigen::Index>(i));
    }
  } else {
    fit_x = x_m;
    fit_r = residual;
  }
  Objective objective(fit_x, fit_r);
  FitSummary summary;
  summary.optimized = true;
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_theta = first.cwiseMax(lower).cwiseMin(upper);
  for (const Eigen::Vector3d& start : starts) {
    if (summary.starts > 0 && params.restarts_only_if_doubtful && summary.termination == "converged") {
      bool at_bound = false;
      for (int k = 0; k < 3; ++k) {
        at_bound = at_bound || best_theta(k) <= lower(k) + 1e-6 || best_theta(k) >= upper(k) - 1e-6;
      }
      if (!at_bound) break;
    }
    Eigen::VectorXd theta = start.cwiseMax(lower).cwiseMin(upper);
    double value = 0;
    int iterations = 0;
    std::string termination;
    LBFGSpp::LBFGSBSolver<double> solver(solver_params);
    try {
      iterations = solver.minimize(objective, theta, value, Eigen::VectorXd(lower), Eigen::VectorXd(upper));
      termination = iterations >= params.max_iterations ? "max iterations" : "converged";
    } catch (const std::exception& e) {
      // LBFGSpp throws when its line search gives up; theta holds the last accepted point.
      Eigen::VectorXd gradient(3);
      value = objective(theta, gradient);
      termination = std::string("line search failed: ") + e.what();
    }
    ++summary.starts;
    if (std::isfinite(value) && value < best) {
      best = value;
      best_theta = theta.head<3>();
      summary.iterations = iterations;
      summary.termination = termination;
    }
  }
  summary.evaluations = objective.evaluations;
  if (!std::isfinite(best)) summary.termination = "no start could be evaluated";
  for (int k = 0; k < 3; ++k) {
    if (best_theta(k) <= lower(k) + 1e-6 || best_theta(k) >= upper(k) - 1e-6) summary.at_bound = true;
  }
  fit.hyperparameters = Hyperparameters{std::exp(best_theta(0)), std::exp(best_theta(1)), std::exp(best_theta(2))};
  summary.log_marginal_likelihood = -best;  // on the readings ML-II saw
  fit.summary = summary;
  return fit;
}

GaussianProcess GaussianProcess::Fit(std::vector<Point2d> x_m, Eigen::VectorXd y_db, const FitParams& params) {
  const HyperparameterFit fit = FitHyperparameters(x_m, y_db, params);
  GaussianProcess gp = WithHyperparameters(std::move(x_m), std::move(y_db), fit.hyperparameters, params);
  FitSummary summary = fit.summary;
  summary.jitter = gp.summary_.jitter;
  summary.log_marginal_likelihood = gp.summary_.log_marginal_likelihood;  // on every reading
  gp.summary_ = summary;
  return gp;
}

double MeanModel::At(const Point2d& x) const {
  if (kind == MeanFunction::kConstant) return offset_db;
  return offset_db + slope_db_per_decade * std::log10(std::max(1.0, (x - ap_position_m).norm()));
}

MeanModel FitMean(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db, const FitParams& params) {
  MeanModel mean;
  mean.kind = params.mean;
  mean.offset_db = y_db.mean();
  if (params.mean != MeanFunction::kLogDistance) return mean;
  AUF_CHECK(params.ap_position_m) << "log-distance mean without an AP position";
  mean.ap_position_m = *params.ap_position_m;
  const auto n = y_db.size();
  Eigen::MatrixXd H(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    H(i, 0) = 1.0;
    H(i, 1) = std::log10(std::max(1.0, (x_m[static_cast<std::size_t>(i)] - mean.ap_position_m).norm()));
  }
  if (H.col(1).maxCoeff() - H.col(1).minCoeff() <= 1e-6) return mean;
  const Eigen::Vector2d coefficients = H.colPivHouseholderQr().solve(y_db);
  mean.offset_db = coefficients(0);
  mean.slope_db_per_decade = coefficients(1);
  return mean;
}

Eigen::MatrixXd KernelMatrix(const std::vector<Point2d>& x_m, const Hyperparameters& hyper) {
  const double sf2 = hyper.signal_sigma_db * hyper.signal_sigma_db;
  const double l2 = hyper.length_scale_m * hyper.length_scale_m;
  Eigen::MatrixXd K = sf2 * (-0.5 / l2 * SquaredDistances(x_m).array()).exp().matrix();
  K.diagonal().array() += hyper.noise_sigma_db * hyper.noise_sigma_db;
  return K;
}

void GaussianProcess::Predict(const std::vector<Point2d>& x, Eigen::VectorXd& mean_db, Eigen::VectorXd& variance_db2,
                              Eigen::VectorXd* reading_variance_db2) const {
  const auto m = static_cast<Eigen::Index>(x.size());
  const auto n = static_cast<Eigen::Index>(x_.size());
  const double sf2 = hyper_.signal_sigma_db * hyper_.signal_sigma_db;
  const double inv_2l2 = 0.5 / (hyper_.length_scale_m * hyper_.length_scale_m);
  Eigen::MatrixXd Ks(n, m);  // k(X, x*) column by column
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      Ks(i, j) = sf2 * std::exp(-inv_2l2 * (x_[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]).squaredNorm());
    }
  }
  mean_db = Ks.transpose() * alpha_;
  for (Eigen::Index j = 0; j < m; ++j) mean_db(j) += MeanAt(x[static_cast<std::size_t>(j)]);
  llt_.matrixL().solveInPlace(Ks);  // V = L^-1 k*
  variance_db2 = (sf2 - Ks.colwise().squaredNorm().transpose().array()).max(0.0).matrix();
  if (reading_variance_db2) {
    *reading_variance_db2 = variance_db2.array() + hyper_.noise_sigma_db * hyper_.noise_sigma_db;
  }
}

Prediction GaussianProcess::Predict(const Point2d& x) const {
  Eigen::VectorXd mean, variance, reading;
  Predict({x}, mean, variance, &reading);
  return Prediction{mean(0), variance(0), reading(0)};
}

}  // namespace auf::gp
