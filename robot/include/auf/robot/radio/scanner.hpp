#pragma once
/// \file
/// A phone's WiFi scanner in the radio world. A scan starts every scan_period_s and takes
/// 1-2.5 s sweeping the channels (2.4 GHz first, then 5 GHz), so on a moving robot each radio is
/// sampled at its own time and place along the trajectory; the scan is logged with the pose at
/// its completion, as a real robot logs it. Readings get fast fading and 1 dBm quantisation, are
/// lost below sensitivity or at random, sometimes disturbed in bursts (abnormal), and sometimes
/// reported from the previous scan's cache (stale), as real phones do. The ground truth of every
/// reading is recorded.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/types/reading_truth.hpp"
#include "auf/core/types/scan.hpp"
#include "auf/robot/radio/radio_world.hpp"

namespace auf::robot {

struct ScannerParams {
  double scan_period_s = 3.0;        ///< Time between scan starts; the paper scans about every 3 s.
  double scan_duration_min_s = 1.0;  ///< Channel sweep duration range; phones take 1-2.5 s.
  double scan_duration_max_s = 2.5;
  double stale_share = 0.05;         ///< Share of readings repeated from the previous scan (cache).
  double device_gain_db = 0.0;       ///< Receiver offset of this phone, dB.
  void Validate() const;
};

/// Pose of the receiver at a time (e.g. a time-parametrised robot trajectory).
using PoseAtTime = std::function<Pose2d(double t_s)>;

class Scanner {
 public:
  Scanner(const RadioWorld& world, const ScannerParams& params, Rng rng);

  /// One scan starting at `t_start_s` on survey `day`; appends the truth of each reading (with
  /// `scan_index`) to `truth` when not null.
  Scan TakeScan(double t_start_s, const PoseAtTime& pose_at, int day, int scan_index,
                std::vector<ReadingTruth>* truth);
  /// Scans every scan_period_s from t0_s while a scan can complete by t1_s.
  std::vector<Scan> ScanAlong(double t0_s, double t1_s, const PoseAtTime& pose_at, int day,
                              std::vector<ReadingTruth>* truth);
  /// Channel-sweep position of a radio in (0, 1): when in the scan it is sampled.
  static double SweepFraction(int ap, Band band);

 private:
  struct RadioState {
    bool started = false;       ///< The disturbance process has been initialised.
    bool in_burst = false;
    double next_transition_s = 0.0;
    double burst_offset_db = 0.0;
    std::optional<double> last_reported_dbm;
  };
  double AbnormalOffset(RadioState& state, double t_s);

  const RadioWorld& world_;
  ScannerParams params_;
  Rng rng_;
  std::vector<std::array<RadioState, 2>> state_;
};

}  // namespace auf::robot
