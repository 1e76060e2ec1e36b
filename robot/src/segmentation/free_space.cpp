#include "auf/robot/segmentation/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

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

// Comparisons stay in cells with a small tolerance: float metres would decide boundary cells by
// rounding.
constexpr double kToleranceCells = 1e-3;

// Per row, the next cell at or after x that is free and still has no value (w: none), as a
// union-find over "next" pointers with path halving.
class NextOpen {
 public:
  explicit NextOpen(const cv::Mat& free_mask) : w_(free_mask.cols), next_(static_cast<std::size_t>(free_mask.rows) * (w_ + 1)) {
    for (int r = 0; r < free_mask.rows; ++r) {
      const std::uint8_t* row = free_mask.ptr<std::uint8_t>(r);
      int* next = Row(r);
      for (int c = 0; c < w_; ++c) next[c] = row[c] ? c : c + 1;
      next[w_] = w_;
    }
  }
  int Find(int r, int x) {
    int* next = Row(r);
    while (next[x] != x) {
      next[x] = next[next[x]];
      x = next[x];
    }
    return x;
  }
  void Close(int r, int x) { Row(r)[x] = x + 1; }

 private:
  int* Row(int r) { return next_.data() + static_cast<std::size_t>(r) * (w_ + 1); }
  int w_;
  std::vector<int> next_;
};

}  // namespace

ScalarField ComputeFreeSpaceImage(const OccupancyGrid& map, const FreeSpaceParams& params) {
  AUF_CHECK(!map.empty()) << "empty map";
  return detail::FreeSpaceFromMask(detail::FreeMask(map), GridGeometry{map.width_cells(), map.height_cells(), map.resolution_m(), map.origin().position_m}, params);
}

namespace detail {

ScalarField FreeSpaceFromMask(const cv::Mat& free_mask, const GridGeometry& geometry, const FreeSpaceParams& params) {
  params.Validate();
  AUF_CHECK(free_mask.cols == geometry.width_cells && free_mask.rows == geometry.height_cells) << "mask and geometry differ in size";
  // Clearance of every cell centre (distance to the nearest non-free cell), in cells.
  cv::Mat clearance;
  cv::distanceTransform(free_mask, clearance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return FreeSpaceFromLevels(FreeSpaceLevels(free_mask, clearance, params.level_step_m / geometry.resolution_m), geometry,
                             params.level_step_m);
}

ScalarField FreeSpaceFromLevels(const cv::Mat& levels, const GridGeometry& geometry, double step_m) {
  ScalarField out;
  out.geometry = geometry;
  out.values.assign(out.geometry.size(), 0.0);
  for (int r = 0; r < levels.rows; ++r) {
    const int* row = levels.ptr<int>(r);
    for (int c = 0; c < levels.cols; ++c) {
      if (row[c] > 0) out.values[out.geometry.Offset({c, r})] = row[c] * step_m;
    }
  }
  return out;
}

cv::Mat FreeSpaceLevels(const cv::Mat& free_mask, const cv::Mat& clearance, double step_cells) {
  const int w = free_mask.cols, h = free_mask.rows;
  AUF_CHECK(clearance.size() == free_mask.size() && clearance.type() == CV_32F) << "clearance and mask differ";
  AUF_CHECK(step_cells > 0) << "level step of " << step_cells << " cells";
  // Each free cell is the centre of a disc of level k = its clearance in steps (rounded down),
  // which covers the cells within k steps of it. A disc inside a neighbour's disc (the
  // neighbour's radius is larger by at least their distance) adds nothing: only the others
  // (about the medial axis) are painted.
  cv::Mat level(h, w, CV_32S, cv::Scalar(0));
  int top_level = 0;
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* free_row = free_mask.ptr<std::uint8_t>(r);
    const float* clear_row = clearance.ptr<float>(r);
    int* level_row = level.ptr<int>(r);
    for (int c = 0; c < w; ++c) {
      if (!free_row[c]) continue;
      level_row[c] = static_cast<int>(std::floor((clear_row[c] + kToleranceCells) / step_cells + 1e-9));
      top_level = std::max(top_level, level_row[c]);
    }
  }
  // A neighbour's disc holds this one when its level is higher by at least this many (cells
  // apart / cells per level, rounded up): 1 or sqrt(2) cells.
  const int ahead_side = static_cast<int>(std::ceil(1.0 / step_cells - 1e-12));
  const int ahead_diagonal = static_cast<int>(std::ceil(std::sqrt(2.0) / step_cells - 1e-12));
  std::vector<std::vector<cv::Point>> centres(static_cast<std::size_t>(top_level) + 1);
  for (int r = 0; r < h; ++r) {
    const int* row = level.ptr<int>(r);
    const int* below = r > 0 ? level.ptr<int>(r - 1) : nullptr;
    const int* above = r + 1 < h ? level.ptr<int>(r + 1) : nullptr;
    for (int c = 0; c < w; ++c) {
      const int k = row[c];
      if (k < 1) continue;
      const int side = k + ahead_side, diagonal = k + ahead_diagonal;
      const bool left = c > 0, right = c + 1 < w;
      bool held = (left && row[c - 1] >= side) || (right && row[c + 1] >= side);
      if (!held && below) {
        held = below[c] >= side || (left && below[c - 1] >= diagonal) || (right && below[c + 1] >= diagonal);
      }
      if (!held && above) {
        held = above[c] >= side || (left && above[c - 1] >= diagonal) || (right && above[c + 1] >= diagonal);
      }
      if (!held) centres[static_cast<std::size_t>(k)].push_back({c, r});
    }
  }
  // The cells' own levels are done with: the same memory takes the painted ones. Largest discs
  // first; each paints only cells without a value yet.
  level.setTo(cv::Scalar(0));
  NextOpen open(free_mask);
  for (int k = top_level; k >= 1; --k) {
    const double reach = k * step_cells + kToleranceCells;
    const double reach2 = reach * reach;
    const int rows = static_cast<int>(std::floor(reach));
    for (const cv::Point& centre : centres[static_cast<std::size_t>(k)]) {
      for (int dr = -rows; dr <= rows; ++dr) {
        const int r = centre.y + dr;
        if (r < 0 || r >= h) continue;
        int half = static_cast<int>(std::floor(std::sqrt(std::max(0.0, reach2 - dr * dr))));
        while (static_cast<double>(half + 1) * (half + 1) + dr * dr <= reach2) ++half;
        while (half > 0 && static_cast<double>(half) * half + dr * dr > reach2) --half;
        const int last = std::min(w - 1, centre.x + half);
        int* level_row = level.ptr<int>(r);
        for (int c = open.Find(r, std::max(0, centre.x - half)); c <= last; c = open.Find(r, c + 1)) {
          level_row[c] = k;
          open.Close(r, c);
        }
      }
    }
  }
  return level;
}

}  // namespace detail
}  // namespace auf::robot
