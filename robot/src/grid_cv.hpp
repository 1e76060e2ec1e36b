#pragma once
// Private to robot/: OpenCV views of occupancy grids (OpenCV stays out of public headers).

#include <opencv2/core.hpp>

#include "auf/core/types/occupancy_grid.hpp"

namespace auf::robot::detail {

/// 255 where the cell is free, 0 elsewhere; Mat row r is grid row r (lowest y first).
inline cv::Mat FreeMask(const OccupancyGrid& map) {
  cv::Mat mask(map.height_cells(), map.width_cells(), CV_8U);
  const std::int8_t* cells = map.cells().data();
  for (int r = 0; r < mask.rows; ++r) {
    std::uint8_t* row = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) row[c] = cells[static_cast<std::size_t>(r) * mask.cols + c] == OccupancyGrid::kFree ? 255 : 0;
  }
  return mask;
}

}  // namespace auf::robot::detail
