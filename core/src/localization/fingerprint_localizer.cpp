#include "auf/core/localization/fingerprint_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "auf/core/error.hpp"
#include "gp/lapack.hpp"

namespace auf::localization {

void LocalizerParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("LocalizerParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(knn_k >= 1, "knn_k", knn_k, "must be >= 1");
  require(std::isfinite(not_heard_dbm), "not_heard_dbm", not_heard_dbm, "must be finite");
  require(std::isfinite(sensitivity_dbm), "sensitivity_dbm", sensitivity_dbm, "must be finite");
  require(min_sigma_db > 0, "min_sigma_db", min_sigma_db, "must be > 0");
  require(drop_probability >= 0 && drop_probability < 1, "drop_probability", drop_probability, "must be in [0, 1)");
  require(max_device_offset_db >= 0 && std::isfinite(max_device_offset_db), "max_device_offset_db", max_device_offset_db,
          "must be finite and >= 0");
}

Observation ObservationOf(const Scan& scan, std::size_t ap_count) {
  Observation o = Observation::Constant(static_cast<Eigen::Index>(ap_count * kBandCount), std::numeric_limits<double>::quiet_NaN());
  for (const Reading& r : scan.readings) {
    if (!r.rssi_dbm || r.ap < 0 || static_cast<std::size_t>(r.ap) >= ap_count || !std::isfinite(*r.rssi_dbm)) continue;
    o(static_cast<Eigen::Index>(static_cast<std::size_t>(r.ap) * kBandCount + static_cast<std::size_t>(BandIndex(r.band)))) =
        *r.rssi_dbm;
  }
  return o;
}

std::vector<Observation> WithoutOffset(std::vector<Observation> walk, double offset_db) {
  for (Observation& o : walk) o.array() -= offset_db;  // NaN stays NaN
  return walk;
}

namespace {

// log Phi(z), accurate in the lower tail (erfc keeps its relative precision there).
double LogNormalCdf(double z) { return std::log(std::max(0.5 * std::erfc(-z / std::sqrt(2.0)), 1e-300)); }

// Scores are computed for blocks of this many scans, into one matrix reused from block to block:
// 10 000 scans against 3 000 points at once were 240 MB a matrix, and the page faults of
// allocating them cost more than the products (localization bench, KNN 1.6 -> 0.32 s, Bayes
// 0.81 -> 0.39 s).
constexpr std::size_t kScanBlock = 512;

template <typename F>
void ForEachBlock(const std::vector<Observation>& observations, F&& f) {
  if (observations.size() <= kScanBlock) {
    f(observations);
    return;
  }
  std::vector<Observation> block;
  for (std::size_t start = 0; start < observations.size(); start += kScanBlock) {
    const std::size_t end = std::min(observations.size(), start + kScanBlock);
    block.assign(observations.begin() + static_cast<std::ptrdiff_t>(start), observations.begin() + static_cast<std::ptrdiff_t>(end));
    f(block);
  }
}

}  // namespace

FingerprintLocalizer::FingerprintLocalizer(const FingerprintMap& map, const LocalizerParams& params)
    : params_(params), points_m_(map.points_m) {
  params.Validate();
  const std::size_t n = map.points_m.size();
  if (n == 0) throw InputError("<fingerprint map>", 0, "points", "= 0: nothing to localize on");
  if (map.mean_dbm.size() != n * map.ap_count * kBandCount || map.variance_db2.size() != map.mean_dbm.size()) {
    throw InputError("<fingerprint map>", 0, "values", "do not match the points and APs");
  }
  for (std::size_t a = 0; a < map.ap_count; ++a) {
    for (const Band band : kBands) {
      bool any = false;
      for (std::size_t g = 0; g < n && !any; ++g) any = std::isfinite(map.mean(g, a, band));
      if (any) slots_.push_back(static_cast<Eigen::Index>(a * kBandCount + static_cast<std::size_t>(BandIndex(band))));
    }
  }
  if (slots_.empty()) throw InputError("<fingerprint map>", 0, "mean_dbm", "has no AP-band with a value");
  const auto s_count = static_cast<Eigen::Index>(slots_.size());
  const auto p_count = static_cast<Eigen::Index>(n);
  mean_.resize(s_count, p_count);
  precision_.resize(s_count, p_count);
  mean_precision_.resize(s_count, p_count);
  heard_constant_.resize(s_count, p_count);
  not_heard_.resize(s_count, p_count);
  knn_mean_.resize(s_count, p_count);
  const double half_log_2pi = 0.5 * std::log(2 * M_PI);
  for (Eigen::Index p = 0; p < p_count; ++p) {
    for (Eigen::Index s = 0; s < s_count; ++s) {
      const auto slot = static_cast<std::size_t>(slots_[static_cast<std::size_t>(s)]);
      const std::size_t at = static_cast<std::size_t>(p) * map.ap_count * kBandCount + slot;
      double mu = map.mean_dbm[at], var = map.variance_db2[at];
      if (!std::isfinite(mu)) mu = params.not_heard_dbm;  // a point whose region has no value
      if (!std::isfinite(var)) var = 25.0;
      const double sigma = std::max(std::sqrt(std::max(var, 0.0)), params.min_sigma_db);
      mean_(s, p) = mu;
      precision_(s, p) = 1.0 / (sigma * sigma);
      mean_precision_(s, p) = mu / (sigma * sigma);
      heard_constant_(s, p) = -mu * mu / (2 * sigma * sigma) - std::log(sigma) - half_log_2pi;
      not_heard_(s, p) = params.drop_probability > 0
                             ? std::log(params.drop_probability + (1 - params.drop_probability) *
                                                                      std::exp(LogNormalCdf((params.sensitivity_dbm - mu) / sigma)))
                             : LogNormalCdf((params.sensitivity_dbm - mu) / sigma);
      knn_mean_(s, p) = std::max(mu, params.not_heard_dbm);
    }
  }
  knn_mean_norm2_ = knn_mean_.colwise().squaredNorm().transpose();
  knn_mean_squared_ = knn_mean_.array().square();
  heard_minus_not_heard_ = heard_constant_ - not_heard_;
  not_heard_sum_ = not_heard_.colwise().sum();
}

Eigen::MatrixXd FingerprintLocalizer::Rows(const std::vector<Observation>& observations, bool fill_missing) const {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(observations.size()), static_cast<Eigen::Index>(slots_.size()));
  for (std::size_t i = 0; i < observations.size(); ++i) {
    for (std::size_t s = 0; s < slots_.size(); ++s) {
      const double v = slots_[s] < observations[i].size() ? observations[i](slots_[s]) : std::numeric_limits<double>::quiet_NaN();
      rows(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s)) =
          std::isfinite(v) ? v : (fill_missing ? params_.not_heard_dbm : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return rows;
}

Eigen::MatrixXd FingerprintLocalizer::BayesLogLikelihood(const std::vector<Observation>& observations) const {
  Eigen::MatrixXd ll;
  BayesLogLikelihoodInto(observations, ll);
  return ll;
}

Eigen::MatrixXd FingerprintLocalizer::KnnSquaredDistance(const std::vector<Observation>& observations) const {
  Eigen::MatrixXd d2;
  KnnSquaredDistanceInto(observations, d2);
  return d2;
}

void FingerprintLocalizer::BayesLogLikelihoodInto(const std::vector<Observation>& observations, Eigen::MatrixXd& ll) const {
  const Eigen::MatrixXd o = Rows(observations, false);
  const Eigen::MatrixXd heard = o.array().isFinite().cast<double>();
  const Eigen::MatrixXd value = o.array().isFinite().select(o, 0.0);
  // sum_s heard [-(o - mu)^2 / (2 sigma^2) - log sigma - log(2 pi)/2] + (1 - heard) log Phi,
  // with (1 - heard) log Phi = log Phi - heard log Phi: three products and a per-point constant.
  gp::detail::MultiplyAdd(value.array().square().matrix(), precision_, ll, -0.5, 0.0);
  gp::detail::MultiplyAdd(value, mean_precision_, ll, 1.0, 1.0);
  gp::detail::MultiplyAdd(heard, heard_minus_not_heard_, ll, 1.0, 1.0);
  ll.rowwise() += not_heard_sum_;
}

void FingerprintLocalizer::KnnSquaredDistanceInto(const std::vector<Observation>& observations, Eigen::MatrixXd& d2) const {
  if (params_.knn_heard_only) {
    // sum over heard s of (o - mu)^2 = sum heard o^2 - 2 o . mu + heard . mu^2.
    const Eigen::MatrixXd raw = Rows(observations, false);
    const Eigen::MatrixXd heard = raw.array().isFinite().cast<double>();
    const Eigen::MatrixXd value = raw.array().isFinite().select(raw, 0.0);
    gp::detail::MultiplyAdd(value, knn_mean_, d2, -2.0, 0.0);
    gp::detail::MultiplyAdd(heard, knn_mean_squared_, d2, 1.0, 1.0);
    d2.colwise() += value.rowwise().squaredNorm();
    // A scan that heard nothing has no heard AP-band to compare: it is compared over all of them
    // (each at not_heard_dbm), which favours the points where every AP is weak.
    const double c = params_.not_heard_dbm;
    for (Eigen::Index i = 0; i < d2.rows(); ++i) {
      if (heard.row(i).sum() > 0) continue;
      d2.row(i) = (knn_mean_norm2_.array() - 2 * c * knn_mean_.colwise().sum().transpose().array() +
                   static_cast<double>(slots_.size()) * c * c)
                      .transpose();
    }
    d2 = d2.cwiseMax(0.0);
    return;
  }
  const Eigen::MatrixXd o = Rows(observations, true);
  gp::detail::MultiplyAdd(o, knn_mean_, d2, -2.0, 0.0);
  d2.colwise() += o.rowwise().squaredNorm();
  d2.rowwise() += knn_mean_norm2_.transpose();
  d2 = d2.cwiseMax(0.0);
}

std::vector<Point2d> FingerprintLocalizer::Bayes(const std::vector<Observation>& observations) const {
  std::vector<Point2d> out;
  out.reserve(observations.size());
  Eigen::MatrixXd ll;  // reused: a block's scores are written over the last block's
  ForEachBlock(observations, [&](const std::vector<Observation>& block) {
    BayesLogLikelihoodInto(block, ll);
    for (Eigen::Index i = 0; i < ll.rows(); ++i) {
      Eigen::Index best = 0;
      const double top = ll.row(i).maxCoeff(&best);
      if (!params_.bayes_posterior_mean) {
        out.push_back(points_m_[static_cast<std::size_t>(best)]);
        continue;
      }
      Point2d sum = Point2d::Zero();
      double weight = 0;
      for (Eigen::Index p = 0; p < ll.cols(); ++p) {
        const double w = std::exp(ll(i, p) - top);
        sum += w * points_m_[static_cast<std::size_t>(p)];
        weight += w;
      }
      out.push_back(sum / weight);
    }
  });
  return out;
}

std::vector<Point2d> FingerprintLocalizer::Knn(const std::vector<Observation>& observations) const {
  std::vector<Point2d> out;
  out.reserve(observations.size());
  std::vector<Eigen::Index> order(points_m_.size());
  Eigen::MatrixXd d2;  // reused: a block's distances are written over the last block's
  ForEachBlock(observations, [&](const std::vector<Observation>& block) {
    KnnSquaredDistanceInto(block, d2);
    const auto k = static_cast<std::size_t>(std::min<Eigen::Index>(params_.knn_k, d2.cols()));
    for (Eigen::Index i = 0; i < d2.rows(); ++i) {
      std::iota(order.begin(), order.end(), Eigen::Index{0});
      // The K nearest, ties to the lower index (deterministic).
      std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
                        [&](Eigen::Index a, Eigen::Index b) { return d2(i, a) < d2(i, b) || (d2(i, a) == d2(i, b) && a < b); });
      Point2d sum = Point2d::Zero();
      for (std::size_t j = 0; j < k; ++j) sum += points_m_[static_cast<std::size_t>(order[j])];
      out.push_back(sum / static_cast<double>(k));
    }
  });
  return out;
}

double FingerprintLocalizer::DeviceOffsetDb(const std::vector<Observation>& all_scans) const {
  if (all_scans.empty()) return 0;
  // One offset from at most kMaxOffsetScans scans, evenly strided: the search holds three
  // scans x points matrices, and a thousand scans fix one number well.
  constexpr std::size_t kMaxOffsetScans = 1000;
  std::vector<Observation> strided;
  if (all_scans.size() > kMaxOffsetScans) {
    for (std::size_t k = 0; k < kMaxOffsetScans; ++k) strided.push_back(all_scans[k * all_scans.size() / kMaxOffsetScans]);
  }
  const std::vector<Observation>& walk = strided.empty() ? all_scans : strided;
  const Eigen::MatrixXd o = Rows(walk, false);
  const Eigen::MatrixXd heard = o.array().isFinite().cast<double>();
  if (heard.sum() == 0) return 0;
  const Eigen::MatrixXd value = o.array().isFinite().select(o, 0.0);
  // ll(delta) = ll(0) + delta sum_s heard (o - mu) / sigma^2 - delta^2 / 2 sum_s heard / sigma^2,
  // transposed so that each scan's scores over the points are a contiguous column.
  const Eigen::MatrixXd ll0 = BayesLogLikelihood(walk).transpose();
  Eigen::MatrixXd linear, quadratic;
  gp::detail::MultiplyAdd(value, precision_, linear, 1.0, 0.0);
  gp::detail::MultiplyAdd(heard, mean_precision_, linear, -1.0, 1.0);
  gp::detail::MultiplyAdd(heard, precision_, quadratic, 1.0, 0.0);
  linear.transposeInPlace();
  quadratic.transposeInPlace();
  Eigen::ArrayXd column(ll0.rows());
  auto walk_log_likelihood = [&](double delta) {
    double total = 0;
    for (Eigen::Index i = 0; i < ll0.cols(); ++i) {
      column = ll0.col(i).array() + delta * linear.col(i).array() - 0.5 * delta * delta * quadratic.col(i).array();
      const double top = column.maxCoeff();
      total += top + std::log((column - top).exp().sum());
    }
    return total;
  };
  const double max = params_.max_device_offset_db, step = 1.0;
  double best = 0, best_ll = walk_log_likelihood(0.0);
  for (double delta = -max; delta <= max + 1e-9; delta += step) {
    if (const double ll = walk_log_likelihood(delta); ll > best_ll) {
      best_ll = ll;
      best = delta;
    }
  }
  // Golden-section search on the grid's best bracket.
  double lo = std::max(-max, best - step), hi = std::min(max, best + step);
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
  double fa = walk_log_likelihood(a), fb = walk_log_likelihood(b);
  while (hi - lo > 0.01) {
    if (fa > fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - ratio * (hi - lo);
      fa = walk_log_likelihood(a);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + ratio * (hi - lo);
      fb = walk_log_likelihood(b);
    }
  }
  const double refined = 0.5 * (lo + hi);
  return walk_log_likelihood(refined) > best_ll ? refined : best;
}

}  // namespace auf::localization
