#pragma once
/// \file
/// Abnormal-signal detection (AuF §V-A): a GP fitted to one region's readings of one AP and band
/// predicts every reading; the largest normalised residual r = |y - mu*| / sqrt(Sigma*) (the
/// predictive standard deviation of a reading, noise included) above the threshold is removed,
/// the GP is refitted and the test repeats until no residual exceeds it.
///
/// Refit rule. kFixed (the default) and kFixedRelative keep the first fit's hyperparameters and
/// only remove the reading from the posterior, exactly: the inverse kernel matrix without row and
/// column j is the Schur complement P' = P_-j,-j - P_-j,j P_j,-j / P_jj, and it gives the residuals'
/// variances directly (Sigma*_i = 2 sigma_n^2 - sigma_n^4 P_ii at a training point). The
/// complements are kept as rank-one corrections to the first inverse, so the k-th removal costs
/// O(n k), not the O(n^2) of a Cholesky downdate or of updating P (peer data, 3000 scans: 19
/// removals per task of 750 readings). kReoptimise re-estimates the hyperparameters after every removal (warm-started): the
/// noise estimate then shrinks with each removal and the 1.96 rule keeps peeling the Gaussian
/// tails of normal readings (the peer measured precision 0.32 at 1000 scans against about 0.9
/// with fixed hyperparameters), so it is there to be measured, not used.

#include <vector>

#include <Eigen/Core>

#include "auf/core/gp/gaussian_process.hpp"
#include "auf/core/types/geometry.hpp"

namespace auf::recovery {

/// kFixed: the first fit's hyperparameters throughout. kOnceOnInliers: the loop runs with the
/// first fit's hyperparameters; when it stops, ML-II runs once more on the readings kept
/// (warm-started), and the loop resumes with those until it stops again. The first fit is
/// inflated by the abnormal readings themselves (a burst of 10 dB in 5 % of the readings doubles
/// the fitted noise in the simulated world), which hides the smaller bursts; one refit on the
/// inliers removes that inflation but, the 1.96 rule being a per-reading test, it then flags
/// the Gaussian tails: measured, peer data at 1000 scans precision 0.50 / recall 1.00 (kFixed
/// 0.95 / 0.98), simulated world precision 0.34-0.37 / recall 0.74-0.78 (kFixed 0.52 / 0.60-0.62).
/// It is there to be measured. kReoptimise: ML-II after every removal. kFixedRelative: the first
/// fit's hyperparameters in units of the readings' spread, sigma_f and sigma_n scaled after each
/// removal by the standard deviation of the readings kept over that of all of them. That is what
/// scikit-learn's normalize_y does to fixed hyperparameters, so it is the peer's rule: the spread
/// shrinks as outliers go, and so does the noise they inflated. It costs nothing (a common factor
/// on the kernel leaves the posterior mean as it is and scales the residuals). Measured on the
/// peer's data (precision / recall): 300 scans, five seeds, 0.88 / 0.95 against kFixed's
/// 0.94 / 0.89 (the peer 0.88 / 0.93); 1000 scans 0.864 / 0.994 (kFixed 0.937 / 0.977); 3000
/// scans 0.905 / 0.997 (0.970 / 0.988); maps within 0.01 dB, or up to 0.14 dB better. But a few large
/// outliers in a small task shrink the spread far more than the noise they inflated, and the
/// test then peels normal readings: 0.50 and 0.67 on the 128- and 200-scan test worlds, where
/// kFixed keeps above 0.8; on the default scenario they differ by at most 0.03 (6F precision
/// 0.51 against 0.48, recall 0.68 against 0.70). kFixed stays the default for that;
/// `auf recover-peer --refit relative` runs the peer's rule.
enum class RefitRule { kFixed, kOnceOnInliers, kReoptimise, kFixedRelative };

struct AbnormalDetectionParams {
  double threshold = 1.96;           ///< On |r|: the two-sided 5 % point of a standard normal.
  double max_remove_fraction = 0.2;  ///< At most this share of the readings is removed (rounded up).
  int min_readings = 8;              ///< Fewer readings: no test (a GP needs support).
  RefitRule refit = RefitRule::kFixed;
  /// ML-II's length scale is at least this many times the readings' median nearest-neighbour
  /// distance (0 = only fit.length_scale_min_m): a shorter one cannot be told from noise at that
  /// spacing, and with it the GP explains single readings, outliers among them, as signal. Peer
  /// data, 300 scans (five seeds), the first fits of tasks with missed 12-23 dB outliers had
  /// length scales of 1.25-1.35 m at 1.3 m spacing; recall 0.888 -> 0.904 at 2 (precision 0.941
  /// -> 0.942, maps 1.26 / 1.51 -> 1.20 / 1.49 dB), 0.912 at 3 (precision 0.926), 0.920 at 4
  /// (0.892); 128 scans recall 0.61 -> 0.75; 1000 scans (0.35 m spacing) and the default
  /// scenario unchanged.
  double min_length_scale_spacings = 2.0;
  /// The first fit (and the re-optimisations): extra starts only when the first ends on a bound
  /// or does not converge (on the peer's data they never changed a flag), and ML-II on the
  /// composite likelihood of spatially compact blocks of at most 100 readings. Peer data, 3000
  /// scans (750 readings per task): precision 0.973 / recall 0.987 against 0.977 / 0.988 with
  /// exact ML-II on 400 readings, 2.5x faster; an evenly strided subsample of 100 instead lost
  /// precision (0.82), as the fit then sees a seventh of the data. Blocks of 64 (with the map's,
  /// SignalRecoveryParams::map_max_fit_points) were 16 % faster at 1000 peer scans at equal
  /// quality there, but on the default scenario, whose walls and 1 m multipath make the field
  /// rougher, 6F's precision fell from 0.51 to 0.43 and the maps got 0.1-0.2 dB worse.
  gp::FitParams fit = [] {
    gp::FitParams p;
    p.restarts_only_if_doubtful = true;
    p.max_fit_points = 100;
    return p;
  }();
  void Validate() const;             ///< Throws ConfigError naming the field.
};

/// Points where the caller asks whether a reading would be heard: above `floor_dbm` by z of the
/// final GP's predictive deviations of a reading (latent and noise), where the readings kept
/// support the GP (its latent variance at most max_latent_share of the prior's: an extrapolation
/// says nothing of where the signal ends), as AbnormalDetection's query_heard reports. Empty: no
/// query.
struct HeardQuery {
  std::vector<Point2d> points_m;
  double floor_dbm = -95.0;
  double z = 1.96;
  double max_latent_share = 0.5;
};

struct AbnormalDetection {
  std::vector<std::size_t> abnormal;     ///< Indices into the input, in removal order.
  std::vector<double> predicted_db;      ///< The final GP's mean at each abnormal reading.
  std::vector<double> residuals;         ///< |r| of each removal when it was removed.
  /// The final GP's posterior mean at every reading: in-sample at the kept ones (y - sigma_n^2
  /// alpha, the reading and its neighbours' prediction weighed by the model's noise), the
  /// prediction from the kept readings at the removed ones (as predicted_db). Empty when untested.
  Eigen::VectorXd fitted_db;
  /// At HeardQuery's points: the final GP's posterior mean, and whether a reading there would
  /// be heard (mean - z sd > floor). Empty without a query or when untested.
  Eigen::VectorXd query_mean_db;
  std::vector<bool> query_heard;
  gp::Hyperparameters first_fit, final_fit;
  /// sigma_n rescaled to the readings kept: sigma_n sqrt(mean of alpha_i^2 / P_ii over them), the
  /// variance of their in-sample residuals (sigma_n^2 alpha_i) against the model's (sigma_n^4 P_ii).
  /// Where the first fit's noise took in the outliers, this is the noise without them: the map's
  /// ML-II starts there (SignalRecoveryParams).
  double inlier_noise_sigma_db = 0;
  int fits = 0;                          ///< Hyperparameter optimisations run.
  bool cap_hit = false;                  ///< Stopped by max_remove_fraction.
  bool tested = false;                   ///< False: fewer than min_readings.
};

/// The median over the points of the distance to the nearest other point (0 for fewer than two).
double MedianNearestNeighbourDistance(const std::vector<Point2d>& x_m);

/// Runs the largest-normalised-residual loop on readings `y_db` at `x_m`. \throws InputError
/// for non-finite input (naming the index), ConfigError for bad params.
AbnormalDetection DetectAbnormal(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db,
                                 const AbnormalDetectionParams& params, const HeardQuery& query = {});

}  // namespace auf::recovery
