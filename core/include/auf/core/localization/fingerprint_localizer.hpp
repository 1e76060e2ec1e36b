#pragma once
/// \file
/// Fingerprint localization on a GP fingerprint map (AuF §VI-D): Bayes and KNN.
///
/// Bayes: log p(o | l) = sum over the map's AP-bands of
///   - log N(o_i; mu_i(l), sigma_i(l)^2) for a reading heard (sigma^2 the map's reading variance,
///     floored at min_sigma_db^2), and
///   - log P(not heard | l) = log(p_drop + (1 - p_drop) Phi((sensitivity_dbm - mu_i(l)) / sigma_i(l)))
///     for one not heard (the explicit handling of missing readings): either the signal was below
///     the phone's sensitivity, which speaks against the points where the AP is strong, or the
///     scan dropped it anyway (drop_probability). Without the drop term one dropped strong AP
///     costs the true point tens of nats: phones drop 2-30 % of the readings of APs they hear well
///     (the authors' surveys: 2.4 GHz lost in 22-31 % of the scans that heard the 5 GHz radio).
/// The estimate is the argmax grid point, or the posterior mean (an option).
///
/// KNN: Euclidean distance in RSSI space over the AP-bands the scan heard (knn_heard_only), or
/// over all of the map's with a not-heard one counting as not_heard_dbm on both sides; map means
/// are floored at not_heard_dbm. The estimate is the mean of the K nearest grid points.
///
/// Both score all grid points of many scans at once with matrix products (three GEMMs for Bayes,
/// one or two for KNN), so a batch costs O(scans x points x AP-bands) in BLAS.

#include <vector>

#include <Eigen/Core>

#include "auf/core/types/fingerprint_map.hpp"
#include "auf/core/types/scan.hpp"

namespace auf::localization {

struct LocalizerParams {
  int knn_k = 2;                     ///< The paper's K.
  /// KNN over the AP-bands the scan heard only, instead of counting a not-heard one as
  /// not_heard_dbm: a dropped reading of a strong AP then costs nothing, where as -100 dBm it
  /// costs (100 + RSSI)^2 and outweighs the rest (simulated floors, KNN mean error 4.8 -> 2.7 m
  /// and 7.8 -> 2.8 m).
  bool knn_heard_only = true;
  double not_heard_dbm = -100.0;     ///< KNN: the value of an AP not heard.
  double sensitivity_dbm = -92.0;    ///< Bayes: a reading below this is not reported.
  double min_sigma_db = 2.0;         ///< Bayes: floor on a point's reading standard deviation.
  double drop_probability = 0.15;    ///< Bayes: chance that a scan misses a reading it could hear.
  bool bayes_posterior_mean = false; ///< Bayes estimate: the posterior mean instead of the argmax.
  /// Walks (callers that localize a whole walk, as `LocalizeWalks` in the app): estimate the
  /// phone's receiver offset from the walk itself (FingerprintLocalizer::DeviceOffsetDb) and
  /// take it off every reading before localizing. Off: readings as the phone reported them.
  bool calibrate_walk_offset = false;
  double max_device_offset_db = 15.0;  ///< The offsets DeviceOffsetDb searches: [-max, max].
  void Validate() const;             ///< Throws ConfigError naming the field.
};

/// One phone scan as the localizer sees it: RSSI per (AP, band) slot of the map, NaN = not heard.
using Observation = Eigen::VectorXd;
/// \pre every reading's ap < ap_count (readings of other APs are ignored).
Observation ObservationOf(const Scan& scan, std::size_t ap_count);
/// `walk` with `offset_db` taken off every reading heard (a not-heard one stays NaN).
std::vector<Observation> WithoutOffset(std::vector<Observation> walk, double offset_db);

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

  /// The receiver offset of the phone that made `walk` against the survey's, dB (a phone that
  /// reads 3 dB low: -3): the delta in [-max_device_offset_db, max] that maximises the walk's
  /// marginal likelihood under the Bayes model, prod over scans of sum over grid points of
  /// p(o - delta | point), the point unknown and uniform. Each scan's log-likelihood is a
  /// quadratic in delta at every point (its heard terms; the not-heard ones are kept as at
  /// delta = 0), so the search costs three products and then O(scans x points) per trial:
  /// a 1 dB grid, then golden-section search to 0.01 dB around its best. 0 for a walk that heard
  /// nothing. Unsupervised (no positions needed), as a phone's calibration must be. A walk of
  /// more than 1 000 scans is estimated from 1 000 of them, evenly strided (memory: three
  /// scans x points matrices).
  double DeviceOffsetDb(const std::vector<Observation>& walk) const;

 private:
  Eigen::MatrixXd Rows(const std::vector<Observation>& observations, bool fill_missing) const;
  // Into an existing matrix, whose memory is reused when it has the size already.
  void BayesLogLikelihoodInto(const std::vector<Observation>& observations, Eigen::MatrixXd& ll) const;
  void KnnSquaredDistanceInto(const std::vector<Observation>& observations, Eigen::MatrixXd& d2) const;

  LocalizerParams params_;
  std::vector<Point2d> points_m_;
  std::vector<Eigen::Index> slots_;  ///< The (ap, band) slots of the map in use.
  // Per slot (rows) and point (columns):
  Eigen::MatrixXd mean_;             ///< mu
  Eigen::MatrixXd precision_;        ///< 1 / sigma^2
  Eigen::MatrixXd mean_precision_;   ///< mu / sigma^2
  Eigen::MatrixXd heard_constant_;   ///< -mu^2 / (2 sigma^2) - log(sigma) - log(2 pi) / 2
  Eigen::MatrixXd not_heard_;        ///< log(p_drop + (1 - p_drop) Phi((sensitivity - mu) / sigma))
  Eigen::MatrixXd heard_minus_not_heard_;  ///< heard_constant_ - not_heard_
  Eigen::RowVectorXd not_heard_sum_;       ///< per point: sum over slots of not_heard_
  Eigen::MatrixXd knn_mean_;         ///< mu floored at not_heard_dbm
  Eigen::VectorXd knn_mean_norm2_;   ///< per point
  Eigen::MatrixXd knn_mean_squared_; ///< knn_mean_ squared, per slot and point
};

}  // namespace auf::localization
