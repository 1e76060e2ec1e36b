#include "auf/core/types/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "auf/core/error.hpp"

namespace auf {

OccupancyGrid::OccupancyGrid(int width_cells, int height_cells, double resolution_m, Pose2d origin,
                             std::int8_t fill)
    : width_cells_(width_cells),
      height_cells_(height_cells),
      resolution_m_(resolution_m),
      origin_(origin),
      yaw_cos_(std::cos(origin.yaw_rad)),
      yaw_sin_(std::sin(origin.yaw_rad)) {
  if (width_cells < 1 || height_cells < 1) {
    throw ConfigError("OccupancyGrid: size " + std::to_string(width_cells) + " x " +
                      std::to_string(height_cells) + " cells: must be >= 1 x 1");
  }
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    throw ConfigError("OccupancyGrid: resolution_m = " + std::to_string(resolution_m) +
                      ": must be finite and > 0");
  }
  cells_.assign(static_cast<std::size_t>(width_cells) * static_cast<std::size_t>(height_cells),
                fill);
}

Point2d OccupancyGrid::CellCenter(CellIndex cell) const {
  const Point2d local((cell.col + 0.5) * resolution_m_, (cell.row + 0.5) * resolution_m_);
  const double c = yaw_cos_, s = yaw_sin_;
  return origin_.position_m + Point2d(c * local.x() - s * local.y(), s * local.x() + c * local.y());
}

std::optional<CellIndex> OccupancyGrid::CellAt(const Point2d& point_in_map) const {
  const Point2d d = point_in_map - origin_.position_m;
  const double c = yaw_cos_, s = yaw_sin_;
  const double lx = c * d.x() + s * d.y();
  const double ly = -s * d.x() + c * d.y();
  if (!std::isfinite(lx) || !std::isfinite(ly)) return std::nullopt;
  const double col = std::floor(lx / resolution_m_);
  const double row = std::floor(ly / resolution_m_);
  if (col < 0 || row < 0 || col >= width_cells_ || row >= height_cells_) return std::nullopt;
  return CellIndex{static_cast<int>(col), static_cast<int>(row)};
}

std::size_t OccupancyGrid::Count(std::int8_t value) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), value));
}

bool OccupancyGrid::operator==(const OccupancyGrid& other) const {
  return width_cells_ == other.width_cells_ && height_cells_ == other.height_cells_ &&
         resolution_m_ == other.resolution_m_ &&
         origin_.position_m == other.origin_.position_m && origin_.yaw_rad == other.origin_.yaw_rad &&
         cells_ == other.cells_;
}

}  // namespace auf
