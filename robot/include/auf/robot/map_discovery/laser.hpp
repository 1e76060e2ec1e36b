#pragma once
/// \file
/// The robot's sensors for map discovery: a Hokuyo UTM-30LX laser ray-cast against the
/// ground-truth map, and wheel odometry with drift (the sample_motion_model_odometry of Thrun,
/// Burgard and Fox, Probabilistic Robotics, table 5.6).

#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf::robot {

/// Hokuyo UTM-30LX (datasheet values).
struct LaserParams {
  double fov_rad = 4.71238898038469;  ///< 270 degrees.
  int beams = 1081;                   ///< 0.25 degree steps.
  double rate_hz = 40.0;
  double min_range_m = 0.1;
  double max_range_m = 30.0;
  double noise_near_m = 0.01;         ///< Range noise (1 sigma) up to near_limit_m.
  double noise_far_m = 0.03;          ///< Beyond near_limit_m.
  double near_limit_m = 10.0;
  double dropout_probability = 0.015; ///< Beams without a return (dark or specular surfaces).
  void Validate() const;              ///< Throws ConfigError naming the field.
  double AngleStepRad() const { return beams > 1 ? fov_rad / (beams - 1) : 0.0; }
};

/// One sweep in the laser's frame: beam k points at angle -fov/2 + k * step from the heading.
/// A range of 0 means no return (dropout, or nothing within max range).
struct LaserScan {
  double t_s = 0;
  std::vector<float> ranges_m;
};

/// Ray-casts one sweep from `pose` (metres, map frame) against the non-free cells of `truth`
/// (unknown counts as an obstacle: it is outside the building). Deterministic for a given rng.
LaserScan SimulateLaserScan(const OccupancyGrid& truth, const Pose2d& pose, const LaserParams& params, Rng& rng);

/// Wheel odometry noise: the four alphas of the odometry motion model (variance per squared
/// motion, applied to each odometry step) and systematic scale errors (wheel radius, track
/// width), which make the drift of real odometry grow with distance rather than its square root.
struct OdometryParams {
  double rotation_from_rotation = 0.01;        ///< alpha1 [rad^2/rad^2]
  double rotation_from_translation = 0.005;    ///< alpha2 [rad^2/m^2]
  double translation_from_translation = 0.01;  ///< alpha3 [m^2/m^2]
  double translation_from_rotation = 0.001;    ///< alpha4 [m^2/rad^2]
  double translation_scale_error = 0.01;       ///< Odometry reads 1 % long.
  double rotation_scale_error = 0.01;          ///< And turns 1 % too far.
  void Validate() const;
};

/// The odometry's reading of a true motion from `before` to `after`: the same motion with the
/// model's noise, applied to `odometry_before`.
Pose2d SampleOdometry(const Pose2d& before, const Pose2d& after, const Pose2d& odometry_before,
                      const OdometryParams& params, Rng& rng);

/// Angle wrapped into (-pi, pi].
double WrapAngle(double angle_rad);

}  // namespace auf::robot
