#include "auf/gui/segment_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <ostream>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/core/io/map_io.hpp"
#include "auf/core/io/coverage_path_json.hpp"
#include "auf/core/io/raster_image_io.hpp"
#include "auf/robot/coverage/coverage_planner.hpp"
#include "auf/robot/inflation/inflation.hpp"
#include "auf/render/image.hpp"
#include "auf/render/map_view.hpp"

namespace auf::gui {
namespace fs = std::filesystem;

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

}  // namespace

OccupancyGrid ReadSegmentationMap(const fs::path& path, double resolution_m) {
  const std::string ext = Lower(path.extension().string());
  if (ext == ".yaml" || ext == ".yml") return ReadRosMap(path);
  if (!(resolution_m > 0 && resolution_m <= 10)) {
    throw ConfigError("--resolution " + std::to_string(resolution_m) + ": must be in (0, 10] m per pixel");
  }
  RosMapMetadata metadata;
  metadata.image = path;
  metadata.resolution_m = resolution_m;
  // map_server's rule with thresholds that make gray >= 250 free (the ipa and MAORIS tools'
  // binarisation) and gray < 89 occupied.
  metadata.free_thresh = 5.5 / 255.0;
  metadata.occupied_thresh = 0.65;
  return ReadMapImage(metadata);
}

void RunSegment(const SegmentRequest& request, std::ostream& out) {
  const OccupancyGrid map = ReadSegmentationMap(request.map, request.resolution_m);
  const auto start = std::chrono::steady_clock::now();
  const robot::SegmentationResult result = robot::SegmentMap(map, request.params, robot::SegmentationLayers::kRegionsOnly);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteLabelPng(result.regions, request.labels);
  out << request.map.filename().string() << ": " << map.width_cells() << "x" << map.height_cells() << " px at "
      << map.resolution_m() << " m/px, " << result.region_count << " regions in " << Fixed(seconds, 2) << " s\n";
  out << "labels:  " << fs::absolute(request.labels).string() << "\n";
  if (!request.overlay.empty()) {
    render::MapViewSpec spec;
    spec.title = request.map.filename().string() + ": " + std::to_string(result.region_count) + " regions";
    spec.map = &map;
    spec.width_px = std::clamp(map.width_cells() + 140, 600, 1600);
    spec.regions = render::MapRegions{&result.regions, 0.6, true};
    const render::Image image = render::RenderMapView(spec);
    WriteFileAtomically(request.overlay, render::EncodePng(image));
    out << "overlay: " << fs::absolute(request.overlay).string() << "\n";
  }
  if (!request.ground_truth.empty()) {
    const RasterImage gt_image = ReadRasterImage(request.ground_truth);
    const robot::GroundTruth truth = robot::GroundTruthFromImage(gt_image, result.regions.geometry);
    const robot::SegmentationScores s = robot::EvaluateSegmentation(result.regions, truth);
    out << "ground truth: " << request.ground_truth.filename().string() << ", " << truth.room_count << " rooms\n"
        << "recall " << Fixed(100 * s.recall_mean, 1) << " % (pooled " << Fixed(100 * s.recall_pooled, 1)
        << " %), precision " << Fixed(100 * s.precision_mean, 1) << " % (pooled "
        << Fixed(100 * s.precision_pooled, 1) << " %), MCC " << Fixed(s.mcc, 3) << ", " << s.segments
        << " segments for " << s.gt_rooms << " rooms\n";
  }
}

void RunPlan(const PlanRequest& request, std::ostream& out) {
  const OccupancyGrid map = ReadSegmentationMap(request.map, request.resolution_m);
  const auto start = std::chrono::steady_clock::now();
  const robot::InflationParams inflation_params;
  const robot::InflatedMap inflated = robot::InflateMap(map, inflation_params);
  const robot::SegmentationResult segmentation =
      robot::SegmentMap(robot::ReachableMap(map, inflated), {}, robot::SegmentationLayers::kRegionsOnly);
  const auto planned = std::chrono::steady_clock::now();
  const robot::CoveragePlannerParams params;
  const robot::CoveragePlan plan = robot::PlanCoverage(segmentation.regions, inflated, params);
  robot::CoveragePlannerParams axis_aligned = params;
  axis_aligned.grid.axis = robot::AxisMethod::kAxisAligned;
  const robot::CoveragePlan plain = robot::PlanCoverage(segmentation.regions, inflated, axis_aligned);
  const double segment_s = std::chrono::duration<double>(planned - start).count();
  const double plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - planned).count();
  nlohmann::json metrics = {{"regions", segmentation.region_count},
                            {"grid_points", plan.path.survey_waypoints.size()},
                            {"coverage_pct", plan.coverage_pct},
                            {"path_length_m", plan.path_length_m},
                            {"turns", plan.turns},
                            {"turns_axis_aligned", plain.turns},
                            {"path_length_axis_aligned_m", plain.path_length_m},
                            {"unreachable_regions", plan.unreachable_regions},
                            {"robot_radius_m", inflation_params.robot_radius_m + inflation_params.safety_margin_m},
                            {"compute.segmentation_s", segment_s}};
  render::MapViewSpec spec;
  spec.title = request.map.filename().string() + ": " + std::to_string(segmentation.region_count) + " regions, " +
               std::to_string(plan.path.survey_waypoints.size()) + " survey points";
  spec.map = &map;
  spec.width_px = std::clamp(map.width_cells() + 140, 600, 1600);
  spec.regions = render::MapRegions{&segmentation.regions, 0.45, true};
  render::MapPath path;
  path.label = "survey path";
  path.points_m = plan.path.waypoints_m;
  path.width_px = 1.0;
  path.arrow_every_m = 0;
  spec.paths.push_back(path);
  StagedDirectory staged(request.out);
  WriteLabelPng(segmentation.regions, staged.path() / "regions.png");
  WriteFileAtomically(staged.path() / "plan.json", CoveragePathToJson(plan.path).dump(1) + "\n");
  WriteFileAtomically(staged.path() / "plan_overlay.png", render::EncodePng(render::RenderMapView(spec)));
  metrics["compute.plan_s"] = plan_s;
  WriteFileAtomically(staged.path() / "metrics.json", metrics.dump(2) + "\n");
  staged.Commit();
  out << request.map.filename().string() << ": " << segmentation.region_count << " regions, "
      << plan.path.survey_waypoints.size() << " survey points, path " << Fixed(plan.path_length_m, 1) << " m, coverage "
      << Fixed(plan.coverage_pct, 2) << " %, " << plan.turns << " turns (axis-aligned lanes: " << plain.turns << "), "
      << "planned in " << Fixed(plan_s, 2) << " s\n"
      << "plan:    " << fs::absolute(request.out).string() << "\n";
}

std::vector<MapPair> FindMapPairs(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir.string() + ": not a folder");
  std::vector<MapPair> pairs;
  const std::string set = dir.filename().string();
  // ROSE2 layout.
  if (fs::is_directory(dir / "maps", ec) && fs::is_directory(dir / "gt_colored", ec)) {
    for (const auto& entry : fs::directory_iterator(dir / "maps")) {
      if (Lower(entry.path().extension().string()) != ".png") continue;
      const fs::path gt = dir / "gt_colored" / entry.path().filename();
      if (fs::exists(gt, ec)) pairs.push_back({set, entry.path().stem().string(), entry.path(), gt});
    }
  }
  // ipa layout.
  const std::string suffix = "_gt_segmentation";
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string stem = entry.path().stem().string();
    if (Lower(entry.path().extension().string()) != ".png" || stem.size() <= suffix.size() ||
        stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    const std::string name = stem.substr(0, stem.size() - suffix.size());
    if (fs::exists(dir / (name + ".png"), ec)) pairs.push_back({set, name, dir / (name + ".png"), entry.path()});
    if (fs::exists(dir / (name + "_furnitures.png"), ec)) {
      pairs.push_back({set + "-furnished", name + "_furnitures", dir / (name + "_furnitures.png"), entry.path()});
    }
  }
  if (pairs.empty()) {
    std::vector<fs::path> subdirs;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_directory()) subdirs.push_back(entry.path());
    }
    std::sort(subdirs.begin(), subdirs.end());
    for (const fs::path& sub : subdirs) {
      try {
        for (MapPair& p : FindMapPairs(sub)) pairs.push_back(std::move(p));
      } catch (const IoError&) {
        // A subfolder without maps is not an error while another has some.
      }
    }
  }
  if (pairs.empty()) {
    throw IoError(dir.string() + ": no maps with ground truth (NAME.png + NAME_gt_segmentation.png, or "
                                 "maps/NAME.png + gt_colored/NAME.png)");
  }
  std::sort(pairs.begin(), pairs.end(), [](const MapPair& a, const MapPair& b) {
    return a.set != b.set ? a.set < b.set : a.name < b.name;
  });
  return pairs;
}

std::vector<EvaluatedMap> RunSegmentEval(const fs::path& dir, double resolution_m,
                                         const robot::SegmentationParams& params, std::ostream& out,
                                         const std::optional<fs::path>& csv) {
  const std::vector<MapPair> pairs = FindMapPairs(dir);
  std::vector<EvaluatedMap> rows;
  for (const MapPair& pair : pairs) {
    const OccupancyGrid map = ReadSegmentationMap(pair.map, resolution_m);
    const auto start = std::chrono::steady_clock::now();
    const robot::SegmentationResult result = robot::SegmentMap(map, params, robot::SegmentationLayers::kRegionsOnly);
    EvaluatedMap row;
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    row.set = pair.set;
    row.name = pair.name;
    row.width_px = map.width_cells();
    row.height_px = map.height_cells();
    row.regions = result.region_count;
    const robot::GroundTruth truth = robot::GroundTruthFromImage(ReadRasterImage(pair.ground_truth), result.regions.geometry);
    row.scores = robot::EvaluateSegmentation(result.regions, truth);
    rows.push_back(row);
  }
  std::ostringstream csv_text;
  csv_text << "set,map,width_px,height_px,regions,gt_rooms,recall_mean,precision_mean,recall_pooled,precision_pooled,mcc,seconds\n";
  std::map<std::string, std::vector<const EvaluatedMap*>> by_set;
  for (const EvaluatedMap& row : rows) by_set[row.set].push_back(&row);
  for (const auto& [set, members] : by_set) {
    out << "\n" << set << " (" << members.size() << " maps)\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-28s %9s %7s %6s %7s %7s %7s %7s %6s %7s\n", "map", "size", "regions",
                  "rooms", "R [%]", "P [%]", "Rpix[%]", "Ppix[%]", "MCC", "time[s]");
    out << line;
    double sums[6] = {0, 0, 0, 0, 0, 0};
    for (const EvaluatedMap* row : members) {
      const auto& s = row->scores;
      const std::string size = std::to_string(row->width_px) + "x" + std::to_string(row->height_px);
      std::snprintf(line, sizeof line, "%-28s %9s %7d %6d %7.1f %7.1f %7.1f %7.1f %6.3f %7.2f\n", row->name.c_str(),
                    size.c_str(), row->regions, s.gt_rooms, 100 * s.recall_mean, 100 * s.precision_mean,
                    100 * s.recall_pooled, 100 * s.precision_pooled, s.mcc, row->seconds);
      out << line;
      const double values[6] = {s.recall_mean, s.precision_mean, s.recall_pooled, s.precision_pooled, s.mcc, row->seconds};
      for (int k = 0; k < 6; ++k) sums[k] += values[k];
      csv_text << row->set << "," << row->name << "," << row->width_px << "," << row->height_px << "," << row->regions
               << "," << s.gt_rooms << "," << Fixed(s.recall_mean, 4) << "," << Fixed(s.precision_mean, 4) << ","
               << Fixed(s.recall_pooled, 4) << "," << Fixed(s.precision_pooled, 4) << "," << Fixed(s.mcc, 4) << ","
               << Fixed(row->seconds, 3) << "\n";
    }
    const double n = static_cast<double>(members.size());
    std::snprintf(line, sizeof line, "%-28s %9s %7s %6s %7.1f %7.1f %7.1f %7.1f %6.3f %7.2f\n", "mean", "", "", "",
                  100 * sums[0] / n, 100 * sums[1] / n, 100 * sums[2] / n, 100 * sums[3] / n, sums[4] / n, sums[5] / n);
    out << line;
  }
  if (csv) WriteFileAtomically(*csv, csv_text.str());
  return rows;
}

}  // namespace auf::gui
