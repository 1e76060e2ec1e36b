#include "auf/robot/inflation/inflation.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "auf/core/error.hpp"
#include "grid_cv.hpp"

namespace auf::robot {

void InflationParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("InflationParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(robot_radius_m >= 0 && robot_radius_m <= 2, "robot_radius_m", robot_radius_m, "must be in [0, 2]");
  require(safety_margin_m >= 0 && safety_margin_m <= 1, "safety_margin_m", safety_margin_m, "must be in [0, 1]");
  require(min_free_area_m2 >= 0, "min_free_area_m2", min_free_area_m2, "must be >= 0");
}

bool InflatedMap::SegmentIsFree(const Point2d& a, const Point2d& b) const {
  const double length = DistanceM(a, b);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * geometry.resolution_m))));
  for (int k = 0; k <= steps; ++k) {
    const auto cell = geometry.CellAt(a + (b - a) * (static_cast<double>(k) / steps));
    if (!cell || !free[geometry.Offset(*cell)]) return false;
  }
  return true;
}

OccupancyGrid ReachableMap(const OccupancyGrid& map, const InflatedMap& inflated) {
  AUF_CHECK(inflated.free.size() == map.cells().size()) << "map and inflated map differ in size";
  OccupancyGrid out(map.width_cells(), map.height_cells(), map.resolution_m(), map.origin(), OccupancyGrid::kOccupied);
  for (std::size_t i = 0; i < inflated.free.size(); ++i) {
    if (inflated.free[i]) out.cells()[i] = OccupancyGrid::kFree;
  }
  return out;
}

InflatedMap InflateMap(const OccupancyGrid& map, const InflationParams& params, std::optional<Point2d> start_m) {
  params.Validate();
  AUF_CHECK(!map.empty()) << "empty map";
  const int w = map.width_cells(), h = map.height_cells();
  const double res = map.resolution_m();
  cv::Mat free_mask = detail::FreeMask(map);
  // Speckle: free components too small to matter are treated as obstacles.
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(free_mask, labels, stats, centroids, 8, CV_32S);
  const double min_cells = params.min_free_area_m2 / (res * res);
  for (int label = 1; label < n; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < min_cells) free_mask.setTo(0, labels == label);
  }
  // Exact Euclidean distance to the nearest non-free cell, in cells.
  cv::Mat distance;
  cv::distanceTransform(free_mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const double radius_cells = (params.robot_radius_m + params.safety_margin_m) / res;
  cv::Mat inflated = distance > radius_cells;
  // Reachability: keep the component of the start, or the largest.
  const int m = cv::connectedComponentsWithStats(inflated, labels, stats, centroids, 8, CV_32S);
  if (m <= 1) throw EmptyCoverage("inflation: no free space left after inflating by " + std::to_string(radius_cells * res) + " m");
  int keep = 1;
  if (start_m) {
    const auto cell = map.CellAt(*start_m);
    if (!cell || labels.at<int>(cell->row, cell->col) == 0) {
      throw RegionUnreachable("inflation: the start point is not in the robot's free space");
    }
    keep = labels.at<int>(cell->row, cell->col);
  } else {
    for (int label = 2; label < m; ++label) {
      if (stats.at<int>(label, cv::CC_STAT_AREA) > stats.at<int>(keep, cv::CC_STAT_AREA)) keep = label;
    }
  }
  InflatedMap out;
  out.geometry = GridGeometry{w, h, res, map.origin().position_m};
  out.free.assign(out.geometry.size(), 0);
  out.clearance_m.assign(out.geometry.size(), 0.0f);
  out.removed_islands = static_cast<std::size_t>(m - 2);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t at = out.geometry.Offset({c, r});
      out.free[at] = labels.at<int>(r, c) == keep ? 1 : 0;
      out.clearance_m[at] = static_cast<float>(distance.at<float>(r, c) * res);
    }
  }
  return out;
}

}  // namespace auf::robot
