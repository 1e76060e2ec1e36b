#include "auf/robot/grid_layout/grid_layout.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/min_quadrilateral_2.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

void GridLayoutParams::Validate() const {
  if (!(spacing_m >= 0.1 && spacing_m <= 10)) {
    throw ConfigError("GridLayoutParams.spacing_m = " + std::to_string(spacing_m) + ": must be in [0.1, 10]");
  }
  if (!(isotropy_ratio >= 1 && isotropy_ratio <= 100)) {
    throw ConfigError("GridLayoutParams.isotropy_ratio = " + std::to_string(isotropy_ratio) + ": must be in [1, 100]");
  }
  if (!(snap_radius_m >= 0 && snap_radius_m <= spacing_m)) {
    throw ConfigError("GridLayoutParams.snap_radius_m = " + std::to_string(snap_radius_m) + ": must be in [0, spacing_m]");
  }
}

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// Direction of the longer side of the minimum-area rectangle around the cells' corners.
double MinimumRectangleAxis(const std::vector<Point2d>& cells, double res) {
  std::vector<Kernel::Point_2> corners;
  corners.reserve(cells.size() * 4);
  for (const Point2d& p : cells) {
    for (int k = 0; k < 4; ++k) {
      corners.emplace_back(p.x() + (k % 2 ? 0.5 : -0.5) * res, p.y() + (k / 2 ? 0.5 : -0.5) * res);
    }
  }
  std::vector<Kernel::Point_2> hull;
  CGAL::convex_hull_2(corners.begin(), corners.end(), std::back_inserter(hull));
  if (hull.size() < 3) return 0.0;
  std::vector<Kernel::Point_2> rectangle;
  CGAL::min_rectangle_2(hull.begin(), hull.end(), std::back_inserter(rectangle));
  const Point2d a(rectangle[0].x(), rectangle[0].y()), b(rectangle[1].x(), rectangle[1].y()),
      c(rectangle[2].x(), rectangle[2].y());
  const Point2d side = (b - a).norm() >= (c - b).norm() ? b - a : c - b;
  return std::atan2(side.y(), side.x());
}

// The plan of one region from its reachable cells (centres, row-major order).
RegionSurveyPlan LayOutCells(const RegionLabels& regions, std::int32_t id, const std::vector<Point2d>& cells,
                             const InflatedMap& free, const GridLayoutParams& params) {
  const GridGeometry& g = regions.geometry;
  RegionSurveyPlan plan;
  plan.region_id = id;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Point2d& p : cells) mean += p;
  mean /= static_cast<double>(cells.size());
  plan.centroid_m = mean;
  switch (params.axis) {
    case AxisMethod::kPca: {
      Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
      for (const Point2d& p : cells) covariance += (p - mean) * (p - mean).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
      const Eigen::Vector2d major = solver.eigenvectors().col(1);  // largest eigenvalue last
      plan.axis_rad = std::atan2(major.y(), major.x());
      // A nearly square region has no stable principal axis (a door bulge can turn it by tens of
      // degrees): its walls, through the minimum-area rectangle, decide instead.
      if (solver.eigenvalues()(1) < params.isotropy_ratio * solver.eigenvalues()(0)) {
        plan.axis_rad = MinimumRectangleAxis(cells, g.resolution_m);
      }
      break;
    }
    case AxisMethod::kMinimumAreaRectangle: plan.axis_rad = MinimumRectangleAxis(cells, g.resolution_m); break;
    case AxisMethod::kAxisAligned: plan.axis_rad = 0.0; break;
  }
  // One direction for an axis (theta and theta + pi are the same axis): (-pi/2, pi/2].
  if (plan.axis_rad <= -M_PI / 2) plan.axis_rad += M_PI;
  if (plan.axis_rad > M_PI / 2) plan.axis_rad -= M_PI;
  const Eigen::Vector2d along(std::cos(plan.axis_rad), std::sin(plan.axis_rad)), across(-along.y(), along.x());
  double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  for (const Point2d& p : cells) {
    const double u = (p - mean).dot(along), v = (p - mean).dot(across);
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  plan.length_along_m = u_hi - u_lo + g.resolution_m;
  plan.length_across_m = v_hi - v_lo + g.resolution_m;
  // A lattice centred on the rectangle.
  const double s = params.spacing_m;
  // Lattice points so that every cell centre is within about half a spacing of a lane and of a
  // point along it; up to 15 % of a spacing more is tolerated rather than squeezing an extra lane
  // along an edge (rasterised rotated walls make extents a little longer than they are).
  const int n_u = std::max(1, static_cast<int>(std::ceil((u_hi - u_lo) / s - 0.15)));
  const int n_v = std::max(1, static_cast<int>(std::ceil((v_hi - v_lo) / s - 0.15)));
  const double u0 = (u_lo + u_hi) / 2 - (n_u - 1) * s / 2, v0 = (v_lo + v_hi) / 2 - (n_v - 1) * s / 2;
  // Free cells of the region per lattice cell, to snap points that fall on obstacles.
  std::map<std::pair<int, int>, std::vector<Point2d>> by_lattice_cell;
  for (const Point2d& p : cells) {
    const double u = (p - mean).dot(along), v = (p - mean).dot(across);
    const int i = static_cast<int>(std::lround((u - u0) / s)), j = static_cast<int>(std::lround((v - v0) / s));
    by_lattice_cell[{i, j}].push_back(p);
  }
  // Lattice points per lane (constant v), in u order, each with its lattice column.
  struct Run {
    int lane;
    int first_column, last_column;
    std::vector<Point2d> points;
  };
  std::vector<std::vector<Run>> runs(static_cast<std::size_t>(n_v));
  for (int j = 0; j < n_v; ++j) {
    for (int i = 0; i < n_u; ++i) {
      const Point2d ideal = mean + (u0 + i * s) * along + (v0 + j * s) * across;
      std::optional<Point2d> point;
      const auto cell = g.CellAt(ideal);
      if (cell && regions.at(*cell) == id && free.free[g.Offset(*cell)]) {
        point = g.CellCenter(*cell);
      } else if (const auto it = by_lattice_cell.find({i, j}); it != by_lattice_cell.end()) {
        double best_d = params.snap_radius_m + 1e-9;
        for (const Point2d& p : it->second) {
          const double d = DistanceM(p, ideal);
          if (d <= best_d) {
            best_d = d;
            point = p;
          }
        }
      }
      if (!point) continue;
      // A lane breaks into runs where a column is missing or the straight way is blocked.
      std::vector<Run>& lane = runs[static_cast<std::size_t>(j)];
      if (!lane.empty() && lane.back().last_column == i - 1 && free.SegmentIsFree(lane.back().points.back(), *point)) {
        lane.back().last_column = i;
        lane.back().points.push_back(*point);
      } else {
        lane.push_back(Run{j, i, i, {*point}});
      }
    }
  }
  // Boustrophedon cells (Choset's decomposition on the lattice): a run continues the cell of the
  // run before it in the previous lane when they overlap and neither has another partner there.
  auto overlaps = [](const Run& a, const Run& b) { return a.first_column <= b.last_column + 1 && b.first_column <= a.last_column + 1; };
  std::vector<std::vector<const Run*>> cells_of_runs;
  std::vector<int> cell_of_previous;  // per run of the previous lane
  for (int j = 0; j < n_v; ++j) {
    const std::vector<Run>& lane = runs[static_cast<std::size_t>(j)];
    const std::vector<Run>* previous = j > 0 ? &runs[static_cast<std::size_t>(j - 1)] : nullptr;
    std::vector<int> cell_of_current(lane.size(), -1);
    for (std::size_t k = 0; k < lane.size(); ++k) {
      int partner = -1, partners = 0;
      if (previous) {
        for (std::size_t q = 0; q < previous->size(); ++q) {
          if (overlaps(lane[k], (*previous)[q])) {
            partner = static_cast<int>(q);
            ++partners;
          }
        }
      }
      bool continues = partners == 1;
      if (continues) {
        int back_partners = 0;
        for (const Run& other : lane) back_partners += overlaps(other, (*previous)[static_cast<std::size_t>(partner)]) ? 1 : 0;
        continues = back_partners == 1 && free.SegmentIsFree((*previous)[static_cast<std::size_t>(partner)].points.back(),
                                                              lane[k].points.front());
      }
      if (continues) {
        cell_of_current[k] = cell_of_previous[static_cast<std::size_t>(partner)];
      } else {
        cell_of_current[k] = static_cast<int>(cells_of_runs.size());
        cells_of_runs.emplace_back();
      }
      cells_of_runs[static_cast<std::size_t>(cell_of_current[k])].push_back(&lane[k]);
    }
    cell_of_previous = std::move(cell_of_current);
  }
  // Each cell in boustrophedon order; cells chained nearest-first, each from either end.
  std::vector<std::vector<Point2d>> sweeps;
  for (const auto& cell : cells_of_runs) {
    std::vector<Point2d> sweep;
    for (std::size_t k = 0; k < cell.size(); ++k) {
      std::vector<Point2d> lane = cell[k]->points;
      if (k % 2 == 1) std::reverse(lane.begin(), lane.end());
      sweep.insert(sweep.end(), lane.begin(), lane.end());
    }
    sweeps.push_back(std::move(sweep));
  }
  std::vector<bool> used(sweeps.size(), false);
  for (std::size_t step = 0; step < sweeps.size(); ++step) {
    std::size_t best = 0;
    bool reverse = false;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < sweeps.size(); ++k) {
      if (used[k]) continue;
      if (plan.grid_points_m.empty()) {
        best = k;
        break;
      }
      for (bool flip : {false, true}) {
        const double d = DistanceM(plan.grid_points_m.back(), flip ? sweeps[k].back() : sweeps[k].front());
        if (d < best_d) {
          best_d = d;
          best = k;
          reverse = flip;
        }
      }
    }
    used[best] = true;
    if (reverse) std::reverse(sweeps[best].begin(), sweeps[best].end());
    plan.grid_points_m.insert(plan.grid_points_m.end(), sweeps[best].begin(), sweeps[best].end());
  }
  if (plan.grid_points_m.empty()) {
    // A region narrower than the lattice: one point at its best-cleared cell.
    const Point2d* best = &cells.front();
    double best_clearance = -1;
    for (const Point2d& p : cells) {
      const double clearance = free.clearance_m[g.Offset(*g.CellAt(p))];
      if (clearance > best_clearance) {
        best_clearance = clearance;
        best = &p;
      }
    }
    plan.grid_points_m.push_back(*best);
  }
  return plan;
}

void CheckSizes(const RegionLabels& regions, const InflatedMap& free) {
  AUF_CHECK(regions.geometry.width_cells == free.geometry.width_cells &&
            regions.geometry.height_cells == free.geometry.height_cells)
      << "regions and free space differ in size";
}

}  // namespace

RegionSurveyPlan LayOutRegionGrid(const RegionLabels& regions, std::int32_t id, const InflatedMap& free,
                                  const GridLayoutParams& params) {
  params.Validate();
  CheckSizes(regions, free);
  const GridGeometry& g = regions.geometry;
  std::vector<Point2d> cells;
  for (int r = 0; r < g.height_cells; ++r) {
    for (int c = 0; c < g.width_cells; ++c) {
      const std::size_t at = g.Offset({c, r});
      if (regions.labels[at] == id && free.free[at]) cells.push_back(g.CellCenter({c, r}));
    }
  }
  if (cells.empty()) throw EmptyCoverage("region " + std::to_string(id) + " has no cell the robot can reach");
  return LayOutCells(regions, id, cells, free, params);
}

std::vector<RegionSurveyPlan> LayOutGrids(const RegionLabels& regions, const InflatedMap& free, const GridLayoutParams& params) {
  params.Validate();
  CheckSizes(regions, free);
  const GridGeometry& g = regions.geometry;
  std::map<std::int32_t, std::vector<Point2d>> cells;
  for (int r = 0; r < g.height_cells; ++r) {
    for (int c = 0; c < g.width_cells; ++c) {
      const std::size_t at = g.Offset({c, r});
      if (regions.labels[at] != 0 && free.free[at]) cells[regions.labels[at]].push_back(g.CellCenter({c, r}));
    }
  }
  std::vector<RegionSurveyPlan> plans;
  for (const auto& [id, region_cells] : cells) plans.push_back(LayOutCells(regions, id, region_cells, free, params));
  return plans;
}

}  // namespace auf::robot
