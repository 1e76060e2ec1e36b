#pragma once
/// \file
/// The floor's survey path (AuF initialization): every region's boustrophedon grid, regions
/// ordered to shorten the tour (nearest neighbour, then 2-opt, each region entered at either end),
/// joined by shortest collision-free paths (A* on the inflated map), connections straightened by
/// line of sight.

#include <optional>

#include "auf/core/types/coverage_path.hpp"
#include "auf/core/types/grid_layers.hpp"
#include "auf/robot/grid_layout/grid_layout.hpp"
#include "auf/robot/inflation/inflation.hpp"

namespace auf::robot {

struct CoveragePlannerParams {
  GridLayoutParams grid;
  double planning_cell_m = 0.1;      ///< A* cell (a multiple of the map cell).
  double turn_threshold_rad = 0.5235987755982988;  ///< Direction changes above 30 degrees count as turns.
  double coverage_radius_m = 0.4;    ///< A free cell within this of the driven path is surveyed.
  void Validate() const;
};

struct CoveragePlan {
  CoveragePath path;
  double coverage_pct = 0;       ///< Reachable free cells within coverage_radius_m of the path.
  int turns = 0;
  double path_length_m = 0;
  int unreachable_regions = 0;   ///< Regions A* could not reach from the start (left out).
};

/// Plans the survey of every region. `start_m` defaults to the centroid of the largest region.
/// \throws ConfigError on bad params; EmptyCoverage if no region has a reachable cell.
CoveragePlan PlanCoverage(const RegionLabels& regions, const InflatedMap& free, const CoveragePlannerParams& params = {},
                          std::optional<Point2d> start_m = std::nullopt);

/// The path of a resurvey (abnormal-signal recovery: the robot re-visits listed points and
/// sojourns there): the points ordered by nearest neighbour and 2-opt from `start_m`, joined by
/// A* on the inflated map. Points the robot cannot reach are left out and counted.
struct ResurveyPath {
  CoveragePath path;          ///< survey_waypoints index the points' waypoints.
  std::vector<std::size_t> visited;  ///< Indices into `points` in visiting order.
  int unreachable_points = 0;
};
ResurveyPath PlanResurveyPath(const std::vector<Point2d>& points, const InflatedMap& free, const Point2d& start_m,
                              const CoveragePlannerParams& params = {});

/// Direction changes of more than `threshold_rad` along a polyline (zero-length steps ignored).
int CountTurns(const std::vector<Point2d>& polyline, double threshold_rad);

/// Share (percent) of the free cells of `free` within `radius_m` of the polyline.
double CoveragePercent(const std::vector<Point2d>& polyline, const InflatedMap& free, double radius_m);

}  // namespace auf::robot
