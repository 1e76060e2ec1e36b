#pragma once
/// \file
/// A survey plan: per region, its principal axis and its survey grid in boustrophedon order; for
/// the floor, the drivable path through every region (paper Fig. 2 g-h).

#include <cstdint>
#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf {

struct RegionSurveyPlan {
  std::int32_t region_id = 0;
  Point2d centroid_m = Point2d::Zero();
  double axis_rad = 0.0;                 ///< Principal axis direction in the map frame.
  double length_along_m = 0.0;           ///< Covering rectangle in the region frame.
  double length_across_m = 0.0;
  std::vector<Point2d> grid_points_m;    ///< Survey points, in boustrophedon order.
  bool operator==(const RegionSurveyPlan&) const = default;
};

struct CoveragePath {
  std::vector<RegionSurveyPlan> regions;    ///< In tour order.
  std::vector<Point2d> waypoints_m;         ///< The drivable path, start to end.
  std::vector<std::size_t> survey_waypoints;  ///< Indices of waypoints that are grid points.
  double LengthM() const {
    double length = 0;
    for (std::size_t i = 1; i < waypoints_m.size(); ++i) length += DistanceM(waypoints_m[i - 1], waypoints_m[i]);
    return length;
  }
  bool operator==(const CoveragePath&) const = default;
};

}  // namespace auf
