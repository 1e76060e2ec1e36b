#include "auf/robot/coverage/coverage_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

void CoveragePlannerParams::Validate() const {
  grid.Validate();
  if (!(planning_cell_m > 0 && planning_cell_m <= 1)) {
    throw ConfigError("CoveragePlannerParams.planning_cell_m = " + std::to_string(planning_cell_m) + ": must be in (0, 1]");
  }
  if (!(turn_threshold_rad > 0 && turn_threshold_rad < M_PI)) {
    throw ConfigError("CoveragePlannerParams.turn_threshold_rad = " + std::to_string(turn_threshold_rad) + ": must be in (0, pi)");
  }
  if (!(coverage_radius_m > 0)) {
    throw ConfigError("CoveragePlannerParams.coverage_radius_m = " + std::to_string(coverage_radius_m) + ": must be > 0");
  }
}

int CountTurns(const std::vector<Point2d>& polyline, double threshold_rad) {
  int turns = 0;
  std::optional<double> heading;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const Point2d d = polyline[i] - polyline[i - 1];
    if (d.norm() < 1e-6) continue;
    const double h = std::atan2(d.y(), d.x());
    if (heading) {
      double change = std::abs(h - *heading);
      if (change > M_PI) change = 2 * M_PI - change;
      if (change > threshold_rad) ++turns;
    }
    heading = h;
  }
  return turns;
}

double CoveragePercent(const std::vector<Point2d>& polyline, const InflatedMap& free, double radius_m) {
  const GridGeometry& g = free.geometry;
  cv::Mat not_path(g.height_cells, g.width_cells, CV_8U, cv::Scalar(255));
  auto pixel = [&g](const Point2d& p) {
    return cv::Point(static_cast<int>(std::floor((p.x() - g.origin_m.x()) / g.resolution_m)),
                     static_cast<int>(std::floor((p.y() - g.origin_m.y()) / g.resolution_m)));
  };
  for (std::size_t i = 0; i < polyline.size(); ++i) {
    const cv::Point a = pixel(polyline[i]);
    const cv::Point b = pixel(polyline[i + 1 < polyline.size() ? i + 1 : i]);
    cv::line(not_path, a, b, cv::Scalar(0), 1, cv::LINE_8);
  }
  cv::Mat distance;
  cv::distanceTransform(not_path, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  std::size_t reachable = 0, covered = 0;
  const float limit = static_cast<float>(radius_m / g.resolution_m);
  for (int r = 0; r < g.height_cells; ++r) {
    for (int c = 0; c < g.width_cells; ++c) {
      if (!free.free[g.Offset({c, r})]) continue;
      ++reachable;
      if (distance.at<float>(r, c) <= limit) ++covered;
    }
  }
  return reachable ? 100.0 * static_cast<double>(covered) / static_cast<double>(reachable) : 0.0;
}

namespace {

// A* on a coarse copy of the free space; paths straightened by line of sight on the fine grid.
class PathFinder {
 public:
  PathFinder(const InflatedMap& free, double cell_m) : free_(free) {
    const GridGeometry& g = free.geometry;
    factor_ = std::max(1, static_cast<int>(std::lround(cell_m / g.resolution_m)));
    w_ = (g.width_cells + factor_ - 1) / factor_;
    h_ = (g.height_cells + factor_ - 1) / factor_;
    open_.assign(static_cast<std::size_t>(w_) * h_, 0);
    for (int r = 0; r < h_; ++r) {
      for (int c = 0; c < w_; ++c) {
        const CellIndex centre{std::min(g.width_cells - 1, c * factor_ + factor_ / 2), std::min(g.height_cells - 1, r * factor_ + factor_ / 2)};
        open_[static_cast<std::size_t>(r) * w_ + c] = free.free[g.Offset(centre)];
      }
    }
  }

  bool LineOfSight(const Point2d& a, const Point2d& b) const { return free_.SegmentIsFree(a, b); }

  // Waypoints from a to b (both excluded), or nullopt when b cannot be reached.
  std::optional<std::vector<Point2d>> Between(const Point2d& a, const Point2d& b) const {
    if (LineOfSight(a, b)) return std::vector<Point2d>{};
    const auto start = Coarse(a), goal = Coarse(b);
    if (!start || !goal) return std::nullopt;
    const std::size_t n = open_.size();
    std::vector<float> cost(n, std::numeric_limits<float>::infinity());
    std::vector<int> parent(n, -1);
    using Item = std::pair<float, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    const int gr = *goal / w_, gc = *goal % w_;
    auto heuristic = [&](int i) {
      const int dr = std::abs(i / w_ - gr), dc = std::abs(i % w_ - gc);
      return static_cast<float>(std::max(dr, dc) + (M_SQRT2 - 1) * std::min(dr, dc));
    };
    cost[static_cast<std::size_t>(*start)] = 0;
    queue.push({heuristic(*start), *start});
    bool found = false;
    while (!queue.empty()) {
      const auto [f, i] = queue.top();
      queue.pop();
      if (i == *goal) {
        found = true;
        break;
      }
      const float here = cost[static_cast<std::size_t>(i)];
      if (f - heuristic(i) > here + 1e-4f) continue;
      const int r = i / w_, c = i % w_;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dr == 0 && dc == 0) continue;
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= h_ || cc >= w_) continue;
          const int j = rr * w_ + cc;
          if (!open_[static_cast<std::size_t>(j)]) continue;
          // No corner cutting: a diagonal step needs both side cells open.
          if (dr != 0 && dc != 0 && (!open_[static_cast<std::size_t>(r * w_ + cc)] || !open_[static_cast<std::size_t>(rr * w_ + c)])) continue;
          const float step = (dr != 0 && dc != 0) ? static_cast<float>(M_SQRT2) : 1.0f;
          if (here + step < cost[static_cast<std::size_t>(j)]) {
            cost[static_cast<std::size_t>(j)] = here + step;
            parent[static_cast<std::size_t>(j)] = i;
            queue.push({here + step + heuristic(j), j});
          }
        }
      }
    }
    if (!found) return std::nullopt;
    std::vector<Point2d> raw;
    for (int i = parent[static_cast<std::size_t>(*goal)]; i >= 0 && i != *start; i = parent[static_cast<std::size_t>(i)]) raw.push_back(Centre(i));
    std::reverse(raw.begin(), raw.end());
    // String pulling: from each kept point, jump to the farthest point still in sight.
    std::vector<Point2d> chain;
    chain.push_back(a);
    chain.insert(chain.end(), raw.begin(), raw.end());
    chain.push_back(b);
    std::vector<Point2d> out;
    std::size_t from = 0;
    while (from + 1 < chain.size()) {
      std::size_t to = chain.size() - 1;
      while (to > from + 1 && !LineOfSight(chain[from], chain[to])) --to;
      if (to != chain.size() - 1) out.push_back(chain[to]);
      from = to;
    }
    return out;
  }

 private:
  std::optional<int> Coarse(const Point2d& p) const {
    const GridGeometry& g = free_.geometry;
    const auto cell = g.CellAt(p);
    if (!cell) return std::nullopt;
    const int c = cell->col / factor_, r = cell->row / factor_;
    // The nearest open coarse cell (the point's own may be closed by the coarse sampling).
    for (int radius = 0; radius <= 3; ++radius) {
      for (int dr = -radius; dr <= radius; ++dr) {
        for (int dc = -radius; dc <= radius; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= h_ || cc >= w_) continue;
          if (open_[static_cast<std::size_t>(rr * w_ + cc)]) return rr * w_ + cc;
        }
      }
    }
    return std::nullopt;
  }
  Point2d Centre(int i) const {
    const GridGeometry& g = free_.geometry;
    const int c = std::min(g.width_cells - 1, (i % w_) * factor_ + factor_ / 2);
    const int r = std::min(g.height_cells - 1, (i / w_) * factor_ + factor_ / 2);
    return g.CellCenter({c, r});
  }

  const InflatedMap& free_;
  int factor_ = 1, w_ = 0, h_ = 0;
  std::vector<std::uint8_t> open_;
};

// A region in the tour, traversed forwards or backwards.
struct Visit {
  std::size_t region;
  bool reversed;
};

Point2d Entry(const std::vector<RegionSurveyPlan>& plans, const Visit& v) {
  const auto& points = plans[v.region].grid_points_m;
  return v.reversed ? points.back() : points.front();
}
Point2d Exit(const std::vector<RegionSurveyPlan>& plans, const Visit& v) {
  const auto& points = plans[v.region].grid_points_m;
  return v.reversed ? points.front() : points.back();
}

std::vector<Visit> OrderRegions(const std::vector<RegionSurveyPlan>& plans, const Point2d& start) {
  std::vector<Visit> tour;
  std::vector<bool> done(plans.size(), false);
  Point2d at = start;
  for (std::size_t step = 0; step < plans.size(); ++step) {
    double best = std::numeric_limits<double>::infinity();
    Visit choice{0, false};
    for (std::size_t k = 0; k < plans.size(); ++k) {
      if (done[k]) continue;
      for (bool reversed : {false, true}) {
        const double d = DistanceM(at, Entry(plans, {k, reversed}));
        if (d < best) {
          best = d;
          choice = {k, reversed};
        }
      }
    }
    done[choice.region] = true;
    tour.push_back(choice);
    at = Exit(plans, choice);
  }
  // 2-opt: reversing a stretch of the tour also reverses each region in it.
  auto link = [&](const Point2d& from, const Visit& v) { return DistanceM(from, Entry(plans, v)); };
  for (int pass = 0; pass < 50; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i < tour.size(); ++i) {
      const Point2d before = i == 0 ? start : Exit(plans, tour[i - 1]);
      for (std::size_t j = i + 1; j < tour.size(); ++j) {
        const double old_cost = link(before, tour[i]) + (j + 1 < tour.size() ? link(Exit(plans, tour[j]), tour[j + 1]) : 0.0);
        const Visit first_flipped{tour[j].region, !tour[j].reversed};
        const Visit last_flipped{tour[i].region, !tour[i].reversed};
        const double new_cost =
            link(before, first_flipped) + (j + 1 < tour.size() ? link(Exit(plans, last_flipped), tour[j + 1]) : 0.0);
        if (new_cost + 1e-9 < old_cost) {
          std::reverse(tour.begin() + static_cast<std::ptrdiff_t>(i), tour.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          for (std::size_t k = i; k <= j; ++k) tour[k].reversed = !tour[k].reversed;
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  return tour;
}

}  // namespace

ResurveyPath PlanResurveyPath(const std::vector<Point2d>& points, const InflatedMap& free, const Point2d& start_m,
                              const CoveragePlannerParams& params) {
  params.Validate();
  // Each point is a one-point "region": the region tour orders them.
  std::vector<RegionSurveyPlan> singles;
  std::vector<std::size_t> original;
  ResurveyPath out;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto cell = free.geometry.CellAt(points[k]);
    if (!cell || !free.free[free.geometry.Offset(*cell)]) {
      ++out.unreachable_points;
      continue;
    }
    RegionSurveyPlan single;
    single.region_id = static_cast<std::int32_t>(k);
    single.centroid_m = points[k];
    single.grid_points_m = {points[k]};
    singles.push_back(single);
    original.push_back(k);
  }
  const PathFinder finder(free, params.planning_cell_m);
  out.path.waypoints_m.push_back(start_m);
  for (const Visit& visit : OrderRegions(singles, start_m)) {
    const Point2d& point = singles[visit.region].grid_points_m.front();
    const auto link = finder.Between(out.path.waypoints_m.back(), point);
    if (!link) {
      ++out.unreachable_points;
      continue;
    }
    out.path.waypoints_m.insert(out.path.waypoints_m.end(), link->begin(), link->end());
    out.path.survey_waypoints.push_back(out.path.waypoints_m.size());
    out.path.waypoints_m.push_back(point);
    out.visited.push_back(original[visit.region]);
  }
  return out;
}

CoveragePlan PlanCoverage(const RegionLabels& regions, const InflatedMap& free, const CoveragePlannerParams& params,
                          std::optional<Point2d> start_m) {
  params.Validate();
  std::vector<RegionSurveyPlan> plans = LayOutGrids(regions, free, params.grid);
  if (plans.empty()) throw EmptyCoverage("coverage planning: no region has a cell the robot can reach");
  if (!start_m) {
    // The centroid of the region with the most grid points, at its nearest grid point.
    const auto largest = std::max_element(plans.begin(), plans.end(), [](const auto& a, const auto& b) {
      return a.grid_points_m.size() < b.grid_points_m.size();
    });
    start_m = largest->grid_points_m.front();
  }
  const PathFinder finder(free, params.planning_cell_m);
  CoveragePlan out;
  out.path.waypoints_m.push_back(*start_m);
  for (const Visit& visit : OrderRegions(plans, *start_m)) {
    RegionSurveyPlan plan = plans[visit.region];
    if (visit.reversed) std::reverse(plan.grid_points_m.begin(), plan.grid_points_m.end());
    const auto approach = finder.Between(out.path.waypoints_m.back(), plan.grid_points_m.front());
    if (!approach) {
      ++out.unreachable_regions;
      continue;
    }
    out.path.waypoints_m.insert(out.path.waypoints_m.end(), approach->begin(), approach->end());
    for (std::size_t k = 0; k < plan.grid_points_m.size(); ++k) {
      const Point2d& point = plan.grid_points_m[k];
      if (k > 0) {
        const auto link = finder.Between(out.path.waypoints_m.back(), point);
        if (!link) continue;  // a point cut off inside its own region is skipped
        out.path.waypoints_m.insert(out.path.waypoints_m.end(), link->begin(), link->end());
      }
      out.path.survey_waypoints.push_back(out.path.waypoints_m.size());
      out.path.waypoints_m.push_back(point);
    }
    out.path.regions.push_back(std::move(plan));
  }
  out.path_length_m = out.path.LengthM();
  out.turns = CountTurns(out.path.waypoints_m, params.turn_threshold_rad);
  out.coverage_pct = CoveragePercent(out.path.waypoints_m, free, params.coverage_radius_m);
  return out;
}

}  // namespace auf::robot
