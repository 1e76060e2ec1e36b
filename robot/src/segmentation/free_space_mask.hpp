#pragma once
// Private to robot/: the free-space image of a binary mask (255 = free), for stages that clean a
// map before segmenting it.

#include <opencv2/core.hpp>

#include "auf/core/types/grid_layers.hpp"
#include "auf/robot/segmentation/free_space.hpp"

namespace auf::robot::detail {

/// Free-space image of `free_mask` (CV_8U, nonzero = free, Mat row r = grid row r) placed by `geometry`.
ScalarField FreeSpaceFromMask(const cv::Mat& free_mask, const GridGeometry& geometry, const FreeSpaceParams& params);
/// The free-space image as levels: CV_32S, each cell's value in steps of `step_cells` cells (0
/// outside free space), given the mask's clearance (cv::distanceTransform, DIST_L2, precise,
/// CV_32F, cells).
cv::Mat FreeSpaceLevels(const cv::Mat& free_mask, const cv::Mat& clearance, double step_cells);
/// Levels (FreeSpaceLevels) as metres: level x step_m, 0 where the level is 0 or less.
ScalarField FreeSpaceFromLevels(const cv::Mat& levels, const GridGeometry& geometry, double step_m);

}  // namespace auf::robot::detail
