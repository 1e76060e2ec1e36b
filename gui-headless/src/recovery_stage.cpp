#include "recovery_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "auf/core/error.hpp"
#include "localization_stage.hpp"
#include "stopwatch.hpp"
#include "auf/core/gp/gaussian_process.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/core/statistics.hpp"
#include "auf/core/recovery/signal_recovery.hpp"
#include "auf/robot/coverage/coverage_planner.hpp"
#include "auf/robot/motion/motion.hpp"
#include "auf/robot/motion/survey_execution.hpp"
#include "auf/robot/motion/test_walk.hpp"
#include "auf/robot/radio/radio_world.hpp"

namespace auf::gui {

namespace {

/// The survey area of signal recovery: the corridor and square regions of a generated floor (the
/// authors surveyed a corridor and a square; the offices would multiply the scans by ten).
RegionLabels SurveyArea(const RegionLabels& regions, const FloorPlan& plan) {
  std::map<std::int32_t, std::pair<Point2d, int>> centroid;
  for (int r = 0; r < regions.geometry.height_cells; ++r) {
    for (int c = 0; c < regions.geometry.width_cells; ++c) {
      const std::int32_t id = regions.at({c, r});
      if (id <= 0) continue;
      auto& [sum, count] = centroid[id];
      if (count == 0) sum = Point2d::Zero();
      sum += regions.geometry.CellCenter({c, r});
      ++count;
    }
  }
  std::set<std::int32_t> keep;
  for (const auto& [id, sum_count] : centroid) {
    const Point2d at = sum_count.first / sum_count.second;
    for (const Room& room : plan.rooms) {
      const bool open = room.kind == "corridor" || room.kind == "square";
      if (open && at.x() >= room.min_m.x() && at.x() <= room.max_m.x() && at.y() >= room.min_m.y() && at.y() <= room.max_m.y()) {
        keep.insert(id);
      }
    }
  }
  RegionLabels area = regions;
  for (std::int32_t& id : area.labels) {
    if (!keep.count(id)) id = 0;
  }
  return area;
}

/// The scans of a survey with sojourn, grouped by stop: a scan belongs to the last stop that
/// began at or before its completion time.
std::vector<std::vector<const Scan*>> ScansOfStops(const robot::Trajectory& trajectory, const std::vector<Scan>& scans) {
  const std::vector<double> starts = trajectory.SojournStarts();
  std::vector<std::vector<const Scan*>> out(starts.size());
  for (const Scan& scan : scans) {
    const auto it = std::upper_bound(starts.begin(), starts.end(), scan.t_s);
    if (it != starts.begin()) out[static_cast<std::size_t>(it - starts.begin() - 1)].push_back(&scan);
  }
  return out;
}

/// One day's recovery scored against the radio world's truth (on measured readings for the flags).
struct DayScore {
  double lost_rmse_db = std::numeric_limits<double>::quiet_NaN();
  std::size_t lost = 0, tp = 0, fp = 0, fn = 0;
  double replaced_rmse_db = std::numeric_limits<double>::quiet_NaN();  ///< Flagged abnormal readings' new values.
  std::size_t replaced = 0;
};

DayScore ScoreDay(const std::vector<ReadingTruth>& truth, const FingerprintDatabase& raw,
                  const recovery::SignalRecoveryResult& result, const FingerprintDatabase& final_db) {
  DayScore s;
  double lost_squared = 0, replaced_squared = 0;
  for (const ReadingTruth& t : truth) {
    const auto i = static_cast<std::size_t>(t.scan);
    const auto a = static_cast<std::size_t>(t.ap);
    if (result.after_lost.provenance(i, a, t.band) == Provenance::kRecoveredDualBand && t.loss == LossCause::kRandomDrop) {
      const double e = final_db.rssi_dbm(i, a, t.band) - t.clean_dbm;
      lost_squared += e * e;
      ++s.lost;
    }
    if (raw.provenance(i, a, t.band) != Provenance::kMeasured) continue;
    const bool flagged = FlaggedAbnormal(final_db.provenance(i, a, t.band));
    const bool abnormal = t.abnormal_offset_db != 0.0;
    s.tp += flagged && abnormal;
    s.fp += flagged && !abnormal;
    s.fn += !flagged && abnormal;
    if (flagged && abnormal) {
      const double e = final_db.rssi_dbm(i, a, t.band) - t.clean_dbm;
      replaced_squared += e * e;
      ++s.replaced;
    }
  }
  if (s.lost) s.lost_rmse_db = std::sqrt(lost_squared / static_cast<double>(s.lost));
  if (s.replaced) s.replaced_rmse_db = std::sqrt(replaced_squared / static_cast<double>(s.replaced));
  return s;
}

/// RMSE of a map against the noise-free signal of `day` where the AP is heard well (>= -85 dBm).
double MapRmseDb(const FingerprintMap& map, const robot::RadioWorld& world, std::size_t aps, int day) {
  double squared = 0;
  std::size_t count = 0;
  for (std::size_t g = 0; g < map.points_m.size(); ++g) {
    for (std::size_t a = 0; a < aps; ++a) {
      for (const Band band : kBands) {
        const double clean = world.MeanRssiDbm(static_cast<int>(a), band, map.points_m[g], day);
        const double mean = map.mean(g, a, band);
        if (!std::isfinite(clean) || !std::isfinite(mean) || clean < -85.0) continue;
        squared += (mean - clean) * (mean - clean);
        ++count;
      }
    }
  }
  return count ? std::sqrt(squared / static_cast<double>(count)) : std::numeric_limits<double>::quiet_NaN();
}

void SetIfFinite(Metrics& metrics, const std::string& key, double value) {
  if (std::isfinite(value)) metrics.Set(key, value);
}

void SetScore(Metrics& metrics, const std::string& prefix, const DayScore& s) {
  SetIfFinite(metrics, prefix + ".lost_rmse_db", s.lost_rmse_db);
  metrics.Set(prefix + ".abnormal_flagged", static_cast<double>(s.tp + s.fp));
  metrics.Set(prefix + ".abnormal_injected", static_cast<double>(s.tp + s.fn));
  if (s.tp + s.fp) metrics.Set(prefix + ".abnormal_precision", static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fp));
  if (s.tp + s.fn) metrics.Set(prefix + ".abnormal_recall", static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fn));
  SetIfFinite(metrics, prefix + ".abnormal_replaced_rmse_db", s.replaced_rmse_db);
}

/// floors/NAME_recovery_maps.json: for the AP and band with the most abnormal readings, the GP
/// maps at the grid points without recovery (measured readings only), after lost-signal recovery,
/// after abnormal recovery (and the resurvey) and of the baseline survey, with the survey points
/// by kind (paper Figs. 9-10). The first two use the detection's hyperparameters of each region,
/// so those panels differ by their data only.
void WriteRecoveryMaps(RunWriter& writer, const std::string& name, const ApTable& aps, const recovery::SignalRecoveryInput& input,
                       const recovery::SignalRecoveryResult& result, const FingerprintDatabase& final_db,
                       const FingerprintMap& final_map, const std::optional<FingerprintMap>& baseline) {
  std::map<std::pair<int, int>, std::size_t> flags;
  for (const recovery::DetectionTask& t : result.detection) flags[{t.ap, BandIndex(t.band)}] += t.detection.abnormal.size();
  std::pair<int, int> chosen{-1, 0};
  std::size_t most = 0;
  for (const auto& [key, count] : flags) {
    if (count > most) {
      most = count;
      chosen = key;
    }
  }
  if (chosen.first < 0) return;
  const auto ap = static_cast<std::size_t>(chosen.first);
  const Band band = chosen.second == 0 ? Band::k2G4 : Band::k5G;
  const double weak = recovery::SignalRecoveryParams{}.lost.both_lost_dbm;
  auto map_of = [&](const FingerprintDatabase& db, bool measured_only) {
    std::vector<double> out(input.grid_m.size(), std::numeric_limits<double>::quiet_NaN());
    for (const recovery::DetectionTask& t : result.detection) {
      if (t.ap != chosen.first || t.band != band || !t.detection.tested) continue;
      std::vector<Point2d> x;
      std::vector<double> y;
      for (std::size_t i = 0; i < db.location_count(); ++i) {
        if (input.region_of_location[i] != t.region) continue;
        const double v = db.rssi_dbm(i, ap, band);
        if (!std::isfinite(v) || v <= weak || (measured_only && db.provenance(i, ap, band) != Provenance::kMeasured)) continue;
        x.push_back(db.locations_m()[i]);
        y.push_back(v);
      }
      if (x.size() < 2) continue;
      std::vector<Point2d> points;
      std::vector<std::size_t> index;
      for (std::size_t g = 0; g < input.grid_m.size(); ++g) {
        if (input.region_of_grid[g] == t.region) {
          points.push_back(input.grid_m[g]);
          index.push_back(g);
        }
      }
      const gp::GaussianProcess gp = gp::GaussianProcess::WithHyperparameters(
          x, Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())), t.detection.final_fit, gp::FitParams{});
      Eigen::VectorXd mean, variance;
      gp.Predict(points, mean, variance);
      for (std::size_t k = 0; k < index.size(); ++k) out[index[k]] = std::max(weak, mean(static_cast<Eigen::Index>(k)));
    }
    return out;
  };
  auto mean_of = [&](const FingerprintMap& map) {
    std::vector<double> out(map.points_m.size());
    for (std::size_t g = 0; g < out.size(); ++g) out[g] = map.mean(g, ap, band);
    return out;
  };
  nlohmann::json points = {{"measured", nlohmann::json::array()}, {"lost_recovered", nlohmann::json::array()},
                           {"abnormal", nlohmann::json::array()}, {"resurveyed", nlohmann::json::array()}};
  for (std::size_t i = 0; i < input.survey.location_count(); ++i) {
    const Point2d& p = input.survey.locations_m()[i];
    const nlohmann::json at = {p.x(), p.y()};
    if (result.after_lost.provenance(i, ap, band) == Provenance::kRecoveredDualBand) points["lost_recovered"].push_back(at);
    else if (input.survey.provenance(i, ap, band) == Provenance::kMeasured) points["measured"].push_back(at);
    const Provenance final_provenance = final_db.provenance(i, ap, band);
    if (FlaggedAbnormal(final_provenance)) points["abnormal"].push_back(at);
    if (final_provenance == Provenance::kResurveyed) points["resurveyed"].push_back(at);
  }
  nlohmann::json grid = nlohmann::json::array();
  for (const Point2d& g : input.grid_m) grid.push_back({g.x(), g.y()});
  auto values = [](const std::vector<double>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (const double x : v) out.push_back(std::isfinite(x) ? nlohmann::json(std::round(x * 100) / 100) : nlohmann::json(nullptr));
    return out;
  };
  nlohmann::json maps = {{"without_recovery", values(map_of(input.survey, true))},
                         {"lost_recovery", values(map_of(result.after_lost, false))},
                         {"abnormal_recovery", values(mean_of(final_map))}};
  if (baseline) maps["baseline"] = values(mean_of(*baseline));
  const nlohmann::json doc = {{"ap", aps[ap].name},   {"band", std::string(BandName(band))},
                              {"grid_m", grid},        {"maps", maps},
                              {"points", points},      {"lost_refined", result.lost_refined > 0}};
  WriteFileAtomically(writer.staging_dir() / "floors" / (name + "_recovery_maps.json"), doc.dump() + "\n");
}

/// The pipeline's localization: LocalizeWalks, then the localization.* metrics, the error samples
/// in run.sqlite, and floors/NAME_localization.json (truth and estimates of the AuF database's
/// Bayes+PF, for the error map).
void LocalizeFloor(RunWriter& writer, const std::string& name, const OccupancyGrid& walls,
                   const std::vector<robot::TestWalk>& walks,
                   const std::vector<std::pair<std::string, const FingerprintMap*>>& maps, std::size_t ap_count,
                   const RecoveryStageParams& params, Rng rng) {
  const std::vector<Localized> localized =
      LocalizeWalks(&walls, walks, maps, ap_count, params.localizer, params.particle_filter, rng);
  if (localized.empty()) return;
  Metrics& metrics = writer.metrics();
  metrics.Set("localization." + name + ".test_scans", static_cast<double>(localized.front().truth_m.size()));
  metrics.Set("localization." + name + ".test_walks", static_cast<double>(walks.size()));
  for (const Localized& l : localized) {
    RecordLocalization(writer, name, l);
    if (l.database == "auf" && l.algorithm == "bayes_pf") {
      WriteFileAtomically(writer.staging_dir() / "floors" / (name + "_localization.json"), ErrorMapJson(l).dump() + "\n");
    }
  }
}

}  // namespace

void RecoverFloor(RunWriter& writer, const std::string& name, const Floor& floor, const robot::InflatedMap& inflated,
                  const RegionLabels& regions, const RecoveryStageParams& params, Rng rng) {
  for (std::size_t k = 0; k < params.maintenance_days.size(); ++k) {
    if (params.maintenance_days[k] <= (k ? params.maintenance_days[k - 1] : 0)) {
      throw ConfigError("maintenance days: " + std::to_string(params.maintenance_days[k]) +
                        " must be after day 0 and after the day before it");
    }
  }
  Metrics& metrics = writer.metrics();
  const RegionLabels area = SurveyArea(regions, floor.plan);
  const robot::CoveragePlan plan = robot::PlanCoverage(area, inflated, robot::CoveragePlannerParams{});
  if (plan.path.survey_waypoints.empty()) return;
  Rng world_rng = rng.Fork("world");
  const robot::RadioWorld world(floor.plan, floor.aps, robot::RadioParams{}, world_rng);
  const robot::MotionParams motion;
  const robot::SurveyExecutionParams execution;
  const std::size_t ap_count = floor.aps.size();
  RunDatabase& store = writer.database();
  auto region_at = [&](const Point2d& p) {
    const auto cell = area.geometry.CellAt(p);
    return cell ? area.at(*cell) : 0;
  };
  auto regions_of = [&](const FingerprintDatabase& db) {
    std::vector<int> out;
    for (const Point2d& p : db.locations_m()) out.push_back(region_at(p));
    return out;
  };
  recovery::SignalRecoveryParams recovery_params;
  recovery_params.threads = params.threads;
  // The maps keep what "not heard on either band" says: the AP is weak there (the simulated
  // floors have APs out of range in much of the area; leaving those readings out lets the GP
  // extrapolate a heard-level signal into them, which doubled localization errors).
  recovery_params.map_weak_readings = true;
  // Every weak reading, not one per 1.6 m square: the thinning was a speed measure for the
  // exact ML-II; with the block likelihood the default scenario's maps cost 30 -> 94 s (3F), and
  // the maps say "not heard" where the phones do not hear: localization means 0.1-0.4 m lower on
  // every database (AuF Bayes + PF 1.80 -> 1.58 m on 3F, 1.83 -> 1.71 m on 6F), map RMSE
  // 4.71 -> 4.52 dB (3F), and the raw no-sojourn database, whose lost readings are all weak,
  // is no longer smoothed over (lost recovery's KNN gain -8 % -> -19 % on 3F, -18 % -> -34 % on 6F).
  recovery_params.map_weak_spacing_m = 0.0;
  // The robot knows its map and the APs' positions: the GPs model what a multi-wall path loss
  // leaves (SignalRecoveryParams::mean has the measurements).
  recovery_params.mean = gp::MeanFunction::kMultiWall;
  recovery_params.walls = std::make_shared<const gp::WallCrossings>(floor.map);
  // Lost readings: the band difference's estimate, then (b)'s GP weighs it against the band's
  // own readings around it (lost RMSE 4.54 -> 3.55 dB on 3F, 4.37 -> 3.23 dB on 6F).
  recovery_params.refine_lost = true;
  // A weak fill where (b)'s GP says the AP is heard was a random loss on both bands, not the
  // AP out of range: it keeps no value (map RMSE 4.25 -> 3.27 dB on 3F, 3.64 -> 2.93 dB on 6F,
  // seed 1; SignalRecoveryParams::weak_in_range).
  recovery_params.weak_in_range = true;
  double recovery_s = 0, map_s = 0;

  // Day 0: the AuF survey without sojourn and stages (a)-(d).
  const robot::Trajectory trajectory = robot::BuildSurveyTrajectory(plan.path, SurveyMethod::kWithoutSojourn, motion);
  const robot::ExecutedSurvey run =
      robot::ExecuteSurvey(trajectory, SurveyMethod::kWithoutSojourn, name, 0, world, execution, rng.Fork("survey"));
  store.WriteSurvey(run.survey);
  recovery::SignalRecoveryInput input;
  input.survey = DatabaseFromScans(run.survey.scans, ap_count);
  input.region_of_location = regions_of(input.survey);
  input.aps = floor.aps;
  for (const RegionSurveyPlan& region : plan.path.regions) {
    for (const Point2d& g : region.grid_points_m) {
      input.grid_m.push_back(g);
      input.region_of_grid.push_back(region.region_id);
    }
  }
  const recovery::SignalRecoveryResult result = recovery::RecoverSignals(input, recovery_params);
  recovery_s += result.times.recovery_s();
  map_s += result.times.map_s;
  const std::string r = "recovery." + name;
  metrics.Set(r + ".survey_scans", static_cast<double>(run.survey.scans.size()));
  metrics.Set(r + ".regions", static_cast<double>(plan.path.regions.size()));
  metrics.Set(r + ".lost_recovered", static_cast<double>(result.lost.recovered));
  metrics.Set(r + ".lost_refined", static_cast<double>(result.lost_refined));
  metrics.Set(r + ".filled_weak", static_cast<double>(result.lost.filled_weak));
  metrics.Set(r + ".weak_in_range", static_cast<double>(result.weak_in_range));
  SetScore(metrics, r, ScoreDay(run.truth, input.survey, result, result.recovered));
  metrics.Set(r + ".resurvey_points", static_cast<double>(result.resurvey_locations.size()));
  SetIfFinite(metrics, "gpmap." + name + ".before_resurvey_rmse_db", MapRmseDb(result.map, world, ap_count, 0));

  // The resurvey (first survey, §V-B): the robot drives from the end of its survey to the
  // abnormal points, sojourns at each, and the sojourn's readings replace the GP's predictions.
  FingerprintDatabase auf_db = result.recovered;
  FingerprintMap auf_map = result.map;
  if (!result.resurvey_locations.empty()) {
    std::vector<Point2d> points;
    for (const std::size_t i : result.resurvey_locations) points.push_back(input.survey.locations_m()[i]);
    const robot::ResurveyPath path =
        robot::PlanResurveyPath(points, inflated, trajectory.PoseAt(trajectory.duration_s()).position_m);
    const robot::Trajectory resurvey = robot::BuildStopAndGoTrajectory(
        path.path.waypoints_m, path.path.survey_waypoints, trajectory.PoseAt(trajectory.duration_s()).yaw_rad, motion);
    const robot::ExecutedSurvey visit =
        robot::ExecuteSurvey(resurvey, SurveyMethod::kResurvey, name, 0, world, execution, rng.Fork("resurvey"));
    store.WriteSurvey(visit.survey);
    std::vector<Point2d> stops_m;
    std::vector<std::size_t> location_of_stop;
    for (const std::size_t k : path.visited) {
      stops_m.push_back(points[k]);
      location_of_stop.push_back(result.resurvey_locations[k]);
    }
    const std::vector<std::vector<const Scan*>> scans_of_stop = ScansOfStops(resurvey, visit.survey.scans);
    AUF_CHECK(scans_of_stop.size() == stops_m.size()) << scans_of_stop.size() << " sojourns for " << stops_m.size() << " stops";
    const recovery::ResurveyMerge merge =
        recovery::MergeResurvey(auf_db, DatabaseFromStops(stops_m, scans_of_stop, ap_count), location_of_stop);
    const std::string s = "survey." + name + ".resurvey";
    metrics.Set(s + ".time_min", visit.survey.duration_s / 60.0);
    metrics.Set(s + ".energy_wh", visit.survey.energy->total_wh());
    metrics.Set(s + ".unreachable_points", path.unreachable_points);
    metrics.Set(r + ".resurvey_replaced", static_cast<double>(merge.replaced));
    metrics.Set(r + ".resurvey_not_heard", static_cast<double>(merge.not_heard));
    const Stopwatch map_watch;
    auf_map = recovery::FitFingerprintMap(auf_db, input.region_of_location, floor.aps, input.grid_m, input.region_of_grid,
                                          recovery_params, result.detection);
    map_s += map_watch.Seconds();
    SetIfFinite(metrics, r + ".resurvey_rmse_db", ScoreDay(run.truth, input.survey, result, auf_db).replaced_rmse_db);
  }
  SetIfFinite(metrics, "gpmap." + name + ".rmse_db", MapRmseDb(auf_map, world, ap_count, 0));
  metrics.Set("gpmap." + name + ".grid_points", static_cast<double>(input.grid_m.size()));
  store.WriteDatabase({name, "raw", input.survey});
  store.WriteDatabase({name, "lost_recovered", result.after_lost});
  store.WriteDatabase({name, "abnormal_recovered", result.recovered});
  store.WriteDatabase({name, "auf", auf_db});

  // The baseline: a sojourn at every grid point of the same plan, one fingerprint per point.
  std::optional<FingerprintMap> baseline_map;
  if (params.baseline) {
    const robot::Trajectory stop_and_go = robot::BuildSurveyTrajectory(plan.path, SurveyMethod::kWithSojourn, motion);
    const robot::ExecutedSurvey baseline =
        robot::ExecuteSurvey(stop_and_go, SurveyMethod::kWithSojourn, name, 0, world, execution, rng.Fork("baseline"));
    store.WriteSurvey(baseline.survey);
    std::vector<Point2d> stops_m;
    for (const std::size_t w : plan.path.survey_waypoints) stops_m.push_back(plan.path.waypoints_m[w]);
    const std::vector<std::vector<const Scan*>> scans_of_stop = ScansOfStops(stop_and_go, baseline.survey.scans);
    AUF_CHECK(scans_of_stop.size() == stops_m.size()) << scans_of_stop.size() << " sojourns for " << stops_m.size() << " stops";
    const FingerprintDatabase baseline_db =
        WithNotHeardAsWeak(DatabaseFromStops(stops_m, scans_of_stop, ap_count), floor.aps, recovery_params.lost.both_lost_dbm);
    store.WriteDatabase({name, "baseline", baseline_db});
    const Stopwatch map_watch;
    baseline_map = recovery::FitFingerprintMap(baseline_db, regions_of(baseline_db), floor.aps, input.grid_m,
                                               input.region_of_grid, recovery_params);
    map_s += map_watch.Seconds();
    SetIfFinite(metrics, "gpmap." + name + ".baseline_rmse_db", MapRmseDb(*baseline_map, world, ap_count, 0));
  }
  WriteRecoveryMaps(writer, name, floor.aps, input, result, auf_db, auf_map, baseline_map);

  // Localization on day 0 (paper §VI-D): test walks through the survey area, on the map of each
  // database (raw and lost-recovered ones are fitted here; their detection fits warm-start them).
  if (params.localize) {
    const Stopwatch map_watch;
    // The raw database as logged: a reading not heard is -100 dBm in the fingerprint (no recovery).
    const FingerprintDatabase raw_db = WithNotHeardAsWeak(input.survey, floor.aps, recovery_params.lost.both_lost_dbm);
    const FingerprintMap raw_map = recovery::FitFingerprintMap(raw_db, input.region_of_location, floor.aps, input.grid_m,
                                                               input.region_of_grid, recovery_params, result.detection);
    const FingerprintMap lost_map = recovery::FitFingerprintMap(result.after_lost, input.region_of_location, floor.aps,
                                                                input.grid_m, input.region_of_grid, recovery_params, result.detection);
    map_s += map_watch.Seconds();
    robot::InflatedMap walkable = inflated;  // the walkers stay in the surveyed area
    for (int row = 0; row < walkable.geometry.height_cells; ++row) {
      for (int col = 0; col < walkable.geometry.width_cells; ++col) {
        const CellIndex cell{col, row};
        if (area.geometry.Contains(cell) && area.at(cell) <= 0) walkable.free[walkable.geometry.Offset(cell)] = 0;
      }
    }
    const std::vector<robot::TestWalk> walks =
        robot::GenerateTestWalks(walkable, input.grid_m, world, 0, params.walks, rng.Fork("test-walks"));
    std::vector<std::pair<std::string, const FingerprintMap*>> maps = {
        {"raw", &raw_map}, {"lost_recovered", &lost_map}, {"abnormal_recovered", &result.map}, {"auf", &auf_map}};
    if (baseline_map) maps.emplace_back("baseline", &*baseline_map);
    const Stopwatch watch;
    LocalizeFloor(writer, name, floor.map, walks, maps, ap_count, params, rng.Fork("localization"));
    const double seconds = watch.Seconds();
    metrics.Set("compute." + name + ".localization_s", seconds);
    writer.RecordTiming("localization." + name, seconds);
  }

  // Maintenance: each later survey recovers its abnormal readings from the previous database.
  FingerprintDatabase previous = auf_db;
  for (const int day : params.maintenance_days) {
    const robot::ExecutedSurvey today = robot::ExecuteSurvey(trajectory, SurveyMethod::kWithoutSojourn, name, day, world,
                                                             execution, rng.Fork("survey/day" + std::to_string(day)));
    store.WriteSurvey(today.survey);
    recovery::SignalRecoveryInput day_input;
    day_input.survey = DatabaseFromScans(today.survey.scans, ap_count);
    day_input.region_of_location = regions_of(day_input.survey);
    day_input.aps = floor.aps;
    day_input.previous = previous;
    day_input.grid_m = input.grid_m;
    day_input.region_of_grid = input.region_of_grid;
    const recovery::SignalRecoveryResult day_result = recovery::RecoverSignals(day_input, recovery_params);
    recovery_s += day_result.times.recovery_s();
    map_s += day_result.times.map_s;
    const std::string d = r + ".day" + std::to_string(day);
    metrics.Set(d + ".survey_scans", static_cast<double>(today.survey.scans.size()));
    SetScore(metrics, d, ScoreDay(today.truth, day_input.survey, day_result, day_result.recovered));
    metrics.Set(d + ".from_previous", static_cast<double>(day_result.recovered.Count(Provenance::kRecoveredFromPrevious)));
    metrics.Set(d + ".predicted_by_gp", static_cast<double>(day_result.recovered.Count(Provenance::kPredictedByGp)));
    SetIfFinite(metrics, "gpmap." + name + ".day" + std::to_string(day) + ".rmse_db",
                MapRmseDb(day_result.map, world, ap_count, day));
    store.WriteDatabase({name, "auf-day" + std::to_string(day), day_result.recovered});
    previous = day_result.recovered;
  }
  metrics.Set("compute." + name + ".recovery_s", recovery_s);
  metrics.Set("compute." + name + ".gpmap_s", map_s);
  writer.RecordTiming("recovery." + name, recovery_s);
  writer.RecordTiming("gpmap." + name, map_s);
}

}  // namespace auf::gui
