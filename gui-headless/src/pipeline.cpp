#include "auf/gui/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/io/map_io.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/core/rng.hpp"
#include "auf/core/statistics.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/core/types/floor_plan.hpp"
#include "auf/core/version.hpp"
#include "auf/core/io/radio_study_json.hpp"
#include "auf/core/io/raster_image_io.hpp"
#include "auf/core/io/coverage_path_json.hpp"
#include "auf/robot/coverage/coverage_planner.hpp"
#include "auf/robot/inflation/inflation.hpp"
#include "auf/robot/map_discovery/discovery.hpp"
#include "auf/robot/motion/motion.hpp"
#include "auf/robot/motion/survey_execution.hpp"
#include "auf/robot/radio/studies.hpp"
#include "auf/robot/segmentation/maoris.hpp"
#include "auf/robot/world/ap_placement.hpp"
#include "auf/robot/world/floor_generator.hpp"
#include "auf/reports/compare.hpp"
#include "auf/reports/report.hpp"
#include "import_command.hpp"
#include "recovery_stage.hpp"
#include "run_commit.hpp"
#include "stopwatch.hpp"

namespace auf::gui {

namespace fs = std::filesystem;

namespace {

/// Writes the floor's map (ROS yaml + pgm) and AP table under floors/ and into run.sqlite.
void StoreFloor(RunWriter& writer, const std::string& name, const OccupancyGrid& map,
                const ApTable& aps) {
  if (!map.empty()) WriteRosMap(map, writer.staging_dir() / "floors" / (name + ".yaml"));
  std::ostringstream table;
  WriteApTableCsv(table, aps);
  WriteFileAtomically(writer.staging_dir() / "floors" / (name + "_aps.csv"), table.str());
  writer.database().WriteFloor(StoredFloor{name, map, aps});
}

/// Labels folded into 1..65535 for a 16-bit PNG (zone ids of the grouping stage can exceed it;
/// the figures only need neighbours to differ, which folding by a large modulus keeps).
RegionLabels FoldTo16Bit(RegionLabels labels) {
  for (std::int32_t& id : labels.labels) {
    if (id > 65535) id = 1 + (id - 1) % 65535;
  }
  return labels;
}

/// AuF initialization on one floor (paper Fig. 2 b-f): inflation by the robot's size, then the
/// MAORIS segmentation of the reachable free space. Stage layers go to floors/ for the report:
/// NAME_inflated.yaml/.pgm, NAME_free_space_mm.png (16-bit, millimetres) and
/// NAME_regions_{grouped,ripples,final}.png (16-bit labels).
struct FloorInitialization {
  robot::InflatedMap inflated;
  RegionLabels regions;
};

FloorInitialization SegmentFloor(RunWriter& writer, Metrics& metrics, const std::string& name, const OccupancyGrid& map) {
  Stopwatch watch;
  const robot::InflationParams inflation_params;
  const robot::InflatedMap inflated = robot::InflateMap(map, inflation_params);
  const OccupancyGrid reachable = robot::ReachableMap(map, inflated);
  const std::size_t reachable_cells = reachable.Count(OccupancyGrid::kFree);
  const robot::SegmentationParams params;
  const robot::SegmentationResult result = robot::SegmentMap(reachable, params);
  const fs::path dir = writer.staging_dir() / "floors";
  WriteRosMap(reachable, dir / (name + "_inflated.yaml"));
  RegionLabels free_space_mm;
  free_space_mm.geometry = result.free_space_m.geometry;
  free_space_mm.labels.resize(result.free_space_m.values.size());
  for (std::size_t i = 0; i < free_space_mm.labels.size(); ++i) {
    free_space_mm.labels[i] = static_cast<std::int32_t>(std::lround(std::min(65.535, result.free_space_m.values[i]) * 1000.0));
  }
  WriteLabelPng(free_space_mm, dir / (name + "_free_space_mm.png"));
  WriteLabelPng(FoldTo16Bit(result.grouped), dir / (name + "_regions_grouped.png"));
  WriteLabelPng(FoldTo16Bit(result.ripples_removed), dir / (name + "_regions_ripples.png"));
  WriteLabelPng(FoldTo16Bit(result.regions), dir / (name + "_regions_final.png"));
  const double cell_m2 = map.resolution_m() * map.resolution_m();
  const std::string prefix = "segmentation." + name;
  metrics.Set(prefix + ".regions", result.region_count);
  metrics.Set(prefix + ".zones_grouped", robot::CountRegions(result.grouped));
  metrics.Set(prefix + ".zones_after_ripples", robot::CountRegions(result.ripples_removed));
  metrics.Set(prefix + ".zones_merged", robot::CountRegions(result.merged));
  metrics.Set("inflation." + name + ".reachable_area_m2", static_cast<double>(reachable_cells) * cell_m2);
  metrics.Set("inflation." + name + ".removed_islands", static_cast<double>(inflated.removed_islands));
  metrics.Set("inflation." + name + ".radius_m", inflation_params.robot_radius_m + inflation_params.safety_margin_m);
  const double seconds = watch.Seconds();
  metrics.Set("compute." + name + ".segmentation_s", seconds);
  writer.RecordTiming("segmentation." + name, seconds);
  return {inflated, result.regions};
}

/// Laser map discovery of a generated floor (paper Fig. 2a): frontier exploration from the first
/// corridor or square with scan-to-map matching, scored against the floor's raster. Writes
/// floors/NAME_discovered.yaml/.pgm and the discovery.* metrics. The discovered grid does not
/// feed the segmentation (its walls are not yet right enough; see the metrics).
void DiscoverFloor(RunWriter& writer, Metrics& metrics, const Floor& floor, Rng rng) {
  Stopwatch watch;
  const robot::DiscoveryParams params;
  const robot::DiscoveryResult result =
      robot::DiscoverMap(floor.map, Pose2d{robot::ExplorationStart(floor.plan), 0.0}, params, rng);
  const std::string& name = floor.plan.name;
  WriteRosMap(result.map, writer.staging_dir() / "floors" / (name + "_discovered.yaml"));
  const std::string prefix = "discovery." + name;
  metrics.Set(prefix + ".free_cell_accuracy", result.agreement.free_cell_accuracy);
  metrics.Set(prefix + ".wall_cell_accuracy", result.agreement.wall_cell_accuracy);
  metrics.Set(prefix + ".time_min", result.time_s / 60.0);
  metrics.Set(prefix + ".path_m", result.path_length_m);
  metrics.Set(prefix + ".pose_error_mean_m", result.pose_error_mean_m);
  metrics.Set(prefix + ".pose_error_max_m", result.pose_error_max_m);
  metrics.Set(prefix + ".odometry_error_final_m", result.odometry_error_final_m);
  metrics.Set(prefix + ".odometry_scale", result.odometry_scale);
  metrics.Set(prefix + ".graph_odometry_scale", result.graph_odometry_scale);
  metrics.Set(prefix + ".scans", result.scans_mapped);
  metrics.Set(prefix + ".matches_accepted", result.matches_accepted);
  metrics.Set(prefix + ".loop_closures", result.loop_closures);
  metrics.Set(prefix + ".loop_closures_dropped", result.loop_closures_dropped);
  metrics.Set(prefix + ".online_free_cell_accuracy", result.online_agreement.free_cell_accuracy);
  metrics.Set(prefix + ".online_wall_cell_accuracy", result.online_agreement.wall_cell_accuracy);
  metrics.Set(prefix + ".online_pose_error_mean_m", result.online_pose_error_mean_m);
  metrics.Set(prefix + ".aligned_free_cell_accuracy", result.aligned_agreement.free_cell_accuracy);
  metrics.Set(prefix + ".aligned_wall_cell_accuracy", result.aligned_agreement.wall_cell_accuracy);
  metrics.Set(prefix + ".aligned_pose_error_mean_m", result.aligned_pose_error_mean_m);
  metrics.Set(prefix + ".alignment_rotation_deg", result.alignment.rotation_rad * 180.0 / M_PI);
  metrics.Set(prefix + ".alignment_shift_m", result.alignment.translation_m.norm());
  metrics.Set(prefix + ".heading_axis_share", result.heading_axis_share);
  metrics.Set(prefix + ".heading_measurements", result.heading_measurements);
  metrics.Set(prefix + ".complete", result.complete ? 1.0 : 0.0);
  const double seconds = watch.Seconds();
  metrics.Set("compute." + name + ".discovery_s", seconds);
  writer.RecordTiming("discovery." + name, seconds);
}

/// The survey plan of a segmented floor (paper Fig. 2 g-h): floors/NAME_plan.json and the plan.*
/// metrics, with the turns an axis-aligned boustrophedon over the same regions would make.
CoveragePath PlanFloor(RunWriter& writer, Metrics& metrics, const std::string& name, const FloorInitialization& floor) {
  Stopwatch watch;
  const robot::CoveragePlannerParams params;
  const robot::CoveragePlan plan = robot::PlanCoverage(floor.regions, floor.inflated, params);
  const double seconds = watch.Seconds();
  robot::CoveragePlannerParams axis_aligned = params;
  axis_aligned.grid.axis = robot::AxisMethod::kAxisAligned;
  const robot::CoveragePlan plain = robot::PlanCoverage(floor.regions, floor.inflated, axis_aligned);
  WriteFileAtomically(writer.staging_dir() / "floors" / (name + "_plan.json"), CoveragePathToJson(plan.path).dump(1) + "\n");
  const std::string prefix = "plan." + name;
  metrics.Set(prefix + ".coverage_pct", plan.coverage_pct);
  metrics.Set(prefix + ".turns", plan.turns);
  metrics.Set(prefix + ".turns_axis_aligned", plain.turns);
  metrics.Set(prefix + ".path_length_m", plan.path_length_m);
  metrics.Set(prefix + ".path_length_axis_aligned_m", plain.path_length_m);
  metrics.Set(prefix + ".grid_points", static_cast<double>(plan.path.survey_waypoints.size()));
  metrics.Set(prefix + ".regions_planned", static_cast<double>(plan.path.regions.size()));
  metrics.Set(prefix + ".unreachable_regions", plan.unreachable_regions);
  metrics.Set("compute." + name + ".plan_s", seconds);
  writer.RecordTiming("plan." + name, seconds);
  return plan.path;
}

/// Survey time and energy of a plan driven by AuF (without sojourn) and by the baseline (10 s
/// sojourn at every grid point): paper Tables 1-2, from the motion and energy models.
void SurveyTimeEnergy(Metrics& metrics, const std::string& name, const CoveragePath& path) {
  const robot::MotionParams motion;
  const robot::EnergyParams energy;
  double time_s[2] = {0, 0}, total_wh[2] = {0, 0};
  const std::pair<SurveyMethod, const char*> methods[2] = {{SurveyMethod::kWithoutSojourn, "auf"},
                                                           {SurveyMethod::kWithSojourn, "baseline"}};
  for (int k = 0; k < 2; ++k) {
    const robot::Trajectory trajectory = robot::BuildSurveyTrajectory(path, methods[k].first, motion);
    const EnergyBreakdown wh = robot::IntegrateEnergy(trajectory, energy);
    const std::string prefix = "survey." + name + "." + methods[k].second;
    time_s[k] = trajectory.duration_s();
    total_wh[k] = wh.total_wh();
    metrics.Set(prefix + ".time_min", time_s[k] / 60.0);
    metrics.Set(prefix + ".moving_min", trajectory.moving_s() / 60.0);
    metrics.Set(prefix + ".distance_m", trajectory.distance_m());
    metrics.Set(prefix + ".energy_wh.robot", wh.robot_wh);
    metrics.Set(prefix + ".energy_wh.laser", wh.laser_wh);
    metrics.Set(prefix + ".energy_wh.laptop", wh.laptop_wh);
    metrics.Set(prefix + ".energy_wh.total", wh.total_wh());
  }
  metrics.Set("survey." + name + ".time_reduction_pct", 100.0 * (1.0 - time_s[0] / time_s[1]));
  metrics.Set("survey." + name + ".energy_reduction_pct", 100.0 * (1.0 - total_wh[0] / total_wh[1]));
}

/// Map statistics shared by generated and imported floors.
void MapMetrics(Metrics& metrics, const std::string& prefix, const OccupancyGrid& map) {
  const double cell_m2 = map.resolution_m() * map.resolution_m();
  metrics.Set(prefix + ".map_width_m", map.width_m());
  metrics.Set(prefix + ".map_height_m", map.height_m());
  metrics.Set(prefix + ".free_area_m2", static_cast<double>(map.Count(OccupancyGrid::kFree)) * cell_m2);
  metrics.Set(prefix + ".occupied_area_m2",
              static_cast<double>(map.Count(OccupancyGrid::kOccupied)) * cell_m2);
}

void FloorPlanMetrics(Metrics& metrics, const std::string& prefix, const FloorPlan& plan) {
  std::map<std::string, int> rooms;
  for (const Room& room : plan.rooms) ++rooms[room.kind];
  for (const auto& [kind, count] : rooms) metrics.Set(prefix + ".rooms." + kind, count);
  std::map<std::string, double> wall_m;
  for (const WallSegment& wall : plan.walls) {
    wall_m[std::string(WallMaterialName(wall.material))] += (wall.b_m - wall.a_m).norm();
  }
  for (const auto& [material, length] : wall_m) metrics.Set(prefix + ".walls_m." + material, length);
  metrics.Set(prefix + ".doors", static_cast<double>(plan.doors.size()));
}

/// `auf import ros-map`: a run holding one floor's map and no survey yet.
fs::path ImportMapOnly(const ImportRequest& request, const fs::path& out_dir) {
  Stopwatch total;
  const OccupancyGrid map = ReadRosMap(request.map);
  RunWriter writer(out_dir);
  writer.manifest()["job"] = "import";
  writer.manifest()["import"] = {{"format", request.format}, {"floor", request.floor}};
  writer.RecordInputFile(request.map);
  StoreFloor(writer, request.floor, map, ApTable());
  MapMetrics(writer.metrics(), "floor." + request.floor, map);
  writer.metrics().Set("compute.total_s", total.Seconds());
  writer.RecordTiming("total", total.Seconds());
  CommitWithReport(writer);
  return out_dir;
}

/// The radio.* metrics of the studies (issue 4's keys, plus supporting ones).
void RadioStudyMetrics(Metrics& metrics, const RadioStudyResults& study) {
  auto set = [&](const std::string& key, double value) {
    if (std::isfinite(value)) metrics.Set(key, value);
  };
  set("radio.band_trace_r", study.corridor.correlation);
  set("radio.loss_ratio_strong_24", study.loss_ratio_strong_24);
  set("radio.loss_ratio_strong_5", study.loss_ratio_strong_5);
  set("radio.both_lost_weak_share", study.both_lost_weak_share);
  double r2 = 0;
  int fits = 0;
  for (const auto& fit : study.band_difference) {
    if (std::isfinite(fit.fit_r2)) {
      r2 += fit.fit_r2;
      ++fits;
    }
  }
  if (fits > 0) set("radio.diff_fit_r2", r2 / fits);
  set("radio.day_shift_residual_db", study.corridor.day_shift_residual_db);
  set("radio.sojourn_vs_moving_r", study.heatmap.sojourn_vs_moving_r);
  set("radio.sojourn_vs_moving_mean_abs_db", study.heatmap.sojourn_vs_moving_mean_abs_db);
  set("radio.readings", static_cast<double>(study.readings));
  auto statistics = [&](const std::string& prefix, const SurveyRadioStatistics& s) {
    set(prefix + ".pooled_r", s.pooled_r);
    set(prefix + ".p_24_lost_given_5", s.p_24_lost_given_5);
    set(prefix + ".p_5_lost_given_24", s.p_5_lost_given_24);
    set(prefix + ".mean_difference_db", s.mean_difference_db);
    set(prefix + ".sd_difference_db", s.sd_difference_db);
    set(prefix + ".fit_r2", s.fit_r2);
  };
  statistics("radio.floor_survey", study.floor_survey);
  for (const auto& [label, s] : study.real) statistics("radio.real." + label, s);
}

}  // namespace

void CommitWithReport(RunWriter& writer) {
  writer.Finalize();
  {
    const RunFolder staged(writer.staging_dir());
    reports::WriteRunReport(staged, writer.staging_dir() / "report.html");
  }
  writer.Commit();
}


fs::path RunScenario(const ScenarioParams& params, const fs::path& out_dir,
                     const fs::path& scenario_file, const ProgressHooks& hooks,
                     const ScenarioStages& stages) {
  params.Validate(scenario_file.empty() ? "<default scenario>" : scenario_file.string());
  Stopwatch total;
  RunWriter writer(out_dir);
  writer.manifest()["job"] = "scenario";
  writer.manifest()["scenario"] = ScenarioToJson(params);
  writer.manifest()["seed"] = params.seed;
  if (!scenario_file.empty()) writer.RecordInputFile(scenario_file);
  writer.database().WriteScenario(params.name, params.seed, ScenarioToYaml(params));
  Metrics& metrics = writer.metrics();
  metrics.Set("scenario.floors", static_cast<double>(params.floors.size()));

  Rng root(params.seed);
  std::vector<Floor> generated;  // floors with a plan, for the radio world
  for (std::size_t i = 0; i < params.floors.size(); ++i) {
    const FloorSpec& spec = params.floors[i];
    hooks.CheckCancel();
    hooks.Report("floor " + spec.name, static_cast<double>(i) / params.floors.size());
    Stopwatch watch;
    const std::string prefix = "floor." + spec.name;
    Rng floor_rng = root.Fork("floor/" + spec.name);
    OccupancyGrid map;
    ApTable aps;
    if (spec.layout == FloorLayout::kMap) {
      writer.RecordInputFile(spec.map_file);
      map = ReadRosMap(spec.map_file);
      if (spec.ap_table_file.empty()) {
        throw ConfigError("floor '" + spec.name +
                          "': ap_table_file is required with layout 'map' (AP placement on a "
                          "loaded map needs its room structure)");
      }
    } else {
      Floor floor = robot::GenerateFloor(spec, static_cast<int>(i), floor_rng);
      FloorPlanMetrics(metrics, prefix, floor.plan);
      map = floor.map;
      aps = floor.aps;
      generated.push_back(std::move(floor));
    }
    if (!spec.ap_table_file.empty()) {
      writer.RecordInputFile(spec.ap_table_file);
      aps = ReadApTableCsv(spec.ap_table_file);
      if (spec.layout != FloorLayout::kMap) generated.back().aps = aps;
    }
    MapMetrics(metrics, prefix, map);
    std::size_t dual = 0;
    for (const AccessPoint& ap : aps.aps()) dual += ap.IsDualBand() ? 1 : 0;
    metrics.Set(prefix + ".aps", static_cast<double>(aps.size()));
    metrics.Set(prefix + ".dual_band_aps", static_cast<double>(dual));
    StoreFloor(writer, spec.name, map, aps);
    if (stages.discovery && spec.layout != FloorLayout::kMap) {
      hooks.Report("map discovery " + spec.name, (static_cast<double>(i) + 0.25) / params.floors.size());
      DiscoverFloor(writer, metrics, generated.back(), floor_rng.Fork("discovery"));
    }
    const FloorInitialization initialization = SegmentFloor(writer, metrics, spec.name, map);
    SurveyTimeEnergy(metrics, spec.name, PlanFloor(writer, metrics, spec.name, initialization));
    if (stages.recovery && spec.layout != FloorLayout::kMap) {
      hooks.Report("recovery " + spec.name, (static_cast<double>(i) + 0.5) / params.floors.size());
      RecoveryStageParams recovery;
      recovery.maintenance_days = stages.maintenance_days;
      RecoverFloor(writer, spec.name, generated.back(), initialization.inflated, initialization.regions, recovery,
                   floor_rng.Fork("recovery"));
    }
    const double seconds = watch.Seconds();
    metrics.Set("compute." + spec.name + ".floor_s", seconds);
    writer.RecordTiming("floor." + spec.name, seconds);
  }
  if (stages.radio_study && !generated.empty()) {
    // (a)-(d) on the first generated floor, (e) on one with an open square if there is one.
    hooks.Report("radio studies", 0.9);
    Stopwatch watch;
    const Floor* open_area = &generated.back();
    for (const Floor& f : generated) {
      for (const Room& room : f.plan.rooms) {
        if (room.kind == "square") open_area = &f;
      }
    }
    Rng study_rng = root.Fork("radio-studies");
    RadioStudyResults study = robot::RunRadioStudies(
        generated.front(), *open_area, robot::RadioParams{}, robot::ScannerParams{}, robot::RadioStudyParams{}, study_rng);
    // Real surveys, analysed by the same rules as the simulated floor survey.
    for (const fs::path& real_dir : stages.real_runs) {
      const RunFolder real(real_dir);
      writer.manifest()["real_runs"].push_back(fs::absolute(real_dir).string());
      const std::vector<StoredFloor> floors = real.database->ReadFloors();
      for (const Survey& survey : real.database->ReadSurveys()) {
        const auto floor = std::find_if(floors.begin(), floors.end(), [&](const StoredFloor& f) { return f.name == survey.floor; });
        if (floor == floors.end()) throw InputError(real_dir.string(), 0, "surveys.floor", "= '" + survey.floor + "': no such floor in the run");
        const std::string label = survey.floor + (survey.day ? "-day" + std::to_string(survey.day) : "");
        study.real.emplace_back(label, ComputeSurveyRadioStatistics(survey.scans, floor->aps));
      }
    }
    WriteFileAtomically(writer.staging_dir() / "studies" / "radio.json", RadioStudiesToJson(study).dump(1) + "\n");
    RadioStudyMetrics(metrics, study);
    const double seconds = watch.Seconds();
    metrics.Set("compute.radio_study_s", seconds);
    writer.RecordTiming("radio_study", seconds);
  }
  hooks.Report("writing run", 1.0);
  metrics.Set("compute.total_s", total.Seconds());
  writer.RecordTiming("total", total.Seconds());
  CommitWithReport(writer);
  return out_dir;
}

fs::path RunImport(const ImportRequest& request, const fs::path& out_dir,
                   const ProgressHooks& hooks) {
  Stopwatch total;
  if (request.floor.empty() || request.floor.find_first_of("/\\. \t") != std::string::npos) {
    throw ConfigError("--floor '" + request.floor + "': use letters, digits, '-' and '_' only");
  }
  if (request.format == "ros-map") return ImportMapOnly(request, out_dir);
  if (request.format == "auf-export") return ImportExport(request, out_dir);
  hooks.Report("reading " + (request.scans.empty() ? std::string() : request.scans.front().string()), 0.0);
  ImportedLogs imported = ReadImport(request);

  RunWriter writer(out_dir);
  writer.manifest()["job"] = "import";
  writer.manifest()["import"] = {{"format", request.format},
                                 {"floor", request.floor},
                                 {"day", request.day},
                                 {"method", std::string(SurveyMethodName(request.method))},
                                 {"strict", request.strict},
                                 {"recover", request.recover},
                                 {"pose_latency_s", request.pose_latency_s},
                                 {"walk_speed_mps", request.walk_speed_mps},
                                 {"pf_odometry", request.pf_odometry},
                                 {"calibrate_walks", request.calibrate_walks},
                                 {"weak_in_range", request.weak_in_range}};
  for (const auto* list : {&request.scans, &request.tests}) {
    for (const fs::path& input : *list) {
      if (fs::is_regular_file(input)) writer.RecordInputFile(input);
    }
  }
  for (const fs::path& input : {request.ap_list, request.ap_table, request.pairs, request.map, request.poses}) {
    if (!input.empty()) writer.RecordInputFile(input);
  }
  WriteFileAtomically(writer.staging_dir() / "floors" / "pairs.csv", FormatPairTable(imported.radios, imported.pairing));
  Metrics& metrics = writer.metrics();
  Rng rng(1);
  for (std::size_t f = 0; f < imported.floors.size(); ++f) {
    ImportedFloor& floor = imported.floors[f];
    // The import as read (before the stage leaves rare radios out of the stored floor).
    const std::string prefix = "import." + floor.name;
    std::size_t readings = 0, lost = 0;
    for (const Scan& scan : floor.survey.scans) {
      readings += scan.readings.size();
      for (const Reading& r : scan.readings) lost += r.rssi_dbm ? 0 : 1;
    }
    std::size_t dual = 0;
    for (const AccessPoint& ap : floor.survey.aps.aps()) dual += ap.IsDualBand() ? 1 : 0;
    const double duration_s = floor.survey.scans.back().t_s - floor.survey.scans.front().t_s;
    metrics.Set(prefix + ".scans", static_cast<double>(floor.survey.scans.size()));
    metrics.Set(prefix + ".readings", static_cast<double>(readings));
    metrics.Set(prefix + ".readings_lost", static_cast<double>(lost));
    metrics.Set(prefix + ".aps", static_cast<double>(floor.survey.aps.size()));
    metrics.Set(prefix + ".dual_band_aps", static_cast<double>(dual));
    metrics.Set(prefix + ".duration_min", duration_s / 60.0);
    RealDataStageParams stage;
    if (request.walk_speed_mps > 0) {
      stage.particle_filter.speed_mps = request.walk_speed_mps;
      stage.particle_filter.speed_sigma_mps = request.walk_speed_mps;
    }
    stage.pf_odometry = request.pf_odometry;
    stage.localizer.calibrate_walk_offset = request.calibrate_walks;
    stage.weak_in_range = request.weak_in_range;
    if (request.recover) PruneRareRadios(&floor, stage.min_radio_scans, &imported.diagnostics);
    StoreFloor(writer, floor.name, floor.map, floor.survey.aps);
    Survey survey;
    survey.floor = floor.name;
    survey.day = request.day;
    survey.method = request.method;
    survey.duration_s = duration_s;
    survey.scans = floor.survey.scans;
    writer.database().WriteSurvey(survey);
    if (!floor.map.empty()) MapMetrics(metrics, "floor." + floor.name, floor.map);
    if (request.recover && !floor.map.empty()) {
      // As on a simulated floor: inflation, MAORIS regions, the 0.8 m PCA grid of each region.
      const FloorInitialization initialization = SegmentFloor(writer, metrics, floor.name, floor.map);
      for (const RegionSurveyPlan& region : PlanFloor(writer, metrics, floor.name, initialization).regions) {
        for (const Point2d& g : region.grid_points_m) {
          floor.plan_grid_m.push_back(g);
          floor.plan_region_of_grid.push_back(region.region_id);
        }
      }
    }
    if (request.recover) {
      hooks.Report("recovery " + floor.name, (static_cast<double>(f) + 0.5) / static_cast<double>(imported.floors.size()));
      RecoverImportedFloor(writer, std::move(floor), stage, rng.Fork("floor" + std::to_string(f)));
    }
  }
  metrics.Set("import.rows_skipped", static_cast<double>(imported.diagnostics.rows_skipped));
  for (const auto& [reason, count] : imported.diagnostics.excluded) {
    metrics.Set("import.excluded." + reason, static_cast<double>(count));
  }
  imported.summary["excluded"] = imported.diagnostics.excluded;
  WriteFileAtomically(writer.staging_dir() / "studies" / "import.json", imported.summary.dump(1) + "\n");
  metrics.Set("compute.total_s", total.Seconds());
  writer.RecordTiming("total", total.Seconds());
  CommitWithReport(writer);
  return out_dir;
}

fs::path ReportRun(const fs::path& run_dir, const fs::path& html_path) {
  const RunFolder run(run_dir);
  const fs::path out = html_path.empty() ? run_dir / "report.html" : html_path;
  reports::WriteRunReport(run, out);
  return out;
}

fs::path CompareRunFolders(const std::vector<fs::path>& run_dirs, const fs::path& out_dir) {
  std::vector<std::unique_ptr<RunFolder>> folders;
  std::vector<reports::ComparedRun> runs;
  std::map<std::string, int> seen;
  for (const fs::path& dir : run_dirs) {
    folders.push_back(std::make_unique<RunFolder>(dir));
    std::string label = fs::absolute(dir).lexically_normal().filename().string();
    if (label.empty()) label = fs::absolute(dir).lexically_normal().parent_path().filename().string();
    if (const int n = seen[label]++; n > 0) label += "#" + std::to_string(n + 1);
    runs.push_back({label, folders.back().get()});
  }
  const reports::Comparison comparison = reports::CompareRuns(runs);
  WriteFileAtomically(out_dir / "compare.html", comparison.html);
  WriteFileAtomically(out_dir / "compare_metrics.csv", comparison.metrics_csv);
  return out_dir / "compare.html";
}

std::string DescribeRun(const fs::path& run_dir) {
  const RunFolder run(run_dir);
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  const auto& manifest = run.manifest;
  out << "run        " << fs::absolute(run_dir).string() << "\n";
  if (manifest.contains("program")) {
    out << "program    auf " << manifest["program"].value("version", "?") << " ("
        << manifest["program"].value("git", "?") << ")\n";
  }
  out << "job        " << manifest.value("job", "?") << "\n";
  if (manifest.contains("seed")) out << "seed       " << manifest["seed"].dump() << "\n";
  if (manifest.contains("scenario")) {
    out << "scenario   " << manifest["scenario"].value("name", "?") << "\n";
  }
  out << "schema     " << run.database->schema_version() << "\n\nfloors\n";
  for (const StoredFloor& floor : run.database->ReadFloors()) {
    std::size_t dual = 0;
    for (const AccessPoint& ap : floor.aps.aps()) dual += ap.IsDualBand() ? 1 : 0;
    out << "  " << std::left << std::setw(8) << floor.name << std::right;
    if (floor.map.empty()) {
      out << "  no map";
    } else {
      out << "  map " << floor.map.width_cells() << " x " << floor.map.height_cells()
          << " cells at " << floor.map.resolution_m() << " m (" << floor.map.width_m() << " x "
          << floor.map.height_m() << " m)";
    }
    out << ", " << floor.aps.size() << " APs (" << dual << " dual-band)\n";
  }
  const auto surveys = run.database->ReadSurveys();
  out << "\nsurveys" << (surveys.empty() ? "    none yet\n" : "\n");
  for (const Survey& survey : surveys) {
    std::size_t lost = 0, readings = 0;
    for (const Scan& scan : survey.scans) {
      for (const Reading& r : scan.readings) {
        ++readings;
        lost += r.rssi_dbm ? 0 : 1;
      }
    }
    out << "  " << survey.floor << " day " << survey.day << " " << SurveyMethodName(survey.method)
        << ": " << survey.scans.size() << " scans, " << readings << " readings (" << lost
        << " lost), " << survey.duration_s / 60.0 << " min\n";
  }
  out << "\ntables\n";
  for (const auto& [table, count] : run.database->TableCounts()) {
    out << "  " << std::left << std::setw(14) << table << std::right << " " << count << " rows\n";
  }
  out << "\nmetrics (" << run.metrics.values().size() << ")\n";
  out << std::setprecision(4) << std::defaultfloat;
  for (const auto& [key, value] : run.metrics.values()) {
    out << "  " << std::left << std::setw(40) << key << std::right << " " << value << "\n";
  }
  return out.str();
}

}  // namespace auf::gui
