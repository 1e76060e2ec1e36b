#include "real_data_stage.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "auf/core/io/dataset_formats.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "localization_stage.hpp"
#include "stopwatch.hpp"

namespace auf::gui {

namespace {

// The radios heard in at least `min_scans` scans, as a new table (same order).
ApTable FrequentRadios(const ScanLog& log, std::size_t min_scans) {
  std::vector<std::size_t> scans(log.aps.size(), 0);
  for (const Scan& scan : log.scans) {
    std::vector<bool> heard(log.aps.size(), false);
    for (const Reading& r : scan.readings)
      heard[static_cast<std::size_t>(r.ap)] = heard[static_cast<std::size_t>(r.ap)] || r.rssi_dbm;
    for (std::size_t a = 0; a < heard.size(); ++a) scans[a] += heard[a] ? 1 : 0;
  }
  ApTable kept;
  for (std::size_t a = 0; a < log.aps.size(); ++a) {
    if (scans[a] >= min_scans) kept.Add(log.aps[a]);
  }
  return kept;
}

// Square tiles of the survey area, numbered in order of first appearance.
class Tiles {
 public:
  Tiles(Point2d origin, double size) : origin_(std::move(origin)), size_(size) {}
  int Of(const Point2d& p) {
    const std::pair<long, long> key{std::lround(std::floor((p.x() - origin_.x()) / size_)),
                                    std::lround(std::floor((p.y() - origin_.y()) / size_))};
    return ids_.emplace(key, static_cast<int>(ids_.size())).first->second;
  }
  std::size_t count() const { return ids_.size(); }

 private:
  Point2d origin_;
  double size_;
  std::map<std::pair<long, long>, int> ids_;
};

}  // namespace

void PruneRareRadios(ImportedFloor* floor, std::size_t min_scans, ImportDiagnostics* diagnostics) {
  const ApTable aps = FrequentRadios(floor->survey, min_scans);
  if (diagnostics && aps.size() < floor->survey.aps.size()) {
    diagnostics->Exclude("rare_radio.radios", floor->survey.aps.size() - aps.size());
  }
  const ImportPolicy quiet;
  for (ImportedFloor::TestSet& test : floor->tests) {
    ScanLog log;
    log.aps = floor->survey.aps;
    log.scans = std::move(test.scans);
    RemapToApTable(&log, aps, quiet);
    test.scans = std::move(log.scans);
  }
  RemapToApTable(&floor->survey, aps, quiet);
}

void RecoverImportedFloor(RunWriter& writer, ImportedFloor floor, const RealDataStageParams& params,
                          Rng rng) {
  const std::string& name = floor.name;
  Metrics& metrics = writer.metrics();
  const ApTable& aps = floor.survey.aps;
  if (aps.empty() || floor.survey.scans.empty()) {
    throw InputError(name, 0, "radios",
                     "no survey scan with a radio heard in " +
                         std::to_string(params.min_radio_scans) +
                         " scans: nothing to recover or map");
  }

  // Locations, regions and the grid.
  recovery::SignalRecoveryInput input;
  input.survey = DatabaseFromScans(floor.survey.scans, aps.size());
  input.aps = aps;
  const std::vector<Point2d>& locations = input.survey.locations_m();
  Point2d low = locations.front(), high = locations.front();
  for (const Point2d& p : locations) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const Point2d extent = high - low;
  if (extent.maxCoeff() > params.max_extent_m) {
    throw InputError(
        name, 0, "x_m",
        "the survey spans " + std::to_string(extent.x()) + " x " + std::to_string(extent.y()) +
            " m, more than " + std::to_string(params.max_extent_m) +
            " m: a position is far off (another unit, a geographic or projected frame?)");
  }
  std::size_t regions = 0;
  if (!floor.plan_grid_m.empty()) {
    // The plan of the segmented map: its grid and regions; a location joins its nearest point's.
    input.grid_m = floor.plan_grid_m;
    input.region_of_grid = floor.plan_region_of_grid;
    for (const Point2d& p : locations) {
      std::size_t best = 0;
      for (std::size_t g = 1; g < input.grid_m.size(); ++g) {
        if ((input.grid_m[g] - p).squaredNorm() < (input.grid_m[best] - p).squaredNorm()) best = g;
      }
      input.region_of_location.push_back(input.region_of_grid[best]);
    }
    regions = std::set<int>(input.region_of_grid.begin(), input.region_of_grid.end()).size();
  } else {
    Tiles tiles(low, params.region_size_m);
    for (const Point2d& p : locations) input.region_of_location.push_back(tiles.Of(p));
    // Grid: a lattice over the surveyed area, points near a survey location (and free on a map),
    // each in the region of its nearest location.
    const double cell = params.grid_reach_m;
    std::unordered_map<long long, std::vector<std::size_t>> near;  // hash grid of locations
    auto cell_key = [&](long cx, long cy) {
      return (static_cast<long long>(cx) << 32) ^ static_cast<long long>(cy & 0xffffffff);
    };
    for (std::size_t i = 0; i < locations.size(); ++i) {
      near[cell_key(std::lround(std::floor(locations[i].x() / cell)),
                    std::lround(std::floor(locations[i].y() / cell)))]
          .push_back(i);
    }
    for (double y = low.y() - params.grid_reach_m; y <= high.y() + params.grid_reach_m;
         y += params.grid_spacing_m) {
      for (double x = low.x() - params.grid_reach_m; x <= high.x() + params.grid_reach_m;
           x += params.grid_spacing_m) {
        const Point2d g(x, y);
        if (!floor.map.empty()) {
          const auto c = floor.map.CellAt(g);
          if (!c || !floor.map.IsFree(*c)) continue;
        }
        const long cx = std::lround(std::floor(x / cell)), cy = std::lround(std::floor(y / cell));
        double best = params.grid_reach_m;
        std::optional<std::size_t> nearest;
        for (long dx = -1; dx <= 1; ++dx) {
          for (long dy = -1; dy <= 1; ++dy) {
            const auto it = near.find(cell_key(cx + dx, cy + dy));
            if (it == near.end()) continue;
            for (const std::size_t i : it->second) {
              const double d = DistanceM(g, locations[i]);
              if (d <= best) {
                best = d;
                nearest = i;
              }
            }
          }
        }
        if (!nearest) continue;
        input.grid_m.push_back(g);
        input.region_of_grid.push_back(input.region_of_location[*nearest]);
      }
    }
    regions = tiles.count();
  }

  recovery::SignalRecoveryParams recovery_params;
  recovery_params.threads = params.threads;
  recovery_params.map_weak_readings = true;
  recovery_params.weak_in_range = params.weak_in_range;
  Stopwatch recovery_watch;
  const recovery::SignalRecoveryResult result = recovery::RecoverSignals(input, recovery_params);
  const double weak = recovery_params.lost.both_lost_dbm;
  auto map_of = [&](const FingerprintDatabase& db) {
    return recovery::FitFingerprintMap(db, input.region_of_location, aps, input.grid_m,
                                       input.region_of_grid, recovery_params, result.detection);
  };
  const FingerprintDatabase raw_db = WithNotHeardAsWeak(input.survey, aps, weak);
  const FingerprintMap raw_map = map_of(raw_db);
  const FingerprintMap lost_map = map_of(result.after_lost);
  const double recovery_s = recovery_watch.Seconds();

  std::size_t flagged = 0, single_band = 0;
  for (std::size_t i = 0; i < result.recovered.location_count(); ++i) {
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands)
        flagged += FlaggedAbnormal(result.recovered.provenance(i, a, band)) ? 1 : 0;
    }
  }
  for (const AccessPoint& ap : aps.aps()) single_band += ap.IsDualBand() ? 0 : 1;
  const std::string r = "recovery." + name;
  metrics.Set(r + ".survey_scans", static_cast<double>(floor.survey.scans.size()));
  metrics.Set(r + ".regions", static_cast<double>(regions));
  metrics.Set(r + ".aps", static_cast<double>(aps.size()));
  metrics.Set(r + ".single_band_aps", static_cast<double>(single_band));
  metrics.Set(r + ".lost_recovered", static_cast<double>(result.lost.recovered));
  metrics.Set(r + ".filled_weak", static_cast<double>(result.lost.filled_weak));
  if (params.weak_in_range) metrics.Set(r + ".weak_in_range", static_cast<double>(result.weak_in_range));
  metrics.Set(r + ".abnormal_flagged", static_cast<double>(flagged));
  metrics.Set("gpmap." + name + ".grid_points", static_cast<double>(input.grid_m.size()));
  metrics.Set("compute." + name + ".recovery_s", result.times.recovery_s());
  metrics.Set("compute." + name + ".gpmap_s", recovery_s - result.times.recovery_s());
  writer.RecordTiming("recovery." + name, recovery_s);

  RunDatabase& store = writer.database();
  store.WriteDatabase({name, "raw", raw_db});
  store.WriteDatabase({name, "lost_recovered", result.after_lost});
  store.WriteDatabase({name, "abnormal_recovered", result.recovered});
  store.WriteFingerprintMap({name, "raw", raw_map});
  store.WriteFingerprintMap({name, "lost_recovered", lost_map});
  store.WriteFingerprintMap({name, "abnormal_recovered", result.map});

  // Localization of each test set on the three maps.
  Stopwatch localization_watch;
  for (const ImportedFloor::TestSet& test : floor.tests) {
    if (test.scans.empty()) continue;
    const std::string key = floor.tests.size() == 1 ? name : name + "-" + test.label;
    robot::TestWalk walk;
    walk.scans = test.scans;
    const std::vector<Localized> localized = LocalizeWalks(
        floor.map.empty() ? nullptr : &floor.map, {walk},
        {{"raw", &raw_map}, {"lost_recovered", &lost_map}, {"abnormal_recovered", &result.map}},
        aps.size(), params.localizer, params.particle_filter, rng.Fork(key), floor.tests_are_walks,
        params.pf_odometry);
    for (const Localized& l : localized) RecordLocalization(writer, key, l);
    metrics.Set("localization." + key + ".test_scans", static_cast<double>(test.scans.size()));
  }
  if (!floor.tests.empty())
    metrics.Set("compute." + name + ".localization_s", localization_watch.Seconds());
}

}  // namespace auf::gui
