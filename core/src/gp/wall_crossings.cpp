#include "auf/core/gp/wall_crossings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "auf/core/error.hpp"

namespace auf::gp {

WallCrossings::WallCrossings(const OccupancyGrid& grid, int occupied_percent)
    : width_(grid.width_cells()),
      height_(grid.height_cells()),
      resolution_m_(grid.resolution_m()),
      origin_(grid.origin()),
      cos_yaw_(std::cos(grid.origin().yaw_rad)),
      sin_yaw_(std::sin(grid.origin().yaw_rad)) {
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
  const double c = cos_yaw_, s = sin_yaw_;
  auto local = [&](const Point2d& p) {
    const Point2d d = p - origin_.position_m;
    return Point2d((c * d.x() + s * d.y()) / resolution_m_, (-s * d.x() + c * d.y()) / resolution_m_);
  };
  Point2d a = local(from_m), b = local(to_m);
  // Clipped to the grid (Liang-Barsky), so the traversal is at most width + height cells long
  // whatever the points.
  double t0 = 0, t1 = 1;
  const Point2d d = b - a;
  const double low[2] = {0, 0}, high[2] = {static_cast<double>(width_), static_cast<double>(height_)};
  for (int axis = 0; axis < 2; ++axis) {
    if (d(axis) == 0) {
      if (a(axis) < low[axis] || a(axis) >= high[axis]) return 0;
      continue;
    }
    double enter = (low[axis] - a(axis)) / d(axis), leave = (high[axis] - a(axis)) / d(axis);
    if (enter > leave) std::swap(enter, leave);
    t0 = std::max(t0, enter);
    t1 = std::min(t1, leave);
  }
  if (t0 >= t1) return 0;
  const bool start_inside = t0 == 0, end_inside = t1 == 1;
  auto inside = [&](const Point2d& p) {
    return Point2d(std::clamp(p.x(), 0.0, std::nextafter(high[0], 0.0)), std::clamp(p.y(), 0.0, std::nextafter(high[1], 0.0)));
  };
  const Point2d clipped_a = inside(a + t0 * d), clipped_b = inside(a + t1 * d);
  a = clipped_a;
  b = clipped_b;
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
  // The start's own run does not count; where the segment enters the grid from outside, a wall at
  // the edge is crossed.
  bool in_wall = Wall(col, row);
  bool counted_run = in_wall && !start_inside;  // the current run was counted
  int walls = counted_run ? 1 : 0;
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
  if (in_wall && counted_run && end_inside) --walls;  // the end's own run does not count
  return walls;
}

}  // namespace auf::gp
