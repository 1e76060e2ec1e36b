#pragma once
/// \file
/// A particle filter over a walk's scans (AuF §VI-D: Bayes and KNN, each refined by a particle
/// filter). Motion: a pedestrian at speed_mps (Gaussian spread) whose heading drifts by
/// heading_sigma_rad per step, or, given displacements between scans (odometry), those moves
/// with a drifting heading error and proportional noise; a move that would cross a cell that is not free in the walls map
/// is redrawn (max_wall_retries), then the particle dies (all dead: they all stay). Likelihood at a particle: the
/// fingerprint likelihood of its nearest grid point (within lookup_radius_m; farther particles
/// take the scan's worst value), Bayes' log-likelihood or the KNN distance as
/// exp(-d^2 / (2 knn_sigma_db^2)), both divided by `temperature` (the AP-bands of a scan are
/// not independent: they share the phone, the body and the shadowing, so the raw product is
/// overconfident), or by `odometry_temperature` when the particles follow odometry. Low-variance (systematic) resampling when the effective sample size drops
/// below resample_ess_fraction. The first scan draws the particles from its posterior over the
/// grid points, and after each resampling injection_fraction of them are redrawn from the
/// current scan's posterior. The estimate is the particles' weighted mean after each update.

#include <vector>

#include "auf/core/localization/fingerprint_localizer.hpp"
#include "auf/core/rng.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf::localization {

enum class PfLikelihood { kBayes, kKnn };

struct ParticleFilterParams {
  int particles = 2000;
  double speed_mps = 1.2;            ///< Walking speed.
  double speed_sigma_mps = 0.4;
  double heading_sigma_rad = 0.7;    ///< Heading change per step.
  double position_sigma_m = 0.3;     ///< Jitter per step.
  double temperature = 2.0;          ///< Likelihood tempering (see the file comment).
  double knn_sigma_db = 6.0;         ///< KNN likelihood: RSSI distance scale.
  double lookup_radius_m = 1.5;      ///< Nearest grid point lookup reach.
  double lookup_cell_m = 0.25;
  double resample_ess_fraction = 0.5;
  int max_wall_retries = 4;
  double initial_sigma_m = 0.4;      ///< Spread around the first scan's sampled grid points.
  /// Share of the particles redrawn from each scan's own posterior over the grid points after
  /// resampling (augmented MCL), so that a filter locked on a wrong mode can recover.
  double injection_fraction = 0.05;
  /// With odometry (Track's displacements): each step moves a particle by the measured
  /// displacement, rotated by the particle's own heading error (a random walk of
  /// odometry_heading_sigma_rad per step, as a gyro or wheel odometry drifts), plus Gaussian
  /// noise of odometry_sigma_fraction of the step's length and odometry_sigma_m: a robot's
  /// odometry over the 1-2 m between two scans (a P3-DX's wheels are good to 1-2 % on a short
  /// walk; logged laser-localized poses, as in the AuF authors' test walks, to centimetres).
  double odometry_sigma_fraction = 0.02;
  double odometry_sigma_m = 0.03;
  double odometry_heading_sigma_rad = 0.01;
  /// Likelihood tempering with odometry, in place of `temperature`. A tight motion model makes
  /// the filter compound many scans along one stretch of the map, and a map's errors there are
  /// alike from scan to scan (one survey pass made them), so they are not independent evidence.
  /// Chosen on the AuF authors' 3F_square and 3F_corridor walks and checked on the corridor's
  /// second walk (test2), Bayes + PF mean on the lost-recovered map: 0.85 / 3.47 / 3.49 m at 8,
  /// against 1.33 / 4.23 / 4.58 m at 2 (the walking model's), 1.06 / 3.89 / 4.23 m at 4 and
  /// 0.62 / 2.70 / 2.99 m at 16, where the square's largest error grew from 4.4 to 5.7 m: the
  /// filter then keeps its first fix and dead-reckons. The old odometry noise (10 % + 0.1 m,
  /// 0.03 rad per step) with temperature 2 gave 1.33 / 4.29 / 4.81 m.
  double odometry_temperature = 8.0;
  void Validate() const;             ///< Throws ConfigError naming the field.
};

class ParticleFilter {
 public:
  /// `walls` may be null or empty (no constraint). \throws ConfigError for bad params.
  ParticleFilter(const FingerprintLocalizer& localizer, const OccupancyGrid* walls, const ParticleFilterParams& params);

  /// Tracks one walk: observations in time order at times t_s (seconds, non-decreasing). With
  /// `displacement_m` (one per scan, the first ignored: the move since the previous scan, in the
  /// map frame, from a robot's odometry or a phone's step counting), particles follow it instead
  /// of the pedestrian model. \throws InputError when the sizes differ, a time goes back or a
  /// displacement is not finite.
  std::vector<Point2d> Track(const std::vector<Observation>& walk, const std::vector<double>& t_s, PfLikelihood kind,
                             Rng rng, const std::vector<Point2d>* displacement_m = nullptr) const;

 private:
  bool MoveIsFree(const Point2d& a, const Point2d& b) const;
  int NearestPoint(const Point2d& p) const;

  const FingerprintLocalizer& localizer_;
  const OccupancyGrid* walls_;
  ParticleFilterParams params_;
  // Nearest grid point per lookup cell (-1: none within lookup_radius_m).
  Point2d lookup_origin_ = Point2d::Zero();
  int lookup_cols_ = 0, lookup_rows_ = 0;
  std::vector<int> lookup_;
};

}  // namespace auf::localization
