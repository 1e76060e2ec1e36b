#include "auf/robot/radio/studies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "auf/core/error.hpp"

namespace auf::robot {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
/// Histogram bins of the band-difference fit: 2 dB keeps a few hundred samples per AP from
/// turning the goodness of fit into a measure of sampling noise.
constexpr double kFitBinWidthDb = 2.0;

PoseAtTime StandStill(const Point2d& p) {
  return [p](double) { return Pose2d{p, 0.0}; };
}

/// Mean of the received readings of one radio over scans; NaN if none.
double MeanReceived(const std::vector<Scan>& scans, int ap, Band band) {
  double sum = 0;
  int n = 0;
  for (const Scan& scan : scans) {
    if (const Reading* r = scan.Find(ap, band); r && r->rssi_dbm) {
      sum += *r->rssi_dbm;
      ++n;
    }
  }
  return n ? sum / n : kNan;
}

/// Readings within this distance of their median count towards a sojourn value.
constexpr double kSojournOutlierDb = 6.0;

/// The value of a sojourn: the mean of the received readings of its scans that lie within 6 dB
/// of their median, so a single disturbed scan does not pull it; NaN if none.
double SojournValue(const std::vector<Scan>& scans, int ap, Band band) {
  std::vector<double> values;
  for (const Scan& scan : scans) {
    if (const Reading* r = scan.Find(ap, band); r && r->rssi_dbm) values.push_back(*r->rssi_dbm);
  }
  if (values.empty()) return kNan;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t mid = sorted.size() / 2;
  const double median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  double sum = 0;
  int n = 0;
  for (double v : values) {
    if (std::abs(v - median) <= kSojournOutlierDb) {
      sum += v;
      ++n;
    }
  }
  return sum / n;  // n >= 1: the median's own neighbourhood is never empty
}

const Room* LargestRoom(const FloorPlan& plan, const std::string& kind) {
  const Room* best = nullptr;
  double best_area = 0;
  for (const Room& room : plan.rooms) {
    if (room.kind != kind) continue;
    const Point2d size = room.max_m - room.min_m;
    const double area = kind == "corridor" ? std::max(size.x(), size.y()) : size.x() * size.y();
    if (area > best_area) {
      best_area = area;
      best = &room;
    }
  }
  return best;
}

int NearestAp(const ApTable& aps, const Point2d& p) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < aps.size(); ++i) {
    const double d = DistanceM(*aps[i].position_m, p);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

/// Accumulates the loss statistics from the ground truth of complete scans.
struct LossCounter {
  std::size_t strong[2] = {0, 0}, single_lost[2] = {0, 0}, both_lost = 0, both_lost_weak = 0, readings = 0;
  void Add(const std::vector<ReadingTruth>& truth, const RadioStudyParams& params) {
    for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
      const ReadingTruth &a = truth[i], &b = truth[i + 1];
      if (a.scan != b.scan || a.ap != b.ap || a.band != Band::k2G4 || b.band != Band::k5G) continue;
      readings += 2;
      const bool lost[2] = {a.loss != LossCause::kReceived, b.loss != LossCause::kReceived};
      const double clean[2] = {a.clean_dbm, b.clean_dbm};
      for (int k = 0; k < 2; ++k) {
        if (clean[k] <= params.strong_threshold_dbm) continue;
        ++strong[k];
        single_lost[k] += lost[k] && !lost[1 - k] ? 1 : 0;
      }
      if (lost[0] && lost[1]) {
        ++both_lost;
        both_lost_weak += std::max(clean[0], clean[1]) < params.weak_threshold_dbm ? 1 : 0;
      }
      ++i;
    }
  }
};

}  // namespace

void RadioStudyParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("RadioStudyParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(fixed_duration_s >= 60, "fixed_duration_s", fixed_duration_s, "must be >= 60");
  require(corridor_length_m >= 10, "corridor_length_m", corridor_length_m, "must be >= 10");
  require(corridor_points >= 5, "corridor_points", corridor_points, "must be >= 5");
  require(point_sojourn_s >= 3, "point_sojourn_s", point_sojourn_s, "must be >= 3");
  require(shift_days >= 1, "shift_days", shift_days, "must be >= 1");
  require(floor_survey_step_m >= 0.5, "floor_survey_step_m", floor_survey_step_m, "must be >= 0.5");
  require(heatmap_step_m >= 0.5, "heatmap_step_m", heatmap_step_m, "must be >= 0.5");
  require(moving_speed_mps > 0 && moving_speed_mps <= 2, "moving_speed_mps", moving_speed_mps, "must be in (0, 2]");
}

RadioStudyResults RunRadioStudies(const Floor& floor, const Floor& heatmap_floor, const RadioParams& radio,
                                  const ScannerParams& scanner_params, const RadioStudyParams& params, Rng& rng) {
  params.Validate();
  RadioStudyResults results;
  results.floor = floor.plan.name;
  results.heatmap_floor = heatmap_floor.plan.name;
  for (const AccessPoint& ap : floor.aps.aps()) results.ap_names.push_back(ap.name);
  Rng world_rng = rng.Fork("radio/" + floor.plan.name);
  const RadioWorld world(floor.plan, floor.aps, radio, world_rng);
  Scanner scanner(world, scanner_params, rng.Fork("scanner/" + floor.plan.name));
  LossCounter losses;
  double clock_s = 0.0;  // one continuous clock for the disturbance processes

  // (a) Two fixed locations for two hours.
  const Room* corridor = LargestRoom(floor.plan, "corridor");
  const Room* office = LargestRoom(floor.plan, "office");
  if (!corridor || !office) throw PlanningError("radio studies: floor '" + floor.plan.name + "' has no corridor or office");
  const std::pair<std::string, Point2d> locations[2] = {
      {"corridor", 0.5 * (corridor->min_m + corridor->max_m)}, {"office", 0.5 * (office->min_m + office->max_m)}};
  for (const auto& [name, where] : locations) {
    std::vector<ReadingTruth> truth;
    const std::vector<Scan> scans = scanner.ScanAlong(clock_s, clock_s + params.fixed_duration_s, StandStill(where), 0, &truth);
    clock_s += params.fixed_duration_s;
    losses.Add(truth, params);
    FixedLocationResult fixed;
    fixed.name = name;
    fixed.position_m = where;
    for (std::size_t ap = 0; ap < floor.aps.size(); ++ap) {
      for (Band band : kBands) {
        int lost = 0;
        for (const Scan& scan : scans) {
          const Reading* r = scan.Find(static_cast<int>(ap), band);
          lost += (!r || !r->rssi_dbm) ? 1 : 0;
        }
        const double ratio = static_cast<double>(lost) / static_cast<double>(scans.size());
        const double mean = MeanReceived(scans, static_cast<int>(ap), band);
        (band == Band::k2G4 ? fixed.loss_ratio_24 : fixed.loss_ratio_5).push_back(ratio);
        (band == Band::k2G4 ? fixed.mean_dbm_24 : fixed.mean_dbm_5).push_back(mean);
      }
    }
    results.fixed.push_back(std::move(fixed));
  }

  // (b) and (d): along the longest corridor towards the AP nearest to one of its ends.
  {
    const Point2d size = corridor->max_m - corridor->min_m;
    const bool along_x = size.x() >= size.y();
    const double length = std::min(params.corridor_length_m, (along_x ? size.x() : size.y()) - 1.0);
    if (length < 10.0) throw PlanningError("radio studies: no corridor of 10 m or more on '" + floor.plan.name + "'");
    const Point2d centre = 0.5 * (corridor->min_m + corridor->max_m);
    const Point2d axis = along_x ? Point2d(1, 0) : Point2d(0, 1);
    const Point2d end_a = centre - axis * (length / 2), end_b = centre + axis * (length / 2);
    const int ap_a = NearestAp(floor.aps, end_a), ap_b = NearestAp(floor.aps, end_b);
    const bool towards_b = DistanceM(*floor.aps[static_cast<std::size_t>(ap_b)].position_m, end_b) <
                           DistanceM(*floor.aps[static_cast<std::size_t>(ap_a)].position_m, end_a);
    const int ap = towards_b ? ap_b : ap_a;
    const Point2d start = towards_b ? end_a : end_b, finish = towards_b ? end_b : end_a;
    CorridorTraceResult& trace = results.corridor;
    trace.ap_name = floor.aps[static_cast<std::size_t>(ap)].name;
    trace.later_day = params.shift_days;
    for (int day : {0, params.shift_days}) {
      for (int i = 0; i < params.corridor_points; ++i) {
        const double t = static_cast<double>(i) / (params.corridor_points - 1);
        const Point2d p = start + t * (finish - start);
        const std::vector<Scan> scans = scanner.ScanAlong(clock_s, clock_s + params.point_sojourn_s, StandStill(p), day, nullptr);
        clock_s += params.point_sojourn_s + 2.0;  // and a short drive to the next point
        if (day == 0) {
          trace.distance_m.push_back(t * length);
          trace.rssi_24.push_back(SojournValue(scans, ap, Band::k2G4));
          trace.rssi_5.push_back(SojournValue(scans, ap, Band::k5G));
        } else {
          trace.rssi_24_later.push_back(SojournValue(scans, ap, Band::k2G4));
          trace.rssi_5_later.push_back(SojournValue(scans, ap, Band::k5G));
        }
      }
    }
    trace.correlation = PearsonR(trace.rssi_24, trace.rssi_5);
    // Day shift per band: the median difference (robust to disturbed points, as the paper's
    // maintenance offset is estimated from normal readings). Residual: the spread left after
    // removing it, as 1.4826 * MAD, which equals the standard deviation for Gaussian noise but is
    // not dominated by the few disturbance bursts.
    auto median = [](std::vector<double> v) {
      if (v.empty()) return kNan;
      std::sort(v.begin(), v.end());
      const std::size_t mid = v.size() / 2;
      return v.size() % 2 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
    };
    std::vector<double> residuals;
    for (int b = 0; b < 2; ++b) {
      const auto& before = b == 0 ? trace.rssi_24 : trace.rssi_5;
      const auto& after = b == 0 ? trace.rssi_24_later : trace.rssi_5_later;
      std::vector<double> diffs;
      for (std::size_t i = 0; i < before.size(); ++i) {
        if (std::isfinite(before[i]) && std::isfinite(after[i])) diffs.push_back(after[i] - before[i]);
      }
      const double shift = median(diffs);
      (b == 0 ? trace.day_shift_db_24 : trace.day_shift_db_5) = shift;
      for (double d : diffs) residuals.push_back(std::abs(d - shift));
    }
    trace.day_shift_residual_db = residuals.size() > 1 ? 1.4826 * median(residuals) : kNan;
  }

  // (c) A floor survey with one 3 s scan per grid point: band differences of the two APs with
  // the most dual-band readings.
  {
    std::vector<std::vector<double>> differences(floor.aps.size());
    std::vector<ReadingTruth> truth;
    std::vector<Scan> survey;
    const double step = params.floor_survey_step_m;
    for (double y = step / 2; y < floor.plan.height_m; y += step) {
      for (double x = step / 2; x < floor.plan.width_m; x += step) {
        const Point2d p(x, y);
        if (!floor.map.IsFree(floor.map.CellAt(p).value_or(CellIndex{-1, -1}))) continue;
        const std::vector<Scan> scans = scanner.ScanAlong(clock_s, clock_s + 3.0, StandStill(p), 0, &truth);
        clock_s += 3.0 + step / params.moving_speed_mps;
        survey.insert(survey.end(), scans.begin(), scans.end());
        for (std::size_t ap = 0; ap < floor.aps.size(); ++ap) {
          const Reading* a = scans.front().Find(static_cast<int>(ap), Band::k2G4);
          const Reading* b = scans.front().Find(static_cast<int>(ap), Band::k5G);
          if (a && b && a->rssi_dbm && b->rssi_dbm) differences[ap].push_back(*a->rssi_dbm - *b->rssi_dbm);
        }
      }
    }
    losses.Add(truth, params);
    results.floor_survey = ComputeSurveyRadioStatistics(survey, floor.aps);
    std::vector<std::size_t> order(floor.aps.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return differences[a].size() > differences[b].size(); });
    for (std::size_t k = 0; k < std::min<std::size_t>(2, order.size()); ++k) {
      BandDifferenceResult fit;
      fit.ap_name = floor.aps[order[k]].name;
      fit.differences_db = differences[order[k]];
      const double n = static_cast<double>(fit.differences_db.size());
      if (n >= 2) {
        fit.mean_db = std::accumulate(fit.differences_db.begin(), fit.differences_db.end(), 0.0) / n;
        double var = 0;
        for (double d : fit.differences_db) var += (d - fit.mean_db) * (d - fit.mean_db);
        fit.sd_db = std::sqrt(var / (n - 1));
      }
      fit.fit_r2 = NormalFitR2(fit.differences_db, kFitBinWidthDb);
      results.band_difference.push_back(std::move(fit));
    }
  }

  // (e) Heatmaps of one AP over the open area of the heatmap floor.
  {
    const Room* area = LargestRoom(heatmap_floor.plan, "square");
    if (!area) area = LargestRoom(heatmap_floor.plan, "office");
    if (!area) throw PlanningError("radio studies: floor '" + heatmap_floor.plan.name + "' has no open area");
    Rng heat_world_rng = rng.Fork("radio/" + heatmap_floor.plan.name);
    const RadioWorld heat_world(heatmap_floor.plan, heatmap_floor.aps, radio, heat_world_rng);
    Scanner heat_scanner(heat_world, scanner_params, rng.Fork("scanner/" + heatmap_floor.plan.name));
    HeatmapResult& heat = results.heatmap;
    const Point2d centre = 0.5 * (area->min_m + area->max_m);
    const int ap = NearestAp(heatmap_floor.aps, centre);
    heat.ap_name = heatmap_floor.aps[static_cast<std::size_t>(ap)].name;
    heat.band = Band::k2G4;
    const double step = params.heatmap_step_m;
    const Point2d size = area->max_m - area->min_m;
    heat.grid = GridGeometry{static_cast<int>(std::floor(size.x() / step)), static_cast<int>(std::floor(size.y() / step)),
                             step, area->min_m};
    heat.sojourn_9s.assign(heat.grid.size(), kNan);
    heat.sojourn_3s.assign(heat.grid.size(), kNan);
    std::vector<ReadingTruth> truth;
    double t = 0.0;
    for (const auto& [seconds, cells] : {std::make_pair(9.0, &heat.sojourn_9s), std::make_pair(3.0, &heat.sojourn_3s)}) {
      for (int r = 0; r < heat.grid.height_cells; ++r) {
        for (int c = 0; c < heat.grid.width_cells; ++c) {
          const Point2d p = heat.grid.CellCenter({c, r});
          const std::vector<Scan> scans = heat_scanner.ScanAlong(t, t + seconds, StandStill(p), 0, &truth);
          t += seconds + step / params.moving_speed_mps;
          (*cells)[heat.grid.Offset({c, r})] = SojournValue(scans, ap, heat.band);
        }
      }
    }
    // Moving: a lawnmower over the cell rows at the survey speed, scanning on the move; each
    // scan is binned by its logged pose, as a robot would.
    std::vector<Point2d> waypoints;
    for (int r = 0; r < heat.grid.height_cells; ++r) {
      const double y = heat.grid.CellCenter({0, r}).y();
      const double x0 = heat.grid.CellCenter({0, r}).x(), x1 = heat.grid.CellCenter({heat.grid.width_cells - 1, r}).x();
      waypoints.emplace_back(r % 2 == 0 ? x0 : x1, y);
      waypoints.emplace_back(r % 2 == 0 ? x1 : x0, y);
    }
    std::vector<double> cumulative = {0.0};
    for (std::size_t i = 1; i < waypoints.size(); ++i) cumulative.push_back(cumulative.back() + DistanceM(waypoints[i - 1], waypoints[i]));
    const double speed = params.moving_speed_mps, t0 = t;
    const PoseAtTime drive = [&](double time_s) {
      const double s = std::clamp((time_s - t0) * speed, 0.0, cumulative.back());
      const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), s);
      const std::size_t i = std::min<std::size_t>(std::max<std::ptrdiff_t>(1, it - cumulative.begin()), waypoints.size() - 1);
      const double segment = cumulative[i] - cumulative[i - 1];
      const double u = segment > 0 ? (s - cumulative[i - 1]) / segment : 0.0;
      const Point2d direction = waypoints[i] - waypoints[i - 1];
      return Pose2d{waypoints[i - 1] + u * direction, std::atan2(direction.y(), direction.x())};
    };
    const std::vector<Scan> moving = heat_scanner.ScanAlong(t0, t0 + cumulative.back() / speed, drive, 0, &truth);
    std::vector<double> sum(heat.grid.size(), 0.0);
    std::vector<int> count(heat.grid.size(), 0);
    for (const Scan& scan : moving) {
      const Reading* reading = scan.Find(ap, heat.band);
      const auto cell = heat.grid.CellAt(scan.pose_in_map.position_m);
      if (!reading || !reading->rssi_dbm || !cell) continue;
      sum[heat.grid.Offset(*cell)] += *reading->rssi_dbm;
      ++count[heat.grid.Offset(*cell)];
    }
    heat.moving.assign(heat.grid.size(), kNan);
    for (std::size_t i = 0; i < sum.size(); ++i) {
      if (count[i] > 0) heat.moving[i] = sum[i] / count[i];
    }
    heat.sojourn_vs_moving_r = PearsonR(heat.sojourn_9s, heat.moving);
    double abs_sum = 0;
    int pairs = 0;
    for (std::size_t i = 0; i < heat.grid.size(); ++i) {
      if (std::isfinite(heat.sojourn_9s[i]) && std::isfinite(heat.moving[i])) {
        abs_sum += std::abs(heat.sojourn_9s[i] - heat.moving[i]);
        ++pairs;
      }
    }
    heat.sojourn_vs_moving_mean_abs_db = pairs ? abs_sum / pairs : kNan;
    losses.Add(truth, params);
  }

  results.readings = losses.readings;
  results.loss_ratio_strong_24 = losses.strong[0] ? static_cast<double>(losses.single_lost[0]) / losses.strong[0] : kNan;
  results.loss_ratio_strong_5 = losses.strong[1] ? static_cast<double>(losses.single_lost[1]) / losses.strong[1] : kNan;
  results.both_lost_weak_share = losses.both_lost ? static_cast<double>(losses.both_lost_weak) / losses.both_lost : kNan;
  return results;
}

}  // namespace auf::robot
