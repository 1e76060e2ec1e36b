#include "auf/core/gp/gaussian_process.hpp"

#include <LBFGSB.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "auf/core/error.hpp"
#include "gp/kernel_loops.hpp"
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
  require(relative_tolerance >= 0 && relative_tolerance < 1, "relative_tolerance", relative_tolerance, "must be in [0, 1)");
  require(warm_start_step > 0 && warm_start_step <= 10, "warm_start_step", warm_start_step, "must be in (0, 10]");
  if (initial) {
    require(initial->signal_sigma_db > 0 && initial->length_scale_m > 0 && initial->noise_sigma_db > 0,
            "initial.noise_sigma_db", initial->noise_sigma_db, "initial hyperparameters must all be > 0");
  }
  if (mean != MeanFunction::kConstant && !ap_position_m) {
    throw ConfigError("gp::FitParams.ap_position_m: required by the log-distance and multi-wall means");
  }
  if (mean == MeanFunction::kMultiWall && !walls) throw ConfigError("gp::FitParams.walls: required by the multi-wall mean");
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

// Factorises K + jitter I in place (its lower triangle becomes L, its upper keeps K), raising the
// jitter from 1e-10 of the mean diagonal by tens until it succeeds (at most 1e-4 of it). Returns
// the jitter, or a negative value when it failed.
double FactoriseWithJitter(Eigen::MatrixXd& K) {
  const Eigen::VectorXd diagonal = K.diagonal();
  if (detail::CholeskyInPlace(K)) return 0.0;
  const double scale = diagonal.mean();
  for (double jitter = 1e-10 * scale; jitter <= 1e-4 * scale * 1.0001; jitter *= 10) {
    // dpotrf reads and writes the lower triangle only: K comes back from the upper one.
    K.triangularView<Eigen::StrictlyLower>() = K.transpose();
    K.diagonal() = diagonal.array() + jitter;
    if (detail::CholeskyInPlace(K)) return jitter;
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
      : r_(r), d2_(SquaredDistances(x)), a_(d2_.rows(), d2_.cols()), k_(d2_.rows(), d2_.cols()) {}

  // What one evaluation of a block yields: with P = K^-1, alpha = P r and A = Kf o D2 / l^2,
  // r^T alpha, log |K|, |alpha|^2, tr P, alpha^T A alpha and tr(P A) / 2.
  struct Terms {
    double r_alpha = 0, log_det = 0, alpha2 = 0, trace = 0, aaa = 0, half_pa = 0;
  };

  // The terms at log hyperparameters (log sigma_f, log l, log sigma_n); false when K cannot be
  // factorised. Without `with_gradient` only r_alpha and log_det. Lower triangles only
  // throughout: the kernel's exp, dpotrf and the inverse are symmetric.
  bool Evaluate(const Eigen::Vector3d& log_hyper, bool with_gradient, Terms& t) {
    const auto n = r_.size();
    const double sf2 = std::exp(2 * log_hyper(0)), l2 = std::exp(2 * log_hyper(1)), sn2 = std::exp(2 * log_hyper(2));
    for (Eigen::Index j = 0; j < n; ++j) {  // Kf, and A = Kf o D2 / l^2
      detail::SeKernelFromSquares(&d2_(j, j), n - j, sf2, 0.5 / l2, 1.0 / l2, &k_(j, j), &a_(j, j));
    }
    k_.diagonal().array() += sn2;
    if (!detail::CholeskyInPlace(k_)) return false;
    alpha_ = r_;
    k_.triangularView<Eigen::Lower>().solveInPlace(alpha_);
    k_.triangularView<Eigen::Lower>().transpose().solveInPlace(alpha_);
    t.log_det = 2 * k_.diagonal().array().log().sum();
    t.r_alpha = r_.dot(alpha_);
    if (with_gradient) {
      detail::InverseLowerFromCholesky(k_);
      t.trace = k_.diagonal().sum();
      t.alpha2 = alpha_.squaredNorm();
      // A's diagonal is zero: tr(P A) is twice the strict lower triangles' dot product, and
      // alpha^T A alpha twice the strict lower triangle's sum of alpha_i A_ij alpha_j.
      t.half_pa = 0;
      t.aaa = 0;
      for (Eigen::Index j = 0; j + 1 < n; ++j) {
        t.half_pa += detail::Dot(&k_(j + 1, j), &a_(j + 1, j), n - j - 1);
        t.aaa += 2 * alpha_(j) * detail::Dot(&a_(j + 1, j), &alpha_(j + 1), n - j - 1);
      }
    }
    return true;
  }

  // The log marginal likelihood, and its gradient when `gradient` is non-null; -infinity when K
  // cannot be factorised.
  double Evaluate(const Eigen::Vector3d& log_hyper, Eigen::Vector3d* gradient) {
    Terms t;
    if (!Evaluate(log_hyper, gradient != nullptr, t)) return -std::numeric_limits<double>::infinity();
    const auto n = static_cast<double>(r_.size());
    const double sn2 = std::exp(2 * log_hyper(2));
    if (gradient) {
      // d lml / d theta_j = 1/2 tr((alpha alpha^T - P) dK/dtheta_j)   (R&W eq. 5.9), with
      // dK/dlog sigma_f = 2 Kf, dK/dlog l = A, dK/dlog sigma_n = 2 sigma_n^2 I. As Kf = K - sigma_n^2 I
      // and K alpha = r, the first needs only tr P: alpha^T Kf alpha = r^T alpha - sigma_n^2 |alpha|^2
      // and tr(P Kf) = n - sigma_n^2 tr P.
      (*gradient)(0) = t.r_alpha - sn2 * t.alpha2 - n + sn2 * t.trace;
      (*gradient)(1) = 0.5 * t.aaa - t.half_pa;
      (*gradient)(2) = sn2 * (t.alpha2 - t.trace);
    }
    return -0.5 * t.r_alpha - 0.5 * t.log_det - 0.5 * n * std::log(2 * M_PI);
  }

  Eigen::Index size() const { return r_.size(); }

 private:
  const Eigen::VectorXd& r_;
  Eigen::MatrixXd d2_, a_, k_;  // k_: Kf, then K, its factor, then its inverse
  Eigen::VectorXd alpha_;
};

// The L-BFGS-B objective: minus the log marginal likelihood over log hyperparameters, summed
// over the blocks' likelihoods (one block: the exact likelihood).
class Objective {
 public:
  Objective(const std::vector<std::vector<Point2d>>& x, const std::vector<Eigen::VectorXd>& r) {
    for (std::size_t b = 0; b < x.size(); ++b) blocks_.emplace_back(x[b], r[b]);
  }
  double operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& gradient) {
    ++evaluations;
    double lml = 0;
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (LikelihoodWorkspace& block : blocks_) {
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      lml += block.Evaluate(theta.head<3>(), &g);
      if (!std::isfinite(lml)) {
        // Unfactorisable corner: a steep wall pushing back towards more noise.
        gradient = Eigen::Vector3d(0, 0, -1e3);
        return 1e30;
      }
      total += g;
    }
    gradient = -total;
    return -lml;
  }

  // Minus the profile log likelihood over phi = (log l, log(sigma_n / sigma_f)). sigma_f^2 is a
  // common factor of every block's kernel, K = sigma_f^2 M with M = C + tau I (C the unit-signal
  // kernel, tau = (sigma_n / sigma_f)^2), so its optimum is closed-form, sigma_f^2 = S / N with
  // S the sum of r^T M^-1 r over the blocks and N their readings, and
  //   lml(phi) = -N/2 log(S / N) - N/2 - 1/2 sum log |M| - N/2 log(2 pi),
  //   d/dlog l = N / (2 S) sum alpha^T A alpha - 1/2 sum tr(M^-1 A),
  //   d/dlog(sigma_n / sigma_f) = tau (N / S sum |alpha|^2 - sum tr M^-1),
  // alpha = M^-1 r, A = C o D2 / l^2. Signal and noise trade off against each other along a
  // ridge of the three-parameter likelihood; without sigma_f the optimiser does not zigzag on it.
  double Profiled(const Eigen::VectorXd& phi, Eigen::VectorXd& gradient) {
    ++evaluations;
    const Eigen::Vector3d unit(0.0, phi(0), phi(1));
    double s = 0, log_det = 0, aaa = 0, half_pa = 0, alpha2 = 0, trace = 0, n = 0;
    for (LikelihoodWorkspace& block : blocks_) {
      LikelihoodWorkspace::Terms t;
      if (!block.Evaluate(unit, true, t)) {
        gradient = Eigen::Vector2d(0, -1e3);  // as above: back towards more noise
        last_phi_ = phi;
        last_signal_sigma_ = std::numeric_limits<double>::quiet_NaN();
        return 1e30;
      }
      s += t.r_alpha;
      log_det += t.log_det;
      aaa += t.aaa;
      half_pa += t.half_pa;
      alpha2 += t.alpha2;
      trace += t.trace;
      n += static_cast<double>(block.size());
    }
    s = std::max(s, 1e-300);
    const double tau = std::exp(2 * phi(1));
    last_phi_ = phi;
    last_signal_sigma_ = std::sqrt(s / n);
    gradient.resize(2);
    gradient(0) = -(0.5 * n / s * aaa - half_pa);
    gradient(1) = -tau * (n / s * alpha2 - trace);
    return -(-0.5 * n * std::log(s / n) - 0.5 * n - 0.5 * log_det - 0.5 * n * std::log(2 * M_PI));
  }
  /// sigma_f at phi (from the last evaluation when it was there); NaN where K cannot be factorised.
  double SignalSigmaAt(const Eigen::VectorXd& phi) {
    if (last_phi_.size() != 2 || last_phi_ != phi) {
      Eigen::VectorXd g;
      Profiled(phi, g);
    }
    return last_signal_sigma_;
  }
  int evaluations = 0;

 private:
  std::deque<LikelihoodWorkspace> blocks_;  // a deque: growing it never moves the n x n workspaces
  Eigen::VectorXd last_phi_;
  double last_signal_sigma_ = 0;
};

// The profile objective over psi = phi / step: L-BFGS-B's first line search tries a unit step
// along the normalised gradient, which is then `step` log units of phi. (A common scale of all
// coordinates changes nothing else: the quasi-Newton updates rescale themselves.)
struct ProfiledObjective {
  Objective& objective;
  double step = 1.0;
  double operator()(const Eigen::VectorXd& psi, Eigen::VectorXd& gradient) {
    const double value = objective.Profiled(psi * step, gradient);
    gradient *= step;
    return value;
  }
};

}  // namespace

double LogMarginalLikelihood(const std::vector<Point2d>& x_m, const Eigen::VectorXd& residual_db,
                             const Eigen::Vector3d& log_hyper, Eigen::Vector3d* gradient) {
  LikelihoodWorkspace workspace(x_m, residual_db);
  return workspace.Evaluate(log_hyper, gradient);
}

double ProfileLogMarginalLikelihood(const std::vector<Point2d>& x_m, const Eigen::VectorXd& residual_db,
                                    const Eigen::Vector2d& phi, Eigen::Vector2d* gradient, double* signal_sigma_db) {
  const std::vector<std::vector<Point2d>> x{x_m};
  const std::vector<Eigen::VectorXd> r{residual_db};
  Objective objective(x, r);
  Eigen::VectorXd g;
  const Eigen::VectorXd at = phi;
  const double minus = objective.Profiled(at, g);
  if (minus >= 1e30) return -std::numeric_limits<double>::infinity();
  if (gradient) *gradient = -g;
  if (signal_sigma_db) *signal_sigma_db = objective.SignalSigmaAt(at);
  return -minus;
}

GaussianProcess GaussianProcess::WithHyperparameters(std::vector<Point2d> x_m, Eigen::VectorXd y_db,
                                                     const Hyperparameters& hyper, const FitParams& params) {
  params.Validate();
  CheckInputs(x_m, y_db);
  const MeanModel mean = FitMean(x_m, y_db, params);
  return WithHyperparameters(std::move(x_m), std::move(y_db), hyper, mean, params);
}

GaussianProcess GaussianProcess::WithHyperparameters(std::vector<Point2d> x_m, Eigen::VectorXd y_db,
                                                     const Hyperparameters& hyper, const MeanModel& mean,
                                                     const FitParams& params) {
  params.Validate();
  CheckInputs(x_m, y_db);
  if (!(hyper.signal_sigma_db > 0 && hyper.length_scale_m > 0 && hyper.noise_sigma_db >= 0) ||
      !std::isfinite(hyper.signal_sigma_db + hyper.length_scale_m + hyper.noise_sigma_db)) {
    throw ConfigError("gp::Hyperparameters: sigma_f and l must be > 0 and sigma_n >= 0, all finite");
  }
  GaussianProcess gp;
  gp.x_ = std::move(x_m);
  gp.y_ = std::move(y_db);
  gp.mean_ = mean;
  const auto n = gp.y_.size();
  gp.residual_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) gp.residual_(i) = gp.y_(i) - gp.MeanAt(gp.x_[static_cast<std::size_t>(i)]);
  gp.hyper_ = hyper;
  gp.Factorise();
  return gp;
}

void GaussianProcess::Factorise() {
  factor_ = KernelMatrix(x_, hyper_);
  const double jitter = FactoriseWithJitter(factor_);
  if (jitter < 0) {
    throw InputError(kSource, 0, "kernel matrix",
                     "of " + std::to_string(x_.size()) +
                         " readings cannot be factorised even with jitter (duplicate locations and no noise?)");
  }
  summary_.jitter = jitter;
  alpha_ = residual_;
  factor_.triangularView<Eigen::Lower>().solveInPlace(alpha_);
  factor_.triangularView<Eigen::Lower>().transpose().solveInPlace(alpha_);
  const double log_det = 2 * factor_.diagonal().array().log().sum();
  summary_.log_marginal_likelihood = -0.5 * residual_.dot(alpha_) - 0.5 * log_det -
                                     0.5 * static_cast<double>(residual_.size()) * std::log(2 * M_PI);
}

std::vector<std::vector<std::size_t>> CompositeBlockIndices(const std::vector<Point2d>& x, std::size_t m,
                                                            CompositeBlocks kind) {
  AUF_CHECK(m > 0) << "composite blocks of 0 readings";
  const std::size_t n = x.size();
  const std::size_t count = (n + m - 1) / m;
  std::vector<std::vector<std::size_t>> blocks;
  if (kind == CompositeBlocks::kInterleaved) {
    blocks.resize(count);
    for (std::size_t i = 0; i < n; ++i) blocks[i % count].push_back(i);
    return blocks;
  }
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  std::vector<std::pair<std::vector<std::size_t>, std::size_t>> pending{{std::move(all), count}};
  while (!pending.empty()) {
    auto [part, parts] = std::move(pending.back());
    pending.pop_back();
    if (parts <= 1) {
      blocks.push_back(std::move(part));
      continue;
    }
    Point2d lo = x[part.front()], hi = lo;
    for (const std::size_t i : part) {
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
    }
    const int axis = (hi - lo).x() >= (hi - lo).y() ? 0 : 1;
    const std::size_t lower_parts = parts / 2;
    const auto cut = part.begin() + static_cast<std::ptrdiff_t>(part.size() * lower_parts / parts);
    std::nth_element(part.begin(), cut, part.end(), [&](std::size_t a, std::size_t b) {
      return x[a](axis) < x[b](axis) || (x[a](axis) == x[b](axis) && a < b);
    });
    std::vector<std::size_t> upper(cut, part.end());
    part.erase(cut, part.end());
    std::sort(part.begin(), part.end());
    std::sort(upper.begin(), upper.end());
    pending.emplace_back(std::move(upper), parts - lower_parts);
    pending.emplace_back(std::move(part), lower_parts);
  }
  return blocks;
}

HyperparameterFit FitHyperparameters(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db, const FitParams& params) {
  params.Validate();
  CheckInputs(x_m, y_db);
  // The mean function first, then ML-II on its residuals.
  HyperparameterFit fit;
  // The readings' features once (a wall count is a ray through the map), for the fit and the residuals.
  const Eigen::MatrixX2d features = MeanFeatures(FitMeanTemplate(params), x_m);
  fit.mean = FitMeanOnFeatures(features, y_db, params);
  Eigen::VectorXd residual(y_db.size());
  for (Eigen::Index i = 0; i < y_db.size(); ++i) residual(i) = y_db(i) - fit.mean.AtFeatures(features.row(i).transpose());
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
  solver_params.delta = params.relative_tolerance;  // ...by this relative amount
  // The readings ML-II sees: all in one block, or blocks of at most max_fit_points.
  const auto n = static_cast<std::size_t>(residual.size());
  const auto m = static_cast<std::size_t>(params.max_fit_points);
  std::vector<std::vector<std::size_t>> blocks;
  if (m == 0 || n <= m) {
    blocks.emplace_back(n);
    std::iota(blocks.back().begin(), blocks.back().end(), std::size_t{0});
  } else if (params.composite_likelihood) {
    blocks = CompositeBlockIndices(x_m, m, params.composite_blocks);
  } else {
    blocks.emplace_back();
    const std::size_t stride = (n + m - 1) / m;
    for (std::size_t i = 0; i < n; i += stride) blocks.back().push_back(i);
  }
  std::vector<std::vector<Point2d>> fit_x(blocks.size());
  std::vector<Eigen::VectorXd> fit_r(blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    fit_r[b].resize(static_cast<Eigen::Index>(blocks[b].size()));
    for (const std::size_t i : blocks[b]) {
      fit_r[b](static_cast<Eigen::Index>(fit_x[b].size())) = residual(static_cast<Eigen::Index>(i));
      fit_x[b].push_back(x_m[i]);
    }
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
    const Eigen::VectorXd from = start.cwiseMax(lower).cwiseMin(upper);
    Eigen::VectorXd theta;
    double value = 0;
    int iterations = 0;
    std::string termination;
    // LBFGSpp throws when its line search gives up; the point holds the last accepted one.
    auto run = [&](auto& f, Eigen::VectorXd& x, const Eigen::VectorXd& x_min, const Eigen::VectorXd& x_max) {
      LBFGSpp::LBFGSBSolver<double> solver(solver_params);
      try {
        iterations = solver.minimize(f, x, value, x_min, x_max);
        termination = iterations >= params.max_iterations ? "max iterations" : "converged";
      } catch (const std::exception& e) {
        Eigen::VectorXd gradient(x.size());
        value = f(x, gradient);
        termination = std::string("line search failed: ") + e.what();
      }
    };
    // A start whose kernel matrix cannot be factorised (readings at one place, almost no noise)
    // leaves the line search nothing to compare, and the search ends where it began: then again
    // from ten times the noise, until it factorises or the noise is at its bound.
    for (double more_noise = 0;; more_noise += std::log(10.0)) {
      theta = from;
      theta(2) = std::min(from(2) + more_noise, upper(2));
      bool inside = false;
      if (params.profile_signal) {
        // phi = (log l, log sigma_n - log sigma_f) within the bounds the box allows; sigma_f from
        // its closed form at the optimum. Outside its own bounds, the full search from there.
        const Eigen::VectorXd phi_min = Eigen::Vector2d(lower(1), lower(2) - upper(0));
        const Eigen::VectorXd phi_max = Eigen::Vector2d(upper(1), upper(2) - lower(0));
        Eigen::VectorXd phi = Eigen::Vector2d(theta(1), theta(2) - theta(0)).cwiseMax(phi_min).cwiseMin(phi_max);
        const double step = params.initial ? params.warm_start_step : 1.0;
        ProfiledObjective profiled{objective, step};
        Eigen::VectorXd psi = phi / step;
        run(profiled, psi, Eigen::VectorXd(phi_min / step), Eigen::VectorXd(phi_max / step));
        phi = psi * step;
        const double log_sf = std::log(objective.SignalSigmaAt(phi));
        const Eigen::Vector3d full(log_sf, phi(0), phi(1) + log_sf);
        // (NaN compares false: an unfactorisable end point goes to the full search.)
        inside = (full.array() >= lower.array()).all() && (full.array() <= upper.array()).all();
        if (full.allFinite()) theta = full.cwiseMax(lower).cwiseMin(upper);
      }
      if (!inside) run(objective, theta, Eigen::VectorXd(lower), Eigen::VectorXd(upper));
      if (value < 1e30 || from(2) + more_noise >= upper(2)) break;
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
  return AtFeatures(Features(x));
}

Eigen::Vector2d MeanModel::Features(const Point2d& x) const {
  if (kind == MeanFunction::kConstant) return Eigen::Vector2d::Zero();
  const double h = std::log10(std::max(1.0, (x - ap_position_m).norm()));
  const double w = kind == MeanFunction::kMultiWall && walls ? walls->Count(ap_position_m, x) : 0.0;
  return {h, w};
}

Eigen::MatrixX2d MeanFeatures(const MeanModel& shape, const std::vector<Point2d>& x_m) {
  Eigen::MatrixX2d features(static_cast<Eigen::Index>(x_m.size()), 2);
  for (std::size_t i = 0; i < x_m.size(); ++i) features.row(static_cast<Eigen::Index>(i)) = shape.Features(x_m[i]).transpose();
  return features;
}

MeanModel FitMeanTemplate(const FitParams& params) {
  MeanModel mean;
  mean.kind = params.mean;
  if (params.mean == MeanFunction::kConstant) return mean;
  AUF_CHECK(params.ap_position_m) << "log-distance mean without an AP position";
  mean.ap_position_m = *params.ap_position_m;
  if (params.mean == MeanFunction::kMultiWall) {
    AUF_CHECK(params.walls) << "multi-wall mean without walls";
    mean.walls = params.walls;
  }
  return mean;
}

MeanModel FitMeanOnFeatures(const Eigen::MatrixX2d& features, const Eigen::VectorXd& y_db, const FitParams& params) {
  MeanModel mean = FitMeanTemplate(params);
  const auto n = y_db.size();
  AUF_CHECK(features.rows() == n) << features.rows() << " feature rows for " << n << " readings";
  mean.offset_db = n > 0 ? y_db.mean() : 0.0;
  if (params.mean == MeanFunction::kConstant || n < 2) return mean;
  // Least squares on the covariates that vary; a wall term of the wrong sign (walls that would
  // add signal: a door's cells, clutter) is left out.
  auto varies = [&](int c) { return features.col(c).maxCoeff() - features.col(c).minCoeff() > 1e-6; };
  const bool use_h = varies(0);
  bool use_w = params.mean == MeanFunction::kMultiWall && varies(1);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int k = 1 + use_h + use_w;
    Eigen::MatrixXd h(n, k);
    h.col(0).setOnes();
    int c = 1;
    if (use_h) h.col(c++) = features.col(0);
    if (use_w) h.col(c++) = features.col(1);
    const Eigen::VectorXd coefficients = h.colPivHouseholderQr().solve(y_db);
    if (use_w && coefficients(k - 1) > 0) {
      use_w = false;
      continue;
    }
    mean.offset_db = coefficients(0);
    mean.slope_db_per_decade = use_h ? coefficients(1) : 0.0;
    mean.wall_db = use_w ? coefficients(k - 1) : 0.0;
    break;
  }
  return mean;
}

MeanModel FitMean(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db, const FitParams& params) {
  return FitMeanOnFeatures(MeanFeatures(FitMeanTemplate(params), x_m), y_db, params);
}

namespace {

// sf2 exp(-|a_i - b_j|^2 inv_2l2) for rows i of `a` and columns j of `b`, a column at a time
// through the vectorised kernel loops; `lower_only` fills only i >= j (for a symmetric kernel). When the
// columns lie on few distinct x and y values (grid points), the kernel is separable,
// exp(-dx^2 c) exp(-dy^2 c), and only one exp per row and distinct coordinate is taken (a
// 25 x 12 grid: 37 instead of 300 per row).
Eigen::MatrixXd SeKernel(const std::vector<Point2d>& a, const std::vector<Point2d>& b, double sf2, double inv_2l2,
                         bool lower_only) {
  const auto n = static_cast<Eigen::Index>(a.size());
  const auto m = static_cast<Eigen::Index>(b.size());
  Eigen::ArrayXd ax(n), ay(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    ax(i) = a[static_cast<std::size_t>(i)].x();
    ay(i) = a[static_cast<std::size_t>(i)].y();
  }
  Eigen::MatrixXd k(n, m);
  if (!lower_only && m >= 16) {
    std::vector<double> xs, ys;
    for (const Point2d& p : b) {
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
    for (std::vector<double>* v : {&xs, &ys}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    if (static_cast<Eigen::Index>(xs.size() + ys.size()) * 2 <= m) {
      Eigen::MatrixXd ex(n, static_cast<Eigen::Index>(xs.size())), ey(n, static_cast<Eigen::Index>(ys.size()));
      for (std::size_t c = 0; c < xs.size(); ++c) {
        detail::SeKernel1d(ax.data(), n, xs[c], sf2, inv_2l2, ex.col(static_cast<Eigen::Index>(c)).data());
      }
      for (std::size_t c = 0; c < ys.size(); ++c) {
        detail::SeKernel1d(ay.data(), n, ys[c], 1.0, inv_2l2, ey.col(static_cast<Eigen::Index>(c)).data());
      }
      for (Eigen::Index j = 0; j < m; ++j) {
        const Point2d& bj = b[static_cast<std::size_t>(j)];
        const auto cx = std::lower_bound(xs.begin(), xs.end(), bj.x()) - xs.begin();
        const auto cy = std::lower_bound(ys.begin(), ys.end(), bj.y()) - ys.begin();
        detail::Multiply(ex.col(cx).data(), ey.col(cy).data(), n, k.col(j).data());
      }
      return k;
    }
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    const Point2d& bj = b[static_cast<std::size_t>(j)];
    const Eigen::Index from = lower_only ? j : 0;
    const Eigen::Index len = n - from;
    detail::SeKernelToPoint(ax.data() + from, ay.data() + from, len, bj.x(), bj.y(), sf2, inv_2l2, &k(from, j));
  }
  return k;
}

}  // namespace

Eigen::MatrixXd KernelMatrix(const std::vector<Point2d>& x_m, const Hyperparameters& hyper) {
  const double sf2 = hyper.signal_sigma_db * hyper.signal_sigma_db;
  Eigen::MatrixXd K = SeKernel(x_m, x_m, sf2, 0.5 / (hyper.length_scale_m * hyper.length_scale_m), true);
  K.triangularView<Eigen::StrictlyUpper>() = K.transpose();
  K.diagonal().array() += hyper.noise_sigma_db * hyper.noise_sigma_db;
  return K;
}

void GaussianProcess::Predict(const std::vector<Point2d>& x, Eigen::VectorXd& mean_db, Eigen::VectorXd& variance_db2,
                              Eigen::VectorXd* reading_variance_db2, VariancePrecision precision) const {
  const auto m = static_cast<Eigen::Index>(x.size());
  const double sf2 = hyper_.signal_sigma_db * hyper_.signal_sigma_db;
  const double inv_2l2 = 0.5 / (hyper_.length_scale_m * hyper_.length_scale_m);
  Eigen::MatrixXd Ks = SeKernel(x_, x, sf2, inv_2l2, false);  // k(X, x*)
  mean_db = Ks.transpose() * alpha_;
  for (Eigen::Index j = 0; j < m; ++j) mean_db(j) += MeanAt(x[static_cast<std::size_t>(j)]);
  variance_db2.resize(m);
  if (precision == VariancePrecision::kSingle) {
    const Eigen::MatrixXf factor = factor_.cast<float>();  // strsm reads its lower triangle only
    Eigen::MatrixXf v = Ks.cast<float>();
    detail::SolveLowerInPlace(factor, v);  // V = L^-1 k*
    for (Eigen::Index j = 0; j < m; ++j) variance_db2(j) = std::max(0.0, sf2 - v.col(j).cast<double>().squaredNorm());
  } else {
    detail::SolveLowerInPlace(factor_, Ks);  // V = L^-1 k*
    for (Eigen::Index j = 0; j < m; ++j) {
      variance_db2(j) = std::max(0.0, sf2 - detail::Dot(Ks.col(j).data(), Ks.col(j).data(), Ks.rows()));
    }
  }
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
