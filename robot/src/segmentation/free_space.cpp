#include "auf/robot/segmentation/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "auf/core/error.hpp"
#include "grid_cv.hpp"
#include "segmentation/free_space_mask.hpp"

namespace auf::robot {

void FreeSpaceParams::Validate() const {
  if (!(level_step_m > 0 && level_step_m <= 1)) {
    throw ConfigError("FreeSpaceParams.level_step_m = " + std::to_string(level_step_m) + ": must be in (0, 1]");
  }
}

namespace {

// Side of the square blocks that bookkeeping runs on, in cells.
constexpr int kBlockCells = 16;
// Comparisons stay in cells with a small tolerance: float metres would decide boundary cells by
// rounding.
constexpr double kToleranceCells = 1e-3;

}  // namespace

ScalarField ComputeFreeSpaceImage(const OccupancyGrid& map, const FreeSpaceParams& params) {
  AUF_CHECK(!map.empty()) << "empty map";
  return detail::FreeSpaceFromMask(detail::FreeMask(map), GridGeometry{map.width_cells(), map.height_cells(), map.resolution_m(), map.origin().position_m}, params);
}

namespace detail {

ScalarField FreeSpaceFromMask(const cv::Mat& free_mask, const GridGeometry& geometry, const FreeSpaceParams& params) {
  params.Validate();
  const int w = free_mask.cols, h = free_mask.rows;
  AUF_CHECK(w == geometry.width_cells && h == geometry.height_cells) << "mask and geometry differ in size";
  const double res = geometry.resolution_m;
  // Clearance of every cell centre (distance to the nearest non-free cell), in cells.
  cv::Mat clearance;
  cv::distanceTransform(free_mask, clearance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  ScalarField out;
  out.geometry = geometry;
  out.values.assign(out.geometry.size(), 0.0);

  // Block bookkeeping: how many free cells of a block still wait for a value, and the largest
  // clearance in the block (an upper bound on the radius of any disc centred there).
  const int bw = (w + kBlockCells - 1) / kBlockCells, bh = (h + kBlockCells - 1) / kBlockCells;
  cv::Mat waiting = cv::Mat::zeros(bh, bw, CV_32S);
  cv::Mat block_max = cv::Mat::zeros(bh, bw, CV_32F);
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* free_row = free_mask.ptr<std::uint8_t>(r);
    const float* clear_row = clearance.ptr<float>(r);
    for (int c = 0; c < w; ++c) {
      if (!free_row[c]) continue;
      waiting.at<int>(r / kBlockCells, c / kBlockCells) += 1;
      float& m = block_max.at<float>(r / kBlockCells, c / kBlockCells);
      m = std::max(m, clear_row[c]);
    }
  }
  double max_clearance_cells = 0;
  cv::minMaxLoc(clearance, nullptr, &max_clearance_cells);
  cv::Mat assigned = cv::Mat::zeros(h, w, CV_8U);
  const double step = params.level_step_m;
  const int top_level = static_cast<int>(std::floor(max_clearance_cells * res / step + 1e-9));
  for (int level = top_level; level >= 1; --level) {
    const double radius = level * step;
    const double radius_cells = radius / res;
    // A block can receive this level only if it still waits and some block within reach holds a
    // centre whose disc is this large.
    const int reach_blocks = static_cast<int>(std::ceil((radius_cells + 1) / kBlockCells));
    cv::Mat reach_max;
    cv::dilate(block_max, reach_max,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach_blocks + 1, 2 * reach_blocks + 1)));
    cv::Mat active = (waiting > 0) & (reach_max >= radius_cells - kToleranceCells);
    if (cv::countNonZero(active) == 0) continue;
    cv::Mat block_labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(active, block_labels, stats, centroids, 8, CV_32S);
    const int margin = static_cast<int>(std::ceil(radius_cells)) + 2;
    for (int label = 1; label < n; ++label) {
      // The cluster's cells, and around them every centre that could cover one.
      const cv::Rect cells(stats.at<int>(label, cv::CC_STAT_LEFT) * kBlockCells,
                           stats.at<int>(label, cv::CC_STAT_TOP) * kBlockCells,
                           stats.at<int>(label, cv::CC_STAT_WIDTH) * kBlockCells,
                           stats.at<int>(label, cv::CC_STAT_HEIGHT) * kBlockCells);
      const cv::Rect inner = cells & cv::Rect(0, 0, w, h);
      const cv::Rect roi = cv::Rect(inner.x - margin, inner.y - margin, inner.width + 2 * margin,
                                    inner.height + 2 * margin) & cv::Rect(0, 0, w, h);
      // Centres (clearance >= radius) become the zeros the distance transform measures to.
      cv::Mat not_centres;
      cv::threshold(clearance(roi), not_centres, radius_cells - kToleranceCells, 255, cv::THRESH_BINARY_INV);
      not_centres.convertTo(not_centres, CV_8U);
      cv::Mat distance_to_centre;
      cv::distanceTransform(not_centres, distance_to_centre, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
      for (int r = inner.y; r < inner.y + inner.height; ++r) {
        const std::uint8_t* free_row = free_mask.ptr<std::uint8_t>(r);
        std::uint8_t* assigned_row = assigned.ptr<std::uint8_t>(r);
        const float* distance_row = distance_to_centre.ptr<float>(r - roi.y);
        for (int c = inner.x; c < inner.x + inner.width; ++c) {
          if (!free_row[c] || assigned_row[c]) continue;
          if (distance_row[c - roi.x] > radius_cells + kToleranceCells) continue;
          assigned_row[c] = 1;
          out.values[out.geometry.Offset({c, r})] = radius;
          waiting.at<int>(r / kBlockCells, c / kBlockCells) -= 1;
        }
      }
    }
  }
  return out;
}

}  // namespace detail
}  // namespace auf::robot
