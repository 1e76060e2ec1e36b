#pragma once
/// \file
/// Occupancy grid map with resolution and origin, in the ROS nav_msgs/OccupancyGrid convention:
/// cell values -1 = unknown, 0 = free, 100 = occupied, 1..99 = occupancy probability in percent.
/// Row 0 is the row of lowest y (the image's bottom row); ROS map images store the top row first.

#include <cstdint>
#include <optional>
#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf {

class OccupancyGrid {
 public:
  static constexpr std::int8_t kUnknown = -1;
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;

  OccupancyGrid() = default;
  /// \param width_cells, height_cells grid size, >= 1 each.
  /// \param resolution_m cell edge in metres, finite and > 0.
  /// \param origin pose of the lower-left corner of cell (0, 0) in the map frame.
  /// \param fill initial value of every cell.
  /// \throws ConfigError on a non-positive size or resolution.
  OccupancyGrid(int width_cells, int height_cells, double resolution_m, Pose2d origin = {},
                std::int8_t fill = kUnknown);

  int width_cells() const { return width_cells_; }
  int height_cells() const { return height_cells_; }
  double resolution_m() const { return resolution_m_; }
  const Pose2d& origin() const { return origin_; }
  double width_m() const { return width_cells_ * resolution_m_; }
  double height_m() const { return height_cells_ * resolution_m_; }
  bool empty() const { return cells_.empty(); }

  bool Contains(CellIndex cell) const {
    return cell.col >= 0 && cell.row >= 0 && cell.col < width_cells_ && cell.row < height_cells_;
  }
  /// Value of a cell. \pre Contains(cell).
  std::int8_t at(CellIndex cell) const { return cells_[Offset(cell)]; }
  std::int8_t& at(CellIndex cell) { return cells_[Offset(cell)]; }
  bool IsFree(CellIndex cell) const { return Contains(cell) && at(cell) == kFree; }
  bool IsOccupied(CellIndex cell) const { return Contains(cell) && at(cell) == kOccupied; }

  /// Centre of a cell in the map frame, metres (the origin's yaw is honoured).
  Point2d CellCenter(CellIndex cell) const;
  /// Cell containing a map-frame point, or nullopt outside the grid.
  std::optional<CellIndex> CellAt(const Point2d& point_in_map) const;

  /// Row-major values, row 0 first.
  const std::vector<std::int8_t>& cells() const { return cells_; }
  std::vector<std::int8_t>& cells() { return cells_; }

  /// Number of cells with the given value.
  std::size_t Count(std::int8_t value) const;

  bool operator==(const OccupancyGrid&) const;

 private:
  std::size_t Offset(CellIndex cell) const {
    return static_cast<std::size_t>(cell.row) * static_cast<std::size_t>(width_cells_) +
           static_cast<std::size_t>(cell.col);
  }

  int width_cells_ = 0;
  int height_cells_ = 0;
  double resolution_m_ = 0.05;
  Pose2d origin_;
  double yaw_cos_ = 1.0, yaw_sin_ = 0.0;  ///< Of origin_.yaw_rad (CellAt is called per ray step).
  std::vector<std::int8_t> cells_;
};

}  // namespace auf
