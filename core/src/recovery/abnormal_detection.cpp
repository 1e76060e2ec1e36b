#include "auf/core/recovery/abnormal_detection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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
  require(min_length_scale_spacings >= 0 && std::isfinite(min_length_scale_spacings), "min_length_scale_spacings",
          min_length_scale_spacings, "must be finite and >= 0");
  require(min_readings >= 3, "min_readings", min_readings, "must be >= 3");
  fit.Validate();
}

namespace {

// W = L^-1 for the kernel matrix K = L L^T over `x`, zero above the diagonal: K^-1 = W^T W.
Eigen::MatrixXd InverseFactor(const std::vector<Point2d>& x, const gp::Hyperparameters& hyper) {
  Eigen::MatrixXd k = gp::KernelMatrix(x, hyper);
  AUF_CHECK(gp::detail::CholeskyInPlace(k)) << "kernel matrix not positive definite (sigma_n " << hyper.noise_sigma_db << ")";
  gp::detail::InvertLowerTriangular(k);
  return k;
}

// The inverse kernel matrix over the readings kept, P = P0 - U U^T: the inverse at the last fit
// with one rank-one correction per removal since. Removing reading j is the Schur complement
// P' = P - p p^T / p_jj with p = P e_j, so U gains the column p / sqrt(p_jj), and the row and
// column of j vanish in P'. P0 = W^T W is kept as its factor W (lower triangular), which costs a
// third less to compute than P0 itself (a triangular inverse without dlauum's product): its
// diagonal is W's column norms, and its column j, W^T W e_j, is a product with W's rows from j
// on (O(n^2), a few per task). With the mean function's basis (readings, ones, log-distances, walls)
// kept multiplied by P0, the posterior's alpha = P r and the diagonal of P cost O(n k) per
// removal (k removals so far) instead of the O(n^2) of updating P itself.
class KeptInverse {
 public:
  // `basis` columns: the readings, ones, log-distances and wall counts (zero rows for removed
  // readings).
  KeptInverse(Eigen::MatrixXd w0, Eigen::MatrixXd basis, std::size_t max_removals)
      : u_(w0.rows(), static_cast<Eigen::Index>(max_removals)), basis_(std::move(basis)) {
    Reset(std::move(w0));
  }

  // A new first inverse's factor (after a refit), zero at the readings already removed.
  void Reset(Eigen::MatrixXd w0) {
    w0_ = std::move(w0);
    diagonal_ = w0_.colwise().squaredNorm().transpose();
    const Eigen::MatrixXd w_basis = w0_.triangularView<Eigen::Lower>() * basis_;
    p0_basis_.noalias() = w0_.triangularView<Eigen::Lower>().transpose() * w_basis;
    used_ = 0;
  }

  double Diagonal(Eigen::Index i) const { return diagonal_(i); }

  // k^T P k for each column k of `k_star` (n rows): |W0 k|^2 - |U^T k|^2.
  Eigen::VectorXd Quadratic(const Eigen::MatrixXd& k_star) const {
    const Eigen::MatrixXd wk = w0_.triangularView<Eigen::Lower>() * k_star;
    Eigen::VectorXd out = wk.colwise().squaredNorm().transpose();
    if (used_ > 0) out -= (u_.leftCols(used_).transpose() * k_star).colwise().squaredNorm().transpose();
    return out;
  }

  // P r for the residual r = basis * coefficients (readings - offset - slope log-distance - c walls).
  Eigen::VectorXd Alpha(const Eigen::Vector4d& coefficients) const {
    const auto u = u_.leftCols(used_);
    Eigen::VectorXd alpha = p0_basis_ * coefficients;
    alpha.noalias() -= u * (u.transpose() * (basis_ * coefficients));
    return alpha;
  }

  void Remove(Eigen::Index j) {
    AUF_CHECK(used_ < u_.cols()) << "more removals than the cap";
    const auto u = u_.leftCols(used_);
    const Eigen::Index below = w0_.rows() - j;
    const Eigen::VectorXd p0_column = w0_.bottomRows(below).transpose() * w0_.col(j).tail(below);  // P0 e_j
    Eigen::VectorXd p = p0_column;
    p.noalias() -= u * u.row(j).transpose();
    AUF_CHECK(p(j) > 0) << "inverse kernel matrix lost definiteness at reading " << j;
    u_.col(used_) = p / std::sqrt(p(j));
    diagonal_.array() -= u_.col(used_).array().square();
    ++used_;
    p0_basis_.noalias() -= p0_column * basis_.row(j);
    basis_.row(j).setZero();
  }

 private:
  Eigen::MatrixXd w0_, u_, basis_, p0_basis_;
  Eigen::VectorXd diagonal_;
  Eigen::Index used_ = 0;
};

}  // namespace

double MedianNearestNeighbourDistance(const std::vector<Point2d>& x_m) {
  if (x_m.size() < 2) return 0;
  // A sweep along x: a candidate further in x than the best so far cannot be nearer.
  std::vector<std::size_t> order(x_m.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return x_m[a].x() < x_m[b].x() || (x_m[a].x() == x_m[b].x() && a < b);
  });
  std::vector<double> nearest(x_m.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Point2d& p = x_m[order[k]];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = k + 1; j < order.size(); ++j) {
      const double dx = x_m[order[j]].x() - p.x();
      if (dx * dx >= best) break;
      best = std::min(best, (x_m[order[j]] - p).squaredNorm());
    }
    for (std::size_t j = k; j-- > 0;) {
      const double dx = p.x() - x_m[order[j]].x();
      if (dx * dx >= best) break;
      best = std::min(best, (x_m[order[j]] - p).squaredNorm());
    }
    nearest[k] = std::sqrt(best);
  }
  const auto middle = nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2);
  std::nth_element(nearest.begin(), middle, nearest.end());
  return *middle;
}

AbnormalDetection DetectAbnormal(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db,
                                 const AbnormalDetectionParams& params, const HeardQuery& query) {
  params.Validate();
  if (!query.points_m.empty() && !(std::isfinite(query.floor_dbm) && std::isfinite(query.z) &&
                                    query.max_latent_share >= 0 && query.max_latent_share <= 1)) {
    throw ConfigError("HeardQuery: floor_dbm = " + std::to_string(query.floor_dbm) + ", z = " + std::to_string(query.z) +
                      ", max_latent_share = " + std::to_string(query.max_latent_share) +
                      ": the floor and z must be finite, the share in [0, 1]");
  }
  AbnormalDetection out;
  if (x_m.size() != static_cast<std::size_t>(y_db.size())) {
    throw InputError("<abnormal detection>", 0, "readings",
                     "= " + std::to_string(y_db.size()) + " for " + std::to_string(x_m.size()) + " locations");
  }
  if (y_db.size() < params.min_readings) return out;
  // The length scale's lower bound: no shorter than min_length_scale_spacings readings' spacings.
  gp::FitParams fit_params = params.fit;
  if (params.min_length_scale_spacings > 0) {
    const double floor_m = params.min_length_scale_spacings * MedianNearestNeighbourDistance(x_m);
    fit_params.length_scale_min_m =
        std::min(std::max(fit_params.length_scale_min_m, floor_m), 0.5 * fit_params.length_scale_max_m);
  }
  const gp::HyperparameterFit first = gp::FitHyperparameters(x_m, y_db, fit_params);  // checks the values
  out.tested = true;
  out.fits = 1;
  out.first_fit = first.hyperparameters;
  gp::Hyperparameters hyper = out.first_fit;
  const auto n = static_cast<std::size_t>(y_db.size());
  const auto cap = static_cast<std::size_t>(std::ceil(params.max_remove_fraction * static_cast<double>(n)));

  // The mean function's basis: a + b h(x) + c w(x), h the log-distance and w the walls crossed
  // (zero where the mean function has them not); column 0 holds the readings.
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(n), 4);
  basis.col(0) = y_db;
  basis.col(1).setOnes();
  basis.rightCols<2>() = gp::MeanFeatures(gp::FitMeanTemplate(params.fit), x_m);
  std::vector<bool> kept(n, true);
  std::size_t kept_count = n;
  KeptInverse inverse(InverseFactor(x_m, hyper), basis, cap + 1);
  gp::MeanModel mean;
  Eigen::VectorXd alpha;
  std::vector<Point2d> kept_x;
  Eigen::VectorXd kept_y;
  Eigen::MatrixX2d kept_features;
  auto collect_kept = [&]() {
    kept_x.clear();
    kept_y.resize(static_cast<Eigen::Index>(kept_count));
    kept_features.resize(static_cast<Eigen::Index>(kept_count), 2);
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      const auto row = static_cast<Eigen::Index>(kept_x.size());
      kept_y(row) = y_db(static_cast<Eigen::Index>(i));
      kept_features.row(row) = basis.block<1, 2>(static_cast<Eigen::Index>(i), 2);
      kept_x.push_back(x_m[i]);
    }
  };
  auto update_posterior = [&]() {
    collect_kept();
    mean = gp::FitMeanOnFeatures(kept_features, kept_y, params.fit);
    alpha = inverse.Alpha(Eigen::Vector4d(1.0, -mean.offset_db, -mean.slope_db_per_decade, -mean.wall_db));
  };
  // ML-II on the readings kept (warm-started), then the factor of K^-1 over them, zeros elsewhere.
  auto refit_on_kept = [&]() {
    collect_kept();
    gp::FitParams warm = fit_params;
    warm.initial = hyper;
    warm.restarts = 0;
    hyper = gp::FitHyperparameters(kept_x, kept_y, warm).hyperparameters;
    ++out.fits;
    // The kept readings' factor at their own indices: still lower triangular, as they are in
    // order, and zero rows and columns at the removed ones.
    const Eigen::MatrixXd kept_factor = InverseFactor(kept_x, hyper);
    Eigen::MatrixXd w0 = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    std::vector<Eigen::Index> at;
    for (std::size_t i = 0; i < n; ++i) {
      if (kept[i]) at.push_back(static_cast<Eigen::Index>(i));
    }
    for (std::size_t c = 0; c < at.size(); ++c) {
      for (std::size_t r = c; r < at.size(); ++r) {
        w0(at[r], at[c]) = kept_factor(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      }
    }
    inverse.Reset(std::move(w0));
  };
  // kFixedRelative: the kernel in units of the kept readings' spread. A common factor c on sigma_f
  // and sigma_n leaves the posterior mean as it is and scales its variance by c^2, so the
  // residuals divide by c.
  auto spread = [](const Eigen::VectorXd& v) { return std::sqrt((v.array() - v.mean()).square().mean()); };
  const double first_spread = spread(y_db);
  double scale = 1.0;
  update_posterior();
  while (true) {
    if (params.refit == RefitRule::kFixedRelative && first_spread > 0) {
      // Readings kept all equal: no spread to scale by, the last scale stays.
      if (const double kept_spread = spread(kept_y); kept_spread > 0) scale = kept_spread / first_spread;
    }
    // At a training point: y - mu* = sigma_n^2 alpha, Sigma* = 2 sigma_n^2 - sigma_n^4 P_ii.
    const double sn2 = hyper.noise_sigma_db * hyper.noise_sigma_db;
    std::size_t worst = 0;
    double worst_r = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      const auto k = static_cast<Eigen::Index>(i);
      const double variance = std::max(2 * sn2 - sn2 * sn2 * inverse.Diagonal(k), 1e-12);
      const double r = std::abs(sn2 * alpha(k)) / std::sqrt(variance) / scale;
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
      inverse.Remove(static_cast<Eigen::Index>(worst));
    } else {
      refit_on_kept();
    }
    update_posterior();
  }
  out.final_fit = hyper;
  out.final_fit.signal_sigma_db *= scale;
  out.final_fit.noise_sigma_db *= scale;
  // The noise the kept readings show: their in-sample residuals e_i = sigma_n^2 alpha_i have the
  // model variance sigma_n^4 P_ii, so the mean of alpha_i^2 / P_ii is their variance in units of
  // the model's (a common kernel scale cancels).
  double standardised = 0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!kept[i] || !(inverse.Diagonal(k) > 0)) continue;
    standardised += alpha(k) * alpha(k) / inverse.Diagonal(k);
    ++counted;
  }
  out.inlier_noise_sigma_db =
      counted > 0 ? hyper.noise_sigma_db * std::sqrt(standardised / static_cast<double>(counted)) : hyper.noise_sigma_db;
  // The final posterior's mean at the removed readings (the same at any common kernel scale).
  const double sf2 = hyper.signal_sigma_db * hyper.signal_sigma_db;
  const double inv_2l2 = 0.5 / (hyper.length_scale_m * hyper.length_scale_m);
  // k(x_i, p) at the readings kept, zero at the removed ones.
  auto kept_kernel = [&](const Point2d& p) {
    Eigen::VectorXd k = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      if (kept[i]) k(static_cast<Eigen::Index>(i)) = sf2 * std::exp(-inv_2l2 * (x_m[i] - p).squaredNorm());
    }
    return k;
  };
  for (const std::size_t removed : out.abnormal) {
    out.predicted_db.push_back(mean.AtFeatures(basis.block<1, 2>(static_cast<Eigen::Index>(removed), 2).transpose()) +
                               kept_kernel(x_m[removed]).dot(alpha));
  }
  const double sn2 = hyper.noise_sigma_db * hyper.noise_sigma_db;
  out.fitted_db.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (kept[i]) out.fitted_db(k) = y_db(k) - sn2 * alpha(k);
  }
  for (std::size_t r = 0; r < out.abnormal.size(); ++r) {
    out.fitted_db(static_cast<Eigen::Index>(out.abnormal[r])) = out.predicted_db[r];
  }
  // The query: the posterior mean everywhere (O(n) each), the variance (O(n^2) each) only where
  // the mean clears the floor by z noise deviations, as the reading's deviation is no smaller.
  if (!query.points_m.empty()) {
    const auto q = static_cast<Eigen::Index>(query.points_m.size());
    const Eigen::MatrixX2d features = gp::MeanFeatures(gp::FitMeanTemplate(params.fit), query.points_m);
    out.query_mean_db.resize(q);
    out.query_heard.assign(query.points_m.size(), false);
    std::vector<Eigen::Index> candidates;
    for (Eigen::Index j = 0; j < q; ++j) {
      const double mu = mean.AtFeatures(features.row(j).transpose()) +
                        kept_kernel(query.points_m[static_cast<std::size_t>(j)]).dot(alpha);
      out.query_mean_db(j) = mu;
      if (mu - query.z * std::sqrt(sn2) * scale > query.floor_dbm) candidates.push_back(j);
    }
    if (!candidates.empty()) {
      Eigen::MatrixXd k_star(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(candidates.size()));
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        k_star.col(static_cast<Eigen::Index>(c)) = kept_kernel(query.points_m[static_cast<std::size_t>(candidates[c])]);
      }
      const Eigen::VectorXd explained = inverse.Quadratic(k_star);
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        const double latent = std::max(sf2 - explained(static_cast<Eigen::Index>(c)), 0.0);
        const double sd = std::sqrt(latent + sn2) * scale;
        const Eigen::Index j = candidates[c];
        out.query_heard[static_cast<std::size_t>(j)] =
            latent <= query.max_latent_share * sf2 && out.query_mean_db(j) - query.z * sd > query.floor_dbm;
      }
    }
  }
  return out;
}

}  // namespace auf::recovery
