#include "auf/core/gp/wall_crossings.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "auf/core/error.hpp"

namespace auf::gp {

WallCrossings::WallCrossings(const OccupancyGrid& grid, int occupied_percent)
    : width_(grid.width_cells()), height_(grid.height_cells()), resolution_m_(grid.resolution_m()), origin_(grid.origin()) {
  if (grid.empty()) throw ConfigError("gp::WallCrossings: the occupancy grid is empty");
  if (occupied_percent < 1 || occupied_percent > 100) {
    throw ConfigError("gp::WallCrossings: occupied_percent = " + std::to_string(occupied_percent) + ": must be in [1, 100]");
  }
  wall_.resize(grid.cells().size());
  for (std::size_t i = 0; i < wall_.size(); ++i) wall_[i] = grid.cells()[i] >= occupied_percent ? 1 : 0;
}

int WallCrossings::Count(const Point2d& from_m, const Point2d& to_m) const {
  if (!from_m.allFinite() || !to_m.allFinite()) return 0;
  // Into cell units of the grid's frame.
  const double c = std::cos(origin_.yaw_rad), s = std::sin(origin_.yaw_rad);
  auto local = [&](const Point2d& p) {
    const Point2d d = p - origin_.position_m;
    return Point2d((c * d.x() + s * d.y()) / resolution_m_, (-s * d.x() + c * d.y()) / resolution_m_);
  };
  const Point2d a = local(from_m), b = local(to_m);
  long col = static_cast<long>(std::floor(a.x())), row = static_cast<long>(std::floor(a.y()));
  const long end_col = static_cast<long>(std::floor(b.x())), end_row = static_cast<long>(std::floor(b.y()));
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const long step_col = dx > 0 ? 1 : -1, step_row = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parameter t along the segment (0 at a, 1 at b) of the next column and row boundary.
  const double delta_col = dx != 0 ? std::abs(1.0 / dx) : kInf;
  const double delta_row = dy != 0 ? std::abs(1.0 / dy) : kInf;
  double next_col = dx != 0 ? ((dx > 0 ? static_cast<double>(col + 1) : static_cast<double>(col)) - a.x()) / dx : kInf;
  double next_row = dy != 0 ? ((dy > 0 ? static_cast<double>(row + 1) : static_cast<double>(row)) - a.y()) / dy : kInf;
  const long steps = std::abs(end_col - col) + std::abs(end_row - row);
  bool in_wall = Wall(col, row);  // the start's own run does not count
  bool counted_run = false;       // the current run was counted
  int walls = 0;
  for (long k = 0; k < steps; ++k) {
    if (next_col < next_row) {
      col += step_col;
      next_col += delta_col;
    } else {
      row += step_row;
      next_row += delta_row;
    }
    const bool wall = Wall(col, row);
    if (wall && !in_wall) {
      ++walls;
      counted_run = true;
    } else if (!wall) {
      counted_run = false;
    }
    in_wall = wall;
  }
  if (in_wall && counted_run) --walls;  // the end's own run does not count
  return walls;
}

}  // namespace auf::gp
