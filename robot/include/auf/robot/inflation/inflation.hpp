#pragma once
/// \file
/// Reduction of the robot's map to where its centre may go (AuF initialization, paper Fig. 2b):
/// gray levels to obstacles by the ROS convention (occupancy grids here are already trinary:
/// only free cells are free), removal of free speckle, inflation of obstacles and unknown space by
/// the robot's radius, and removal of free islands the robot cannot reach.

#include <optional>
#include <vector>

#include "auf/core/types/geometry.hpp"
#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf::robot {

struct InflationParams {
  double robot_radius_m = 0.25;     ///< Pioneer 3-DX footprint radius.
  double safety_margin_m = 0.05;    ///< Added to the radius.
  double min_free_area_m2 = 0.5;    ///< Free components smaller than this are speckle, removed.
  void Validate() const;            ///< Throws ConfigError naming the field.
};

struct InflatedMap {
  GridGeometry geometry;            ///< The map's cell grid (origin yaw 0 assumed).
  std::vector<std::uint8_t> free;   ///< 1 where the robot's centre may be, per cell, row 0 first.
  std::vector<float> clearance_m;   ///< Distance to the nearest obstacle or unknown cell, metres.
  std::size_t removed_islands = 0;  ///< Free components dropped as unreachable.
  bool IsFree(CellIndex c) const { return geometry.Contains(c) && free[geometry.Offset(c)] != 0; }
  /// Whether the robot's centre can move straight from a to b (every cell the segment crosses,
  /// sampled at half a cell, is free).
  bool SegmentIsFree(const Point2d& a, const Point2d& b) const;
};

/// The robot's free space as a map of `map`'s geometry: free where the robot's centre may be,
/// occupied elsewhere (what AuF segments and plans on).
OccupancyGrid ReachableMap(const OccupancyGrid& map, const InflatedMap& inflated);

/// Inflates a map. The reachable part is the free component containing `start_m` if given,
/// otherwise the largest one. \throws ConfigError on bad params; EmptyCoverage if nothing is free.
InflatedMap InflateMap(const OccupancyGrid& map, const InflationParams& params = {},
                       std::optional<Point2d> start_m = std::nullopt);

}  // namespace auf::robot
