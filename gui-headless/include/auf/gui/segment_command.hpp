#pragma once
/// \file
/// `auf segment` (one map, optional ground truth) and `auf segment-eval` (folders of maps with
/// ground truth, a table per set with the mean).

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "auf/core/types/occupancy_grid.hpp"
#include "auf/robot/segmentation/evaluation.hpp"
#include "auf/robot/segmentation/maoris.hpp"

namespace auf::gui {

/// A map file for segmentation: a map_server YAML (its own thresholds), or a PNG/PGM image read
/// with the reference tools' binarisation (free if gray >= 250; black occupied; other grays
/// unknown) at `resolution_m`. \throws IoError, InputError.
OccupancyGrid ReadSegmentationMap(const std::filesystem::path& path, double resolution_m);

struct SegmentRequest {
  std::filesystem::path map;
  double resolution_m = 0.05;         ///< For images without YAML.
  std::filesystem::path labels;       ///< 16-bit label PNG to write.
  std::filesystem::path overlay;      ///< Optional coloured overlay PNG.
  std::filesystem::path ground_truth; ///< Optional GT image (ipa gray or ROSE2 colour).
  robot::SegmentationParams params;
};

/// Runs one segmentation; prints a summary (and scores with GT) to `out`.
void RunSegment(const SegmentRequest& request, std::ostream& out);

struct PlanRequest {
  std::filesystem::path map;
  double resolution_m = 0.05;   ///< For images without YAML.
  std::filesystem::path out;    ///< Folder: plan.json, metrics.json, regions.png, plan_overlay.png.
};

/// `auf plan`: a user's map inflated by the robot's size, segmented and planned (paper Fig. 2);
/// the folder is written atomically (staged, then renamed). Prints a summary to `out`.
void RunPlan(const PlanRequest& request, std::ostream& out);

/// One evaluated map of a set.
struct EvaluatedMap {
  std::string set;   ///< "ipa", "ipa-furnished", "rose2" or the folder name.
  std::string name;
  int width_px = 0, height_px = 0;
  robot::SegmentationScores scores;
  int regions = 0;
  double seconds = 0;
};

/// Finds map / ground-truth pairs in `dir`: ipa layout (`NAME.png`, `NAME_furnitures.png`,
/// `NAME_gt_segmentation.png`), ROSE2 layout (`maps/NAME.png` + `gt_colored/NAME.png`), or
/// subfolders holding either. \throws IoError if none is found.
struct MapPair {
  std::string set, name;
  std::filesystem::path map, ground_truth;
};
std::vector<MapPair> FindMapPairs(const std::filesystem::path& dir);

/// Segments and scores every pair; prints a table per set with its mean to `out`; writes the
/// per-map CSV to `csv` if given. Returns the rows.
std::vector<EvaluatedMap> RunSegmentEval(const std::filesystem::path& dir, double resolution_m,
                                         const robot::SegmentationParams& params, std::ostream& out,
                                         const std::optional<std::filesystem::path>& csv = std::nullopt);

}  // namespace auf::gui
