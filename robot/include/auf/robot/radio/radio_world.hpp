#pragma once
/// \file
/// The simulated WiFi world of one floor: dual-band APs on a floor plan. The mean signal of a
/// radio at a point follows the IEEE 802.11ax (TGax) enterprise path-loss model with a loss per
/// wall crossed, per material and band; shadowing is a spatially correlated Gaussian field per
/// AP (exponential correlation, correlated between the two bands of an AP); each survey day adds
/// a per-AP shift and a small spatial change. Everything derives from the seed.
///
/// TGax model D (IEEE 802.11-14/0980r16): PL(d) = 40.05 + 20 log10(fc / 2.4 GHz)
///   + 20 log10(min(d, 10 m)) + [d > 10 m] 35 log10(d / 10 m) + wall losses,
/// d the 3-D distance between the ceiling-mounted AP and the receiver.

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/types/access_point.hpp"
#include "auf/core/types/floor_plan.hpp"

namespace auf::robot {

/// Per-band radio constants.
struct BandRadioParams {
  double frequency_ghz = 2.437;        ///< Channel centre used in the path loss.
  double tx_power_dbm = 18.0;          ///< AP transmit power; typical enterprise APs 16-20 dBm.
  double ap_antenna_gain_dbi = 3.0;    ///< Ceiling omni antenna.
  /// Loss per wall crossed, dB, by material (concrete, drywall, glass); ITU-R P.2040 and TGax
  /// measurements: about 12/15 (concrete), 3/4 (drywall), 2/3 (glass) at 2.4/5 GHz.
  std::array<double, 3> wall_loss_db = {12.0, 3.0, 2.0};
  double sensitivity_dbm = -95.0;      ///< Weakest reported reading (phone chipsets: -95 / -92).
  double detection_width_db = 1.5;     ///< Logistic width of the detection probability near sensitivity.
  /// Probability that a reading above sensitivity is still missed (the scan dwelled too short on
  /// its channel, an obstruction, a busy channel). Higher on 2.4 GHz, as in the AuF robot data:
  /// P(2.4 lost | 5 heard) 0.23-0.27 over its five surveys (0.26 pooled), P(5 lost | 2.4 heard)
  /// 0.02-0.13. 0.25 on 2.4 GHz gives the simulated floor survey 0.26 (0.20 gave 0.21, below the
  /// data's range); on 5 GHz the floor-wide survey also loses readings below sensitivity where 2.4
  /// GHz still arrives, which the authors' two small sites hardly have.
  double random_loss_probability = 0.25;
};

struct RadioParams {
  /// Enterprise APs commonly run the 5 GHz radio about 3 dB hotter than the 2.4 GHz one (more
  /// EIRP is allowed there); with the higher path and wall losses 5 GHz still arrives 7-9 dB weaker
  /// on average over an office floor, as the AuF robot data shows (2.4 GHz 5-11 dB stronger).
  std::array<BandRadioParams, 2> band = {
      BandRadioParams{2.437, 17.0, 3.0, {12.0, 3.0, 2.0}, -95.0, 1.5, 0.25},
      BandRadioParams{5.25, 20.0, 3.0, {15.0, 4.0, 3.0}, -92.0, 1.5, 0.06}};
  double ap_height_m = 2.8;              ///< Used when an AP has no height.
  double receiver_height_m = 1.0;        ///< Phone on the robot / in a hand.
  double breakpoint_m = 10.0;            ///< TGax breakpoint distance.
  double max_wall_loss_db = 45.0;        ///< Cap on the summed wall loss (diffraction takes over).
  double shadowing_sigma_db = 5.0;       ///< Shadowing standard deviation; indoor 4-6 dB.
  double shadowing_decorrelation_m = 5.0;  ///< Exponential correlation distance; 4-6 m.
  double band_shadowing_correlation = 0.7;  ///< Correlation of the two bands' shadowing.
  int shadowing_terms = 256;             ///< Random Fourier features per field.
  /// Small-scale multipath: static in space, independent between the bands (their wavelengths
  /// differ), decorrelating within about a metre. It is what keeps the two bands of one AP from
  /// tracking each other exactly (the AuF data: r = 0.92, band-difference sd 7-9 dB).
  double multipath_sigma_db = 2.5;
  double multipath_decorrelation_m = 1.0;
  double fast_fading_sigma_db = 2.0;     ///< Per-reading fading; 2-3 dB.
  /// Abnormal disturbances (people, doors, multipath): bursts per AP radio covering about this
  /// share of the time, each lasting about burst_mean_s, shifting readings by 8-20 dB.
  double abnormal_share = 0.03;
  double abnormal_burst_mean_s = 6.0;
  double abnormal_min_db = 8.0, abnormal_max_db = 20.0;
  double abnormal_negative_share = 0.8;  ///< Most disturbances attenuate (bodies, doors).
  /// Day-to-day drift: each AP's shift between surveys (both bands alike, plus a band part),
  /// |shift| ~ U(1, 4) dB over three days; and a small independent spatial field per day.
  double day_shift_min_db = 1.0, day_shift_max_db = 4.0;
  double day_band_shift_sigma_db = 0.5;
  double day_spatial_sigma_db = 0.7;
  /// Random AP events drawn from the seed: probability per AP and three-day epoch that the AP
  /// is switched off, moved by 3-8 m or changes power by 2-6 dB (one of the three, equally
  /// likely). 0 = none (default); explicit events are given to RadioWorld::SetEvents.
  double ap_event_probability = 0.0;
  int ap_event_epochs = 20;             ///< Epochs for which random events are drawn (60 days).
  void Validate() const;  ///< Throws ConfigError naming the field.
};

/// A change to an AP from a survey day on, for maintenance scenarios.
struct ApEvent {
  enum class Kind { kSwitchedOff, kMoved, kPowerChange };
  int ap = 0;                 ///< Index into the floor's AP table.
  int from_day = 0;           ///< First survey day the change applies to.
  Kind kind = Kind::kSwitchedOff;
  Point2d new_position_m = Point2d::Zero();  ///< kMoved: where the AP is now.
  double power_change_db = 0.0;              ///< kPowerChange: added to both bands.
};

/// A spatially correlated zero-mean unit-variance Gaussian field with exponential covariance
/// exp(-r / decorrelation), approximated by random Fourier features (2-D Cauchy spectrum).
class CorrelatedField {
 public:
  CorrelatedField(double decorrelation_m, int terms, Rng& rng);
  double operator()(const Point2d& p) const;

 private:
  std::vector<Point2d> frequencies_;
  std::vector<double> phases_;
  double scale_;
};

class RadioWorld {
 public:
  /// \pre every AP has a position. \throws ConfigError on bad params or an AP without position.
  RadioWorld(const FloorPlan& plan, const ApTable& aps, const RadioParams& params, Rng& rng);

  /// Noise-free mean RSSI of a radio at a point on a survey day, dBm (no quantisation, no loss);
  /// -infinity while the AP is switched off.
  double MeanRssiDbm(int ap, Band band, const Point2d& point_m, int day = 0) const;
  /// Summed wall loss along the straight line from the AP (where it is on `day`) to the point, dB.
  double WallLossDb(int ap, Band band, const Point2d& point_m, int day = 0) const;
  /// Walls crossed by the straight line from the AP (where it is on `day`) to the point.
  int WallsCrossed(int ap, const Point2d& point_m, int day = 0) const;

  /// Adds explicit AP events (on top of random ones from the seed). \throws ConfigError for an
  /// unknown AP, a negative day or a non-finite value.
  void AddEvents(const std::vector<ApEvent>& events);
  /// Every event in force, explicit and random, ordered by day.
  const std::vector<ApEvent>& events() const { return events_; }
  /// Where the AP is on a day.
  Point2d PositionOn(int ap, int day) const;

  const ApTable& aps() const { return aps_; }
  const FloorPlan& plan() const { return plan_; }
  const RadioParams& params() const { return params_; }
  /// The day shift applied to a radio on a day (for evaluation), dB.
  double DayShiftDb(int ap, Band band, int day) const;

 private:
  struct ApFields {
    CorrelatedField common, band_only;
    std::array<CorrelatedField, 2> multipath;  ///< Per band.
  };
  /// Per AP and band: the day's shift and its small spatial field.
  struct DayState {
    std::vector<std::array<double, 2>> shift_db;
    std::vector<std::array<CorrelatedField, 2>> spatial;
  };
  const DayState& Day(int day) const;

  FloorPlan plan_;  ///< Owned: callers may pass a temporary.
  ApTable aps_;
  RadioParams params_;
  std::uint64_t day_seed_;
  std::vector<ApFields> fields_;
  std::vector<ApEvent> events_;
  mutable std::mutex day_mutex_;
  mutable std::map<int, std::unique_ptr<DayState>> days_;
};

}  // namespace auf::robot
