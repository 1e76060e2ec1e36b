#include "auf/core/recovery/signal_recovery.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "auf/core/error.hpp"
#include "auf/core/statistics.hpp"
#include "recovery/parallel.hpp"

namespace auf::recovery {

void SignalRecoveryParams::Validate() const {
  lost.Validate();
  abnormal.Validate();
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("SignalRecoveryParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(match_radius_m > 0, "match_radius_m", match_radius_m, "must be > 0");
  require(border_margin_m >= 0, "border_margin_m", border_margin_m, "must be >= 0");
  require(map_weak_spacing_m >= 0, "map_weak_spacing_m", map_weak_spacing_m, "must be >= 0");
  require(min_map_readings >= 2, "min_map_readings", min_map_readings, "must be >= 2");
  require(map_warm_relative_tolerance > 0 && map_warm_relative_tolerance < 1, "map_warm_relative_tolerance",
          map_warm_relative_tolerance, "must be in (0, 1)");
  require(map_tile_readings == 0 || map_tile_readings >= 50, "map_tile_readings", map_tile_readings,
          "must be 0 (never) or >= 50");
  require(threads >= 1 && threads <= 64, "threads", threads, "must be in [1, 64]");
  require(std::isfinite(weak_in_range_z), "weak_in_range_z", weak_in_range_z, "must be finite");
  require(sensitivity_quantile >= 0 && sensitivity_quantile < 1, "sensitivity_quantile", sensitivity_quantile,
          "must be in [0, 1)");
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Points bucketed on a square grid for radius queries.
class PointBuckets {
 public:
  PointBuckets(const std::vector<Point2d>& points, double cell_m) : points_(points), cell_(cell_m) {
    for (std::size_t i = 0; i < points.size(); ++i) buckets_[Key(points[i])].push_back(i);
  }
  /// The nearest point within `radius_m` (<= the bucket size), or -1.
  long Nearest(const Point2d& p, double radius_m) const {
    const auto [cx, cy] = Key(p);
    long best = -1;
    double best_d2 = radius_m * radius_m;
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = buckets_.find({cx + dx, cy + dy});
        if (it == buckets_.end()) continue;
        for (const std::size_t i : it->second) {
          const double d2 = (points_[i] - p).squaredNorm();
          // Nearest first, the lower index on a tie (buckets are visited in no particular order).
          if (d2 < best_d2 || (d2 == best_d2 && (best < 0 || static_cast<long>(i) < best))) {
            best_d2 = d2;
            best = static_cast<long>(i);
          }
        }
      }
    }
    return best;
  }

 private:
  std::pair<long, long> Key(const Point2d& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)), static_cast<long>(std::floor(p.y() / cell_))};
  }
  const std::vector<Point2d>& points_;
  double cell_;
  std::map<std::pair<long, long>, std::vector<std::size_t>> buckets_;
};

struct TaskKey {
  int region;
  int ap;
  Band band;
};

// Every (region, AP, band) of the scans' and the grid's regions, the APs' bands only.
std::vector<TaskKey> Tasks(const std::vector<int>& region_of_location, const std::vector<int>& region_of_grid,
                           const ApTable& aps) {
  std::set<int> region_ids(region_of_location.begin(), region_of_location.end());
  region_ids.insert(region_of_grid.begin(), region_of_grid.end());
  std::vector<TaskKey> tasks;
  for (const int region : region_ids) {
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (aps[a].HasBand(band)) tasks.push_back({region, static_cast<int>(a), band});
      }
    }
  }
  return tasks;
}

// The GP fit of one AP's task: params.mean where the AP's position is known (multi-wall only
// with walls), else the constant mean.
gp::FitParams TaskFit(const SignalRecoveryParams& params, const AccessPoint& ap) {
  gp::FitParams fit = params.abnormal.fit;
  if (params.mean == gp::MeanFunction::kConstant || !ap.position_m) return fit;
  fit.mean = params.mean == gp::MeanFunction::kMultiWall && !params.walls ? gp::MeanFunction::kLogDistance : params.mean;
  fit.ap_position_m = ap.position_m;
  fit.walls = params.walls;
  return fit;
}

// The map's posterior at `points` from the readings (x, y) under `hyper`: in one piece, or, for
// more than params.map_tile_readings readings, in spatially compact tiles of the points, each
// from the readings within max(border margin, 3 l) of its points (their kernel weight beyond is
// under exp(-4.5) = 1 %) under the mean function fitted on all of them.
void PredictMap(const std::vector<Point2d>& x, const Eigen::VectorXd& y, const gp::Hyperparameters& hyper,
                const gp::FitParams& fit, const std::vector<Point2d>& points, const SignalRecoveryParams& params,
                Eigen::VectorXd& mean, Eigen::VectorXd& reading) {
  Eigen::VectorXd variance;
  const auto precision = params.map_variance_single ? gp::VariancePrecision::kSingle : gp::VariancePrecision::kDouble;
  auto whole = [&] {
    gp::GaussianProcess::WithHyperparameters(x, y, hyper, fit).Predict(points, mean, variance, &reading, precision);
  };
  const std::size_t n = x.size();
  const auto tile_readings = static_cast<std::size_t>(params.map_tile_readings);
  if (tile_readings == 0 || n <= tile_readings || points.size() < 2) return whole();
  const std::size_t tiles = (n + tile_readings - 1) / tile_readings;
  const double reach_m = std::max(params.border_margin_m, 3 * hyper.length_scale_m);
  // Each tile's points and readings; the tiles only where they cost less than half the whole (a
  // long length scale reaches over most of a region from every tile).
  struct Tile {
    std::vector<std::size_t> at;  // into points
    std::vector<Point2d> points, x;
    std::vector<double> y;
  };
  std::vector<Tile> tile_list;
  auto cost = [](double readings, double targets) { return readings * readings * (readings / 3 + targets); };
  double tiled_cost = 0;
  for (std::vector<std::size_t>& at :
       gp::CompositeBlockIndices(points, (points.size() + tiles - 1) / tiles, gp::CompositeBlocks::kSpatial)) {
    Tile& tile = tile_list.emplace_back();
    tile.at = std::move(at);
    for (const std::size_t k : tile.at) tile.points.push_back(points[k]);
    const PointBuckets buckets(tile.points, reach_m);
    for (std::size_t i = 0; i < n; ++i) {
      if (buckets.Nearest(x[i], reach_m) < 0) continue;
      tile.x.push_back(x[i]);
      tile.y.push_back(y(static_cast<Eigen::Index>(i)));
    }
    tiled_cost += cost(static_cast<double>(tile.x.size()), static_cast<double>(tile.at.size()));
  }
  if (tiled_cost >= 0.5 * cost(static_cast<double>(n), static_cast<double>(points.size()))) return whole();
  const gp::MeanModel mean_model = gp::FitMean(x, y, fit);
  mean.resize(static_cast<Eigen::Index>(points.size()));
  reading.resize(static_cast<Eigen::Index>(points.size()));
  for (const Tile& tile : tile_list) {
    const auto m = static_cast<Eigen::Index>(tile.at.size());
    Eigen::VectorXd tile_mean(m), tile_reading(m);
    if (tile.x.size() < 2) {  // no reading within reach: the prior
      for (Eigen::Index k = 0; k < m; ++k) tile_mean(k) = mean_model.At(tile.points[static_cast<std::size_t>(k)]);
      tile_reading.setConstant(hyper.signal_sigma_db * hyper.signal_sigma_db + hyper.noise_sigma_db * hyper.noise_sigma_db);
    } else {
      const Eigen::Map<const Eigen::VectorXd> values(tile.y.data(), static_cast<Eigen::Index>(tile.y.size()));
      gp::GaussianProcess::WithHyperparameters(tile.x, values, hyper, mean_model, fit)
          .Predict(tile.points, tile_mean, variance, &tile_reading, precision);
    }
    for (Eigen::Index k = 0; k < m; ++k) {
      mean(static_cast<Eigen::Index>(tile.at[static_cast<std::size_t>(k)])) = tile_mean(k);
      reading(static_cast<Eigen::Index>(tile.at[static_cast<std::size_t>(k)])) = tile_reading(k);
    }
  }
}

bool Usable(const FingerprintDatabase& db, std::size_t i, std::size_t ap, Band band, double weak_dbm) {
  const double v = db.rssi_dbm(i, ap, band);
  return std::isfinite(v) && v > weak_dbm && db.provenance(i, ap, band) != Provenance::kLost;
}

}  // namespace

FingerprintMap FitFingerprintMap(const FingerprintDatabase& db, const std::vector<int>& region_of_location,
                                 const ApTable& aps, const std::vector<Point2d>& grid_m, const std::vector<int>& region_of_grid,
                                 const SignalRecoveryParams& params, const std::vector<DetectionTask>& warm_start) {
  params.Validate();
  const std::size_t n = db.location_count();
  if (region_of_location.size() != n || grid_m.size() != region_of_grid.size() || db.ap_count() != aps.size()) {
    throw InputError("<fingerprint map>", 0, "layout",
                     "= " + std::to_string(region_of_location.size()) + " regions for " + std::to_string(n) + " locations, " +
                         std::to_string(region_of_grid.size()) + " for " + std::to_string(grid_m.size()) +
                         " grid points, " + std::to_string(aps.size()) + " APs for " + std::to_string(db.ap_count()));
  }
  const double weak = params.lost.both_lost_dbm;
  const std::vector<TaskKey> tasks = Tasks(region_of_location, region_of_grid, aps);
  std::map<std::tuple<int, int, int>, const AbnormalDetection*> warm;
  for (const DetectionTask& t : warm_start) warm[{t.region, t.ap, BandIndex(t.band)}] = &t.detection;
  FingerprintMap map(grid_m, region_of_grid, aps.size());
  std::map<int, std::vector<std::size_t>> grid_of_region;
  for (std::size_t g = 0; g < grid_m.size(); ++g) grid_of_region[region_of_grid[g]].push_back(g);
  // Per region, the locations it fits: its own and those within the border margin of its grid points.
  std::map<int, std::vector<std::size_t>> scans_of_region;
  for (const auto& [region, points] : grid_of_region) {
    std::vector<Point2d> grid_points;
    for (const std::size_t g : points) grid_points.push_back(grid_m[g]);
    const PointBuckets buckets(grid_points, std::max(params.border_margin_m, 0.1));
    for (std::size_t i = 0; i < n; ++i) {
      if (region_of_location[i] == region ||
          (params.border_margin_m > 0 && buckets.Nearest(db.locations_m()[i], params.border_margin_m) >= 0)) {
        scans_of_region[region].push_back(i);
      }
    }
  }
  detail::ParallelFor(tasks.size(), params.threads, [&](std::size_t t) {
    const TaskKey& key = tasks[t];
    const auto grid_it = grid_of_region.find(key.region);
    if (grid_it == grid_of_region.end()) return;
    const auto ap = static_cast<std::size_t>(key.ap);
    std::vector<Point2d> x, own_x;  // every cell the map takes; the region's own
    std::vector<double> y, own_y;
    // find(), not operator[]: tasks run in parallel, and a region with grid points but no scans
    // has no entry to insert into.
    static const std::vector<std::size_t> kNoScans;
    const auto scans_it = scans_of_region.find(key.region);
    std::set<std::pair<long, long>> weak_cells;  // squares that already have a weak reading
    for (const std::size_t i : scans_it == scans_of_region.end() ? kNoScans : scans_it->second) {
      const double v = db.rssi_dbm(i, ap, key.band);
      if (!std::isfinite(v) || (v <= weak && !params.map_weak_readings)) continue;
      const Point2d& at = db.locations_m()[i];
      if (v <= weak && params.map_weak_spacing_m > 0 &&
          !weak_cells.insert({static_cast<long>(std::floor(at.x() / params.map_weak_spacing_m)),
                              static_cast<long>(std::floor(at.y() / params.map_weak_spacing_m))})
               .second) {
        continue;
      }
      x.push_back(at);
      y.push_back(v);
      if (region_of_location[i] == key.region) {
        own_x.push_back(at);
        own_y.push_back(v);
      }
    }
    std::vector<Point2d> points;
    for (const std::size_t g : grid_it->second) points.push_back(grid_m[g]);
    Eigen::VectorXd mean, variance, reading;
    if (static_cast<int>(y.size()) < params.min_map_readings) {
      const Eigen::Map<const Eigen::VectorXd> values(y.data(), static_cast<Eigen::Index>(y.size()));
      const double m = y.empty() ? weak : values.mean();
      const double v = y.empty() ? 25.0 : (values.array() - m).square().mean() + 4.0;
      mean = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(points.size()), m);
      reading = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(points.size()), v);
    } else {
      const Eigen::Map<const Eigen::VectorXd> values(y.data(), static_cast<Eigen::Index>(y.size()));
      const auto warm_it = warm.find({key.region, key.ap, BandIndex(key.band)});
      const AbnormalDetection* d = warm_it != warm.end() && warm_it->second->tested ? warm_it->second : nullptr;
      gp::FitParams fit = TaskFit(params, aps[ap]);
      gp::Hyperparameters hyper;
      if (d && !params.map_reoptimise) {
        hyper = d->final_fit;
      } else {
        if (d) {
          // (b)'s length scale, and the noise its kept readings show: the map's readings have the
          // abnormal ones replaced, and (b)'s noise had taken them in (peer data, 1000 scans: the
          // optimum's noise ratio lies 0.55 below (b)'s in log, 0.03 below this; 5.6 -> 5.0
          // evaluations per map fit, the map stage 6 % faster, maps equal to 0.001 dB).
          fit.initial = d->final_fit;
          if (d->inlier_noise_sigma_db > 0) fit.initial->noise_sigma_db = d->inlier_noise_sigma_db;
          fit.restarts = 0;
          fit.relative_tolerance = params.map_warm_relative_tolerance;
        }
        fit.max_fit_points = params.map_max_fit_points;
        // ML-II on the region's own cells (all of them when too few); the posterior on all.
        const bool own_only = static_cast<int>(own_y.size()) >= params.min_map_readings;
        hyper = gp::FitHyperparameters(
                    own_only ? own_x : x,
                    own_only ? Eigen::Map<const Eigen::VectorXd>(own_y.data(), static_cast<Eigen::Index>(own_y.size()))
                             : values,
                    fit)
                    .hyperparameters;
      }
      PredictMap(x, values, hyper, fit, points, params, mean, reading);
    }
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::size_t at = map.Offset(grid_it->second[k], ap, key.band);
      map.mean_dbm[at] = std::max(weak, mean(static_cast<Eigen::Index>(k)));
      map.variance_db2[at] = reading(static_cast<Eigen::Index>(k));
    }
  });
  return map;
}

ResurveyMerge MergeResurvey(FingerprintDatabase& recovered, const FingerprintDatabase& stops,
                            const std::vector<std::size_t>& location_of_stop) {
  if (stops.location_count() != location_of_stop.size() || stops.ap_count() != recovered.ap_count()) {
    throw InputError("<resurvey merge>", 0, "stops",
                     "= " + std::to_string(stops.location_count()) + " stops for " + std::to_string(location_of_stop.size()) +
                         " locations, " + std::to_string(stops.ap_count()) + " APs for " + std::to_string(recovered.ap_count()));
  }
  ResurveyMerge merge;
  for (std::size_t k = 0; k < location_of_stop.size(); ++k) {
    const std::size_t i = location_of_stop[k];
    if (i >= recovered.location_count()) {
      throw InputError("<resurvey merge>", 0, "location_of_stop[" + std::to_string(k) + "]",
                       "= " + std::to_string(i) + ": the database has " + std::to_string(recovered.location_count()));
    }
    for (std::size_t a = 0; a < recovered.ap_count(); ++a) {
      for (const Band band : kBands) {
        if (recovered.provenance(i, a, band) != Provenance::kPredictedByGp) continue;
        if (stops.provenance(k, a, band) == Provenance::kMeasured) {
          recovered.Set(i, a, band, stops.rssi_dbm(k, a, band), Provenance::kResurveyed);
          ++merge.replaced;
        } else {
          ++merge.not_heard;
        }
      }
    }
  }
  return merge;
}

SignalRecoveryResult RecoverSignals(const SignalRecoveryInput& input, const SignalRecoveryParams& params) {
  params.Validate();
  const FingerprintDatabase& survey = input.survey;
  const std::size_t n = survey.location_count();
  if (input.region_of_location.size() != n) {
    throw InputError("<signal recovery>", 0, "regions", "= " + std::to_string(input.region_of_location.size()) +
                                                            " for " + std::to_string(n) + " scans");
  }
  if (input.grid_m.size() != input.region_of_grid.size()) {
    throw InputError("<signal recovery>", 0, "grid regions", "= " + std::to_string(input.region_of_grid.size()) +
                                                                 " for " + std::to_string(input.grid_m.size()) + " points");
  }
  if (input.previous && input.previous->ap_count() != survey.ap_count()) {
    throw InputError("<signal recovery>", 0, "previous database",
                     "has " + std::to_string(input.previous->ap_count()) + " APs, today's " +
                         std::to_string(survey.ap_count()));
  }
  const double weak = params.lost.both_lost_dbm;
  SignalRecoveryResult result;

  // (a) Lost signals.
  auto start = Clock::now();
  result.after_lost = survey;
  LostRecoveryParams lost = params.lost;
  lost.threads = params.threads;
  result.lost = RecoverLostSignals(result.after_lost, input.region_of_location, input.aps, lost);
  result.times.lost_s = Since(start);

  // (b) Abnormal signals, per (region, AP, band).
  start = Clock::now();
  const std::vector<TaskKey> tasks = Tasks(input.region_of_location, input.region_of_grid, input.aps);
  std::vector<std::vector<std::size_t>> task_cells(tasks.size());
  std::vector<std::vector<std::size_t>> task_weak(tasks.size());  // weak fills asked about (weak_in_range)
  result.heard_floor_dbm.fill(std::numeric_limits<double>::quiet_NaN());
  if (params.weak_in_range) {
    for (const Band band : kBands) {
      std::vector<double> heard;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t a = 0; a < input.aps.size(); ++a) {
          if (survey.provenance(i, a, band) == Provenance::kMeasured && survey.rssi_dbm(i, a, band) > weak) {
            heard.push_back(survey.rssi_dbm(i, a, band));
          }
        }
      }
      result.heard_floor_dbm[static_cast<std::size_t>(BandIndex(band))] = Percentile(std::move(heard), 100 * params.sensitivity_quantile);
    }
  }
  result.detection.resize(tasks.size());
  detail::ParallelFor(tasks.size(), params.threads, [&](std::size_t t) {
    const auto task_start = Clock::now();
    const TaskKey& key = tasks[t];
    const auto ap = static_cast<std::size_t>(key.ap);
    std::vector<Point2d> x;
    std::vector<double> y;
    HeardQuery query;  // the weak fills, with weak_in_range
    const double floor = result.heard_floor_dbm[static_cast<std::size_t>(BandIndex(key.band))];
    query.floor_dbm = floor;
    query.z = params.weak_in_range_z;
    for (std::size_t i = 0; i < n; ++i) {
      if (input.region_of_location[i] != key.region) continue;
      if (Usable(result.after_lost, i, ap, key.band, weak)) {
        task_cells[t].push_back(i);
        x.push_back(survey.locations_m()[i]);
        y.push_back(result.after_lost.rssi_dbm(i, ap, key.band));
      } else if (std::isfinite(floor) && result.after_lost.provenance(i, ap, key.band) == Provenance::kFilledWeak) {
        task_weak[t].push_back(i);
        query.points_m.push_back(survey.locations_m()[i]);
      }
    }
    DetectionTask& out = result.detection[t];
    out.region = key.region;
    out.ap = key.ap;
    out.band = key.band;
    out.readings = static_cast<int>(y.size());
    AbnormalDetectionParams abnormal = params.abnormal;
    abnormal.fit = TaskFit(params, input.aps[ap]);
    out.detection = DetectAbnormal(x, Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())),
                                   abnormal, query);
    out.seconds = Since(task_start);
  });
  if (params.refine_lost) {
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const AbnormalDetection& d = result.detection[t].detection;
      if (!d.tested) continue;
      std::vector<bool> removed(task_cells[t].size(), false);
      for (const std::size_t k : d.abnormal) removed[k] = true;
      const auto ap = static_cast<std::size_t>(tasks[t].ap);
      for (std::size_t k = 0; k < task_cells[t].size(); ++k) {
        const std::size_t i = task_cells[t][k];
        if (removed[k] || result.after_lost.provenance(i, ap, tasks[t].band) != Provenance::kRecoveredDualBand) continue;
        result.after_lost.Set(i, ap, tasks[t].band, std::max(weak, d.fitted_db(static_cast<Eigen::Index>(k))),
                              Provenance::kRecoveredDualBand);
        ++result.lost_refined;
      }
    }
  }
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const std::vector<bool>& heard = result.detection[t].detection.query_heard;
    for (std::size_t j = 0; j < heard.size(); ++j) {
      if (!heard[j]) continue;
      result.after_lost.Set(task_weak[t][j], static_cast<std::size_t>(tasks[t].ap), tasks[t].band,
                            std::numeric_limits<double>::quiet_NaN(), Provenance::kLost);
      ++result.weak_in_range;
    }
  }
  result.recovered = result.after_lost;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    for (const std::size_t k : result.detection[t].detection.abnormal) {
      const std::size_t i = task_cells[t][k];
      result.recovered.Set(i, static_cast<std::size_t>(tasks[t].ap), tasks[t].band,
                           result.recovered.rssi_dbm(i, static_cast<std::size_t>(tasks[t].ap), tasks[t].band),
                           Provenance::kAbnormal);
    }
  }
  result.times.detect_s = Since(start);

  // (c) Abnormal recovery: from the previous database shifted by the day shift, else the GP.
  start = Clock::now();
  std::vector<long> match(n, -1);
  if (input.previous) {
    const PointBuckets buckets(input.previous->locations_m(), params.match_radius_m);
    for (std::size_t i = 0; i < n; ++i) match[i] = buckets.Nearest(survey.locations_m()[i], params.match_radius_m);
    for (std::size_t a = 0; a < input.aps.size(); ++a) {
      for (const Band band : kBands) {
        if (!input.aps[a].HasBand(band)) continue;
        std::vector<double> differences;
        for (std::size_t i = 0; i < n; ++i) {
          if (match[i] < 0 || result.recovered.provenance(i, a, band) == Provenance::kAbnormal) continue;
          const double today = result.recovered.rssi_dbm(i, a, band);
          const double before = input.previous->rssi_dbm(static_cast<std::size_t>(match[i]), a, band);
          if (std::isfinite(today) && std::isfinite(before) && today > weak && before > weak) {
            differences.push_back(today - before);
          }
        }
        result.shifts.push_back({static_cast<int>(a), band, Median(differences), static_cast<int>(differences.size())});
      }
    }
  }
  auto shift_of = [&](std::size_t ap, Band band) {
    for (const DayShift& s : result.shifts) {
      if (s.ap == static_cast<int>(ap) && s.band == band) return s.shift_db;
    }
    return 0.0;
  };
  std::set<std::size_t> resurvey;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const auto ap = static_cast<std::size_t>(tasks[t].ap);
    const AbnormalDetection& d = result.detection[t].detection;
    for (std::size_t k = 0; k < d.abnormal.size(); ++k) {
      const std::size_t i = task_cells[t][d.abnormal[k]];
      const double before = match[i] >= 0 ? input.previous->rssi_dbm(static_cast<std::size_t>(match[i]), ap, tasks[t].band)
                                          : std::numeric_limits<double>::quiet_NaN();
      if (std::isfinite(before) && before > weak) {
        result.recovered.Set(i, ap, tasks[t].band, before + shift_of(ap, tasks[t].band), Provenance::kRecoveredFromPrevious);
      } else {
        result.recovered.Set(i, ap, tasks[t].band, std::max(weak, d.predicted_db[k]), Provenance::kPredictedByGp);
      }
      if (!input.previous) resurvey.insert(i);
    }
  }
  result.resurvey_locations.assign(resurvey.begin(), resurvey.end());
  result.times.abnormal_recovery_s = Since(start);

  // (d) The GP map.
  start = Clock::now();
  result.map = FitFingerprintMap(result.recovered, input.region_of_location, input.aps, input.grid_m, input.region_of_grid,
                                 params, result.detection);
  result.times.map_s = Since(start);
  return result;
}

}  // namespace auf::recovery
