#pragma once
/// \file
/// Fingerprint localization on a GP fingerprint map (AuF §VI-D): Bayes and KNN.
///
/// Bayes: log p(o | l) = sum over the map's AP-bands of
///   - log N(o_i; mu_i(l), sigma_i(l)^2) for a reading heard (sigma^2 the map's reading variance,
///     floored at min_sigma_db^2), and
///   - log P(not heard | l) = log Phi((sensitivity_dbm - mu_i(l)) / sigma_i(l)) for one not heard:
///     a missing reading says the signal was likely below the phone's sensitivity, which rules
///     out the points where the AP is strong (the explicit handling of missing readings).
/// The estimate is the argmax grid point, or the posterior mean (an option).
///
/// KNN: Euclidean distance in RSSI space over the map's AP-bands, an AP not heard (or a map mean
/// below it) counting as not_heard_dbm on both sides; the estimate is the mean of the K nearest
/// grid points.
///
/// Both score all grid points of many scans at once with matrix products (three GEMMs for Bayes,
/// one for KNN), so a batch costs O(scans x points x AP-bands) in BLAS.

#include <vector>

#include <Eigen/Core>

#include "auf/core/types/fingerprint_map.hpp"
#include "auf/core/types/scan.hpp"

namespace auf::localization {

struct LocalizerParams {
  int knn_k = 2;                     ///< The paper's K.
  double not_heard_dbm = -100.0;     ///< KNN: the value of an AP not heard.
  double sensitivity_dbm = -92.0;    ///< Bayes: a reading below this is not reported.
  double min_sigma_db = 2.0;         ///< Bayes: floor on a point's reading standard deviation.
  bool bayes_posterior_mean = false; ///< Bayes estimate: the posterior mean instead of the argmax.
  void Validate() const;             ///< Throws ConfigError naming the field.
};

/// One phone scan as the localizer sees it: RSSI per (AP, band) slot of the map, NaN = not heard.
using Observation = Eigen::VectorXd;
/// \pre every reading's ap < ap_count (readings of other APs are ignored).
Observation ObservationOf(const Scan& scan, std::size_t ap_count);

class FingerprintLocalizer {
 public:
  /// \throws InputError for an empty map or one without any AP-band heard.
  FingerprintLocalizer(const FingerprintMap& map, const LocalizerParams& params);

  std::size_t points() const { return points_m_.size(); }
  const std::vector<Point2d>& points_m() const { return points_m_; }
  const LocalizerParams& params() const { return params_; }

  /// Log-likelihood of each observation (rows) at each grid point (columns).
  Eigen::MatrixXd BayesLogLikelihood(const std::vector<Observation>& observations) const;
  /// Squared RSSI distance of each observation (rows) to each grid point's fingerprint (columns).
  Eigen::MatrixXd KnnSquaredDistance(const std::vector<Observation>& observations) const;

  std::vector<Point2d> Bayes(const std::vector<Observation>& observations) const;
  std::vector<Point2d> Knn(const std::vector<Observation>& observations) const;

 private:
  Eigen::MatrixXd Rows(const std::vector<Observation>& observations, bool fill_missing) const;

  LocalizerParams params_;
  std::vector<Point2d> points_m_;
  std::vector<Eigen::Index> slots_;  ///< The (ap, band) slots of the map in use.
  // Per slot (rows) and point (columns):
  Eigen::MatrixXd mean_;             ///< mu
  Eigen::MatrixXd precision_;        ///< 1 / sigma^2
  Eigen::MatrixXd mean_precision_;   ///< mu / sigma^2
  Eigen::MatrixXd heard_constant_;   ///< -mu^2 / (2 sigma^2) - log(sigma) - log(2 pi) / 2
  Eigen::MatrixXd not_heard_;        ///< log Phi((sensitivity - mu) / sigma)
  Eigen::MatrixXd heard_minus_not_heard_;  ///< heard_constant_ - not_heard_
  Eigen::RowVectorXd not_heard_sum_;       ///< per point: sum over slots of not_heard_
  Eigen::MatrixXd knn_mean_;         ///< mu floored at not_heard_dbm
  Eigen::VectorXd knn_mean_norm2_;   ///< per point
};

}  // namespace auf::localization
