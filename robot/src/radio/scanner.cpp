#include "auf/robot/radio/scanner.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

void ScannerParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("ScannerParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(scan_period_s > 0, "scan_period_s", scan_period_s, "must be > 0");
  require(scan_duration_min_s > 0 && scan_duration_max_s >= scan_duration_min_s, "scan_duration_max_s",
          scan_duration_max_s, "must be >= scan_duration_min_s > 0");
  require(scan_duration_max_s <= scan_period_s, "scan_duration_max_s", scan_duration_max_s, "must be <= scan_period_s");
  require(stale_share >= 0 && stale_share < 1, "stale_share", stale_share, "must be in [0, 1)");
}

Scanner::Scanner(const RadioWorld& world, const ScannerParams& params, Rng rng)
    : world_(world), params_(params), rng_(rng), state_(world.aps().size()) {
  params_.Validate();
}

double Scanner::SweepFraction(int ap, Band band) {
  // Three 2.4 GHz channels (1, 6, 11) then eight 5 GHz channels (36-48, 149-161), one dwell each.
  const int slot = band == Band::k2G4 ? ap % 3 : 3 + ap % 8;
  return (slot + 0.5) / 11.0;
}

double Scanner::AbnormalOffset(RadioState& state, double t_s) {
  // An alternating renewal process per radio in continuous time: normal spells with exponential
  // durations, then bursts with exponential durations of mean abnormal_burst_mean_s; the normal
  // mean is chosen so that bursts cover abnormal_share of the time. Sampling it at any times gives
  // that share of disturbed readings.
  const RadioParams& p = world_.params();
  if (p.abnormal_share <= 0.0) return 0.0;
  const double burst_mean = p.abnormal_burst_mean_s;
  const double normal_mean = burst_mean * (1.0 - p.abnormal_share) / p.abnormal_share;
  auto exponential = [this](double mean) { return -std::log(1.0 - rng_.Uniform01()) * mean; };
  auto start_burst = [&](double at_s) {
    state.in_burst = true;
    state.next_transition_s = at_s + exponential(burst_mean);
    const double magnitude = rng_.Uniform(p.abnormal_min_db, p.abnormal_max_db);
    state.burst_offset_db = rng_.Bernoulli(p.abnormal_negative_share) ? -magnitude : magnitude;
  };
  if (!state.started) {
    // Start in the stationary state.
    state.started = true;
    if (rng_.Bernoulli(p.abnormal_share)) {
      start_burst(t_s);
    } else {
      state.in_burst = false;
      state.next_transition_s = t_s + exponential(normal_mean);
    }
  }
  while (state.next_transition_s <= t_s) {
    if (state.in_burst) {
      state.in_burst = false;
      state.next_transition_s += exponential(normal_mean);
    } else {
      start_burst(state.next_transition_s);
    }
  }
  return state.in_burst ? state.burst_offset_db : 0.0;
}

Scan Scanner::TakeScan(double t_start_s, const PoseAtTime& pose_at, int day, int scan_index,
                       std::vector<ReadingTruth>* truth) {
  const double duration = rng_.Uniform(params_.scan_duration_min_s, params_.scan_duration_max_s);
  Scan scan;
  scan.t_s = t_start_s + duration;
  scan.pose_in_map = pose_at(scan.t_s);
  const RadioParams& p = world_.params();
  for (std::size_t ap = 0; ap < world_.aps().size(); ++ap) {
    for (Band band : kBands) {
      if (!world_.aps()[ap].HasBand(band)) continue;
      const int a = static_cast<int>(ap);
      const double t = t_start_s + duration * SweepFraction(a, band);
      const Point2d where = pose_at(t).position_m;
      const BandRadioParams& bp = p.band[static_cast<std::size_t>(BandIndex(band))];
      RadioState& state = state_[ap][static_cast<std::size_t>(BandIndex(band))];
      ReadingTruth rt;
      rt.scan = scan_index;
      rt.ap = a;
      rt.band = band;
      rt.position_m = where;
      rt.clean_dbm = world_.MeanRssiDbm(a, band, where, day) + params_.device_gain_db;
      rt.measured_dbm = std::round(rt.clean_dbm + rng_.Normal(0.0, p.fast_fading_sigma_db));
      rt.abnormal_offset_db = AbnormalOffset(state, t);
      const double value = std::clamp(rt.measured_dbm + std::round(rt.abnormal_offset_db), kMinRssiDbm, kMaxRssiDbm);
      // Detection: logistic in the received level around sensitivity, then a random miss.
      const double detect = 1.0 / (1.0 + std::exp(-(value - bp.sensitivity_dbm - 2.0 * bp.detection_width_db) / bp.detection_width_db));
      std::optional<double> reported;
      if (value < bp.sensitivity_dbm || !rng_.Bernoulli(detect)) {
        rt.loss = LossCause::kBelowSensitivity;
      } else if (rng_.Bernoulli(bp.random_loss_probability)) {
        rt.loss = LossCause::kRandomDrop;
      } else if (state.last_reported_dbm && rng_.Bernoulli(params_.stale_share)) {
        reported = state.last_reported_dbm;
        rt.stale = true;
      } else {
        reported = value;
      }
      state.last_reported_dbm = reported;
      scan.readings.push_back(Reading{a, band, reported});
      if (truth) truth->push_back(rt);
    }
  }
  return scan;
}

std::vector<Scan> Scanner::ScanAlong(double t0_s, double t1_s, const PoseAtTime& pose_at, int day,
                                     std::vector<ReadingTruth>* truth) {
  std::vector<Scan> scans;
  for (double t = t0_s; t + params_.scan_duration_max_s <= t1_s + 1e-9; t += params_.scan_period_s) {
    scans.push_back(TakeScan(t, pose_at, day, static_cast<int>(scans.size()), truth));
  }
  return scans;
}

}  // namespace auf::robot
