#pragma once
/// \file
/// Abnormal-signal detection (AuF §V-A): a GP fitted to one region's readings of one AP and band
/// predicts every reading; the largest normalised residual r = |y - mu*| / sqrt(Sigma*) (the
/// predictive standard deviation of a reading, noise included) above the threshold is removed,
/// the GP is refitted and the test repeats until no residual exceeds it.
///
/// Refit rule. kFixed (the default) keeps the first fit's hyperparameters and only removes the
/// reading from the posterior, exactly and in O(n^2) per removal: the inverse kernel matrix
/// without row and column j is the Schur complement P' = P_-j,-j - P_-j,j P_j,-j / P_jj, and it
/// gives the residuals' variances directly (Sigma*_i = 2 sigma_n^2 - sigma_n^4 P_ii at a training
/// point). kReoptimise re-estimates the hyperparameters after every removal (warm-started): the
/// noise estimate then shrinks with each removal and the 1.96 rule keeps peeling the Gaussian
/// tails of normal readings (the peer measured precision 0.32 at 1000 scans against about 0.9
/// with fixed hyperparameters), so it is there to be measured, not used.

#include <vector>

#include <Eigen/Core>

#include "auf/core/gp/gaussian_process.hpp"
#include "auf/core/types/geometry.hpp"

namespace auf::recovery {

enum class RefitRule { kFixed, kReoptimise };

struct AbnormalDetectionParams {
  double threshold = 1.96;           ///< On |r|: the two-sided 5 % point of a standard normal.
  double max_remove_fraction = 0.2;  ///< At most this share of the readings is removed (rounded up).
  int min_readings = 8;              ///< Fewer readings: no test (a GP needs support).
  RefitRule refit = RefitRule::kFixed;
  /// The first fit (and the re-optimisations): extra starts only when the first ends on a bound
  /// or does not converge (on the peer's data they never changed a flag), and ML-II on at most
  /// 400 readings (peer data, 3000 scans, 750 per task: 3.5x faster, precision 0.966 for 0.975
  /// with all, recall 0.985 for 0.989; below about 250 readings a subsample did cost precision).
  gp::FitParams fit = [] {
    gp::FitParams p;
    p.restarts_only_if_doubtful = true;
    p.max_fit_points = 400;
    return p;
  }();
  void Validate() const;             ///< Throws ConfigError naming the field.
};

struct AbnormalDetection {
  std::vector<std::size_t> abnormal;     ///< Indices into the input, in removal order.
  std::vector<double> predicted_db;      ///< The final GP's mean at each abnormal reading.
  std::vector<double> residuals;         ///< |r| of each removal when it was removed.
  gp::Hyperparameters first_fit, final_fit;
  int fits = 0;                          ///< Hyperparameter optimisations run.
  bool cap_hit = false;                  ///< Stopped by max_remove_fraction.
  bool tested = false;                   ///< False: fewer than min_readings.
};

/// Runs the largest-normalised-residual loop on readings `y_db` at `x_m`. \throws InputError
/// for non-finite input (naming the index), ConfigError for bad params.
AbnormalDetection DetectAbnormal(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db,
                                 const AbnormalDetectionParams& params);

}  // namespace auf::recovery
