#include "auf/robot/segmentation/free_space.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "auf/core/error.hpp"
#include "grid_cv.hpp"

namespace auf::robot {

void FreeSpaceParams::Validate() const {
  if (!(level_step_m > 0 && level_step_m <= 1)) {
    throw ConfigError("FreeSpaceParams.level_step_m = " + std::to_string(level_step_m) + ": must be in (0, 1]");
  }
}

ScalarField ComputeFreeSpaceImage(const OccupancyGrid& map, const FreeSpaceParams& params) {
  params.Validate();
  AUF_CHECK(!map.empty()) << "empty map";
  const int w = map.width_cells(), h = map.height_cells();
  const double res = map.resolution_m();
  cv::Mat free_mask = detail::FreeMask(map);
  // Clearance of every cell centre (distance to the nearest non-free cell), in cells. Comparisons
  // stay in cells with a small tolerance: float metres would decide boundary cells by rounding.
  constexpr double kToleranceCells = 1e-3;
  cv::Mat clearance;
  cv::distanceTransform(free_mask, clearance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  double max_clearance_cells = 0;
  cv::minMaxLoc(clearance, nullptr, &max_clearance_cells);
  const double max_clearance = max_clearance_cells * res;
  ScalarField out;
  out.geometry = GridGeometry{w, h, res, map.origin().position_m};
  out.values.assign(out.geometry.size(), 0.0);
  cv::Mat assigned = cv::Mat::zeros(h, w, CV_8U);
  const double step = params.level_step_m;
  for (int level = static_cast<int>(std::floor(max_clearance / step + 1e-9)); level >= 1; --level) {
    const double radius = level * step;
    const double radius_cells = radius / res;
    // Centres whose disc of this radius fits; their discs cover the cells within the radius.
    cv::Mat centres = clearance >= radius_cells - kToleranceCells;
    if (cv::countNonZero(centres) == 0) continue;
    cv::Mat not_centres = centres == 0;
    cv::Mat distance_to_centre;
    cv::distanceTransform(not_centres, distance_to_centre, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::Mat covered = (distance_to_centre <= radius_cells + kToleranceCells) & (free_mask > 0) & (assigned == 0);
    for (int r = 0; r < h; ++r) {
      const std::uint8_t* row = covered.ptr<std::uint8_t>(r);
      for (int c = 0; c < w; ++c) {
        if (row[c]) out.values[out.geometry.Offset({c, r})] = radius;
      }
    }
    assigned |= covered;
  }
  return out;
}

}  // namespace auf::robot
