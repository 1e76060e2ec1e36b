#pragma once
/// \file
/// Metric and cell coordinates. Metres and cells are different types on purpose: a Point2d is
/// in metres in a named frame, a CellIndex counts grid cells and never converts implicitly.

#include <Eigen/Core>
#include <cmath>
#include <compare>

namespace auf {

/// A point in metres (frame named by the variable, e.g. `scan_in_map`).
using Point2d = Eigen::Vector2d;

/// A planar pose: position in metres and heading in radians (counter-clockwise from +x).
struct Pose2d {
  Point2d position_m = Point2d::Zero();
  double yaw_rad = 0.0;
  bool operator==(const Pose2d& other) const {
    return position_m == other.position_m && yaw_rad == other.yaw_rad;
  }
};

/// A grid cell: column (x) and row (y) counted from the map origin cell (row 0 = lowest y).
struct CellIndex {
  int col = 0;
  int row = 0;
  auto operator<=>(const CellIndex&) const = default;
};

/// A pose at a time, as logged along a trajectory.
struct TimedPose {
  double t_s = 0.0;  ///< Seconds since the survey start (or a log's own epoch).
  Pose2d pose;
  bool operator==(const TimedPose&) const = default;
};

/// Euclidean distance in metres.
inline double DistanceM(const Point2d& a, const Point2d& b) { return (a - b).norm(); }

/// Wraps an angle to (-pi, pi].
inline double WrapAngleRad(double angle_rad) {
  const double two_pi = 2.0 * M_PI;
  angle_rad = std::fmod(angle_rad + M_PI, two_pi);
  if (angle_rad <= 0.0) angle_rad += two_pi;
  return angle_rad - M_PI;
}

}  // namespace auf
