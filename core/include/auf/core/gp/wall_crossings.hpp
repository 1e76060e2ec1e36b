#pragma once
/// \file
/// Walls between two points of a floor's occupancy grid, for the multi-wall mean function (the
/// COST 231 multi-wall model, Motley and Keenan 1988: the path loss plus a loss per wall the
/// direct path crosses). A wall is a run of occupied cells along the straight segment, however
/// thick; a run holding one of the two end points does not count (an AP mounted on a wall, a
/// reading taken against one). Free and unknown cells are not walls.

#include <cstdint>
#include <vector>

#include "auf/core/types/geometry.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf::gp {

class WallCrossings {
 public:
  /// Cells at or above `occupied_percent` are walls (100 = the grid's occupied value only; ROS
  /// map_server's occupied_thresh 0.65 is 65). \throws ConfigError for an empty grid or a
  /// threshold outside [1, 100].
  explicit WallCrossings(const OccupancyGrid& grid, int occupied_percent = 65);

  /// Walls crossed by the segment between two map-frame points (exact cell traversal, Amanatides
  /// and Woo 1987); the part of the segment outside the grid crosses none. Non-finite points: 0.
  int Count(const Point2d& from_m, const Point2d& to_m) const;

  int width_cells() const { return width_; }
  int height_cells() const { return height_; }

 private:
  bool Wall(long col, long row) const {
    return col >= 0 && row >= 0 && col < width_ && row < height_ &&
           wall_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(col)] != 0;
  }

  int width_ = 0, height_ = 0;
  double resolution_m_ = 0;
  Pose2d origin_;
  double cos_yaw_ = 1, sin_yaw_ = 0;  ///< Of the origin's yaw (once, not per segment).
  std::vector<std::uint8_t> wall_;
};

}  // namespace auf::gp
