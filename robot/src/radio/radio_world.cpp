#include "auf/robot/radio/radio_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

namespace {

void Require(bool ok, const std::string& field, double value, const char* rule) {
  if (!ok) throw ConfigError("RadioParams." + field + " = " + std::to_string(value) + ": " + rule);
}

// Proper intersection of segments p->q and a->b (touching endpoints count once, at the start).
bool Crosses(const Point2d& p, const Point2d& q, const Point2d& a, const Point2d& b) {
  const auto cross = [](const Point2d& u, const Point2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const Point2d r = q - p, s = b - a;
  const double denominator = cross(r, s);
  if (std::abs(denominator) < 1e-12) return false;  // parallel: a ray along a wall crosses nothing
  const double t = cross(a - p, s) / denominator;
  const double u = cross(a - p, r) / denominator;
  return t > 0.0 && t <= 1.0 && u >= 0.0 && u < 1.0;
}

}  // namespace

void RadioParams::Validate() const {
  for (int b = 0; b < 2; ++b) {
    const std::string prefix = std::string("band[") + (b == 0 ? "2.4" : "5") + "].";
    const BandRadioParams& p = band[static_cast<std::size_t>(b)];
    Require(p.frequency_ghz > 2.0 && p.frequency_ghz < 6.0, prefix + "frequency_ghz", p.frequency_ghz, "must be in (2, 6)");
    Require(p.tx_power_dbm >= 0 && p.tx_power_dbm <= 30, prefix + "tx_power_dbm", p.tx_power_dbm, "must be in [0, 30]");
    for (double w : p.wall_loss_db) Require(w >= 0 && w <= 40, prefix + "wall_loss_db", w, "must be in [0, 40]");
    Require(p.sensitivity_dbm <= -60 && p.sensitivity_dbm >= -110, prefix + "sensitivity_dbm", p.sensitivity_dbm, "must be in [-110, -60]");
    Require(p.detection_width_db > 0, prefix + "detection_width_db", p.detection_width_db, "must be > 0");
    Require(p.random_loss_probability >= 0 && p.random_loss_probability < 1, prefix + "random_loss_probability",
            p.random_loss_probability, "must be in [0, 1)");
  }
  Require(shadowing_sigma_db >= 0 && shadowing_sigma_db <= 12, "shadowing_sigma_db", shadowing_sigma_db, "must be in [0, 12]");
  Require(shadowing_decorrelation_m > 0, "shadowing_decorrelation_m", shadowing_decorrelation_m, "must be > 0");
  Require(band_shadowing_correlation >= 0 && band_shadowing_correlation <= 1, "band_shadowing_correlation",
          band_shadowing_correlation, "must be in [0, 1]");
  Require(shadowing_terms >= 16, "shadowing_terms", shadowing_terms, "must be >= 16");
  Require(multipath_sigma_db >= 0 && multipath_sigma_db <= 10, "multipath_sigma_db", multipath_sigma_db, "must be in [0, 10]");
  Require(multipath_decorrelation_m > 0, "multipath_decorrelation_m", multipath_decorrelation_m, "must be > 0");
  Require(fast_fading_sigma_db >= 0 && fast_fading_sigma_db <= 10, "fast_fading_sigma_db", fast_fading_sigma_db, "must be in [0, 10]");
  Require(abnormal_share >= 0 && abnormal_share < 0.5, "abnormal_share", abnormal_share, "must be in [0, 0.5)");
  Require(abnormal_burst_mean_s > 0, "abnormal_burst_mean_s", abnormal_burst_mean_s, "must be > 0");
  Require(abnormal_min_db >= 0 && abnormal_max_db >= abnormal_min_db, "abnormal_max_db", abnormal_max_db, "must be >= abnormal_min_db >= 0");
  Require(ap_event_probability >= 0 && ap_event_probability <= 1, "ap_event_probability", ap_event_probability, "must be in [0, 1]");
  Require(ap_event_epochs >= 0 && ap_event_epochs <= 1000, "ap_event_epochs", ap_event_epochs, "must be in [0, 1000]");
  Require(day_shift_min_db >= 0 && day_shift_max_db >= day_shift_min_db, "day_shift_max_db", day_shift_max_db, "must be >= day_shift_min_db >= 0");
}

CorrelatedField::CorrelatedField(double decorrelation_m, int terms, Rng& rng)
    : scale_(std::sqrt(2.0 / terms)) {
  // The exponential covariance exp(-r/l) in 2-D has a Cauchy-type spectral density; its samples
  // are Gaussian vectors divided by |N(0,1)| and by l.
  frequencies_.reserve(static_cast<std::size_t>(terms));
  phases_.reserve(static_cast<std::size_t>(terms));
  for (int i = 0; i < terms; ++i) {
    const Point2d g(rng.Normal(), rng.Normal());
    double u = std::abs(rng.Normal());
    while (u < 1e-6) u = std::abs(rng.Normal());
    frequencies_.push_back(g / (u * decorrelation_m));
    phases_.push_back(rng.Uniform(0.0, 2.0 * M_PI));
  }
}

double CorrelatedField::operator()(const Point2d& p) const {
  double sum = 0.0;
  for (std::size_t i = 0; i < frequencies_.size(); ++i) sum += std::cos(frequencies_[i].dot(p) + phases_[i]);
  return scale_ * sum;
}

RadioWorld::RadioWorld(const FloorPlan& plan, const ApTable& aps, const RadioParams& params, Rng& rng)
    : plan_(plan), aps_(aps), params_(params), day_seed_(rng.Fork("days").NextU64()) {
  params_.Validate();
  for (std::size_t i = 0; i < aps_.size(); ++i) {
    if (!aps_[i].position_m) throw ConfigError("radio world: access point '" + aps_[i].name + "' has no position");
    Rng ap_rng = rng.Fork("shadowing/" + aps_[i].name);
    CorrelatedField common(params_.shadowing_decorrelation_m, params_.shadowing_terms, ap_rng);
    CorrelatedField band_only(params_.shadowing_decorrelation_m, params_.shadowing_terms, ap_rng);
    std::array<CorrelatedField, 2> multipath = {
        CorrelatedField(params_.multipath_decorrelation_m, params_.shadowing_terms, ap_rng),
        CorrelatedField(params_.multipath_decorrelation_m, params_.shadowing_terms, ap_rng)};
    fields_.push_back({std::move(common), std::move(band_only), std::move(multipath)});
  }
  if (params_.ap_event_probability > 0.0) {
    Rng event_rng = rng.Fork("ap-events");
    for (int epoch = 1; epoch <= params_.ap_event_epochs; ++epoch) {
      for (std::size_t i = 0; i < aps_.size(); ++i) {
        if (!event_rng.Bernoulli(params_.ap_event_probability)) continue;
        ApEvent event;
        event.ap = static_cast<int>(i);
        event.from_day = 3 * epoch;
        const auto kind = event_rng.UniformInt(0, 2);
        if (kind == 0) {
          event.kind = ApEvent::Kind::kSwitchedOff;
        } else if (kind == 1) {
          event.kind = ApEvent::Kind::kMoved;
          const double angle = event_rng.Uniform(0.0, 2.0 * M_PI), distance = event_rng.Uniform(3.0, 8.0);
          event.new_position_m = PositionOn(event.ap, event.from_day) + distance * Point2d(std::cos(angle), std::sin(angle));
        } else {
          event.kind = ApEvent::Kind::kPowerChange;
          const double magnitude = event_rng.Uniform(2.0, 6.0);
          event.power_change_db = event_rng.Bernoulli(0.5) ? magnitude : -magnitude;
        }
        AddEvents({event});
      }
    }
  }
}

void RadioWorld::AddEvents(const std::vector<ApEvent>& events) {
  for (const ApEvent& e : events) {
    if (e.ap < 0 || static_cast<std::size_t>(e.ap) >= aps_.size()) {
      throw ConfigError("AP event: ap = " + std::to_string(e.ap) + ": no such access point (" +
                        std::to_string(aps_.size()) + " on the floor)");
    }
    if (e.from_day < 0) throw ConfigError("AP event: from_day = " + std::to_string(e.from_day) + ": must be >= 0");
    if (!std::isfinite(e.power_change_db) || !e.new_position_m.allFinite()) {
      throw ConfigError("AP event of '" + aps_[static_cast<std::size_t>(e.ap)].name + "': values must be finite");
    }
    events_.push_back(e);
  }
  std::stable_sort(events_.begin(), events_.end(), [](const ApEvent& a, const ApEvent& b) { return a.from_day < b.from_day; });
}

Point2d RadioWorld::PositionOn(int ap, int day) const {
  Point2d position = *aps_[static_cast<std::size_t>(ap)].position_m;
  for (const ApEvent& e : events_) {
    if (e.ap == ap && e.from_day <= day && e.kind == ApEvent::Kind::kMoved) position = e.new_position_m;
  }
  return position;
}

int RadioWorld::WallsCrossed(int ap, const Point2d& point_m, int day) const {
  const Point2d from = PositionOn(ap, day);
  int crossings = 0;
  for (const WallSegment& wall : plan_.walls) crossings += Crosses(from, point_m, wall.a_m, wall.b_m) ? 1 : 0;
  return crossings;
}

double RadioWorld::WallLossDb(int ap, Band band, const Point2d& point_m, int day) const {
  const Point2d from = PositionOn(ap, day);
  const BandRadioParams& p = params_.band[static_cast<std::size_t>(BandIndex(band))];
  double loss = 0.0;
  for (const WallSegment& wall : plan_.walls) {
    if (Crosses(from, point_m, wall.a_m, wall.b_m)) loss += p.wall_loss_db[static_cast<std::size_t>(wall.material)];
  }
  return std::min(loss, params_.max_wall_loss_db);
}

const RadioWorld::DayState& RadioWorld::Day(int day) const {
  std::lock_guard<std::mutex> lock(day_mutex_);
  auto& slot = days_[day];
  if (slot) return *slot;
  auto state = std::make_unique<DayState>();
  const int epochs = day / 3;  // surveys three days apart; day 0 is the reference
  for (std::size_t i = 0; i < aps_.size(); ++i) {
    std::array<double, 2> shift = {0.0, 0.0};
    for (int e = 1; e <= epochs; ++e) {
      Rng step(day_seed_ ^ StableHash(aps_[i].name + "/epoch/" + std::to_string(e)));
      const double magnitude = step.Uniform(params_.day_shift_min_db, params_.day_shift_max_db);
      const double common = step.Bernoulli(0.5) ? magnitude : -magnitude;
      for (int b = 0; b < 2; ++b) shift[static_cast<std::size_t>(b)] += common + step.Normal(0.0, params_.day_band_shift_sigma_db);
    }
    state->shift_db.push_back(shift);
    Rng spatial(day_seed_ ^ StableHash(aps_[i].name + "/day/" + std::to_string(day)));
    state->spatial.push_back({CorrelatedField(params_.shadowing_decorrelation_m, 64, spatial),
                              CorrelatedField(params_.shadowing_decorrelation_m, 64, spatial)});
  }
  slot = std::move(state);
  return *slot;
}

double RadioWorld::DayShiftDb(int ap, Band band, int day) const {
  return Day(day).shift_db[static_cast<std::size_t>(ap)][static_cast<std::size_t>(BandIndex(band))];
}

double RadioWorld::MeanRssiDbm(int ap, Band band, const Point2d& point_m, int day) const {
  const AccessPoint& a = aps_[static_cast<std::size_t>(ap)];
  const BandRadioParams& p = params_.band[static_cast<std::size_t>(BandIndex(band))];
  double event_power_db = 0.0;
  for (const ApEvent& e : events_) {
    if (e.ap != ap || e.from_day > day) continue;
    if (e.kind == ApEvent::Kind::kSwitchedOff) return -std::numeric_limits<double>::infinity();
    if (e.kind == ApEvent::Kind::kPowerChange) event_power_db += e.power_change_db;
  }
  const Point2d position = PositionOn(ap, day);
  const double dh = a.height_m.value_or(params_.ap_height_m) - params_.receiver_height_m;
  const double d = std::max(0.5, std::hypot((point_m - position).norm(), dh));
  const double bp = params_.breakpoint_m;
  const double path_loss = 40.05 + 20.0 * std::log10(p.frequency_ghz / 2.4) + 20.0 * std::log10(std::min(d, bp)) +
                           (d > bp ? 35.0 * std::log10(d / bp) : 0.0);
  const ApFields& f = fields_[static_cast<std::size_t>(ap)];
  const double rho = params_.band_shadowing_correlation;
  const double shadow = band == Band::k2G4 ? f.common(point_m)
                                           : rho * f.common(point_m) + std::sqrt(1.0 - rho * rho) * f.band_only(point_m);
  double value = p.tx_power_dbm + event_power_db + p.ap_antenna_gain_dbi - path_loss - WallLossDb(ap, band, point_m, day) +
                 params_.shadowing_sigma_db * shadow +
                 params_.multipath_sigma_db * f.multipath[static_cast<std::size_t>(BandIndex(band))](point_m);
  if (day != 0) {
    const DayState& state = Day(day);
    value += state.shift_db[static_cast<std::size_t>(ap)][static_cast<std::size_t>(BandIndex(band))] +
             params_.day_spatial_sigma_db * state.spatial[static_cast<std::size_t>(ap)][static_cast<std::size_t>(BandIndex(band))](point_m);
  }
  return value;
}

}  // namespace auf::robot
