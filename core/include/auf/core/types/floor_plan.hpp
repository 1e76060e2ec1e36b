#pragma once
/// \file
/// A floor's ground-truth structure: wall segments with their material and doors. The
/// occupancy grid is rasterised from it; the radio world counts wall crossings along rays.

#include <string>
#include <string_view>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf {

enum class WallMaterial : std::uint8_t {
  kConcrete = 0,  ///< Outer walls, building core, load-bearing walls.
  kDrywall = 1,   ///< Office partitions.
  kGlass = 2,     ///< Glazed partitions, e.g. around an atrium.
};
std::string_view WallMaterialName(WallMaterial material);

struct WallSegment {
  Point2d a_m = Point2d::Zero();
  Point2d b_m = Point2d::Zero();
  double thickness_m = 0.1;
  WallMaterial material = WallMaterial::kDrywall;
};

/// An opening in a wall; the rasteriser leaves it free.
struct Door {
  Point2d center_m = Point2d::Zero();
  double width_m = 0.9;
  double yaw_rad = 0.0;  ///< Direction along the wall.
};

/// A named area of the floor, for reports and later ground truth (office, corridor, square).
struct Room {
  std::string name;
  std::string kind;     ///< "office", "corridor", "square", "core", ...
  Point2d min_m = Point2d::Zero();
  Point2d max_m = Point2d::Zero();
};

struct FloorPlan {
  std::string name;             ///< e.g. "3F".
  double width_m = 0.0;         ///< Building extent along x.
  double height_m = 0.0;        ///< Building extent along y.
  std::vector<WallSegment> walls;
  std::vector<Door> doors;
  std::vector<Room> rooms;
  /// Free-standing obstacles (pillars, furniture blocks) as axis-aligned boxes (min, max).
  std::vector<std::pair<Point2d, Point2d>> obstacles_m;
};

/// Ground truth of one floor of a scenario: plan, rasterised map and the installed APs.
struct Floor {
  FloorPlan plan;
  OccupancyGrid map;
  ApTable aps;
};

}  // namespace auf
