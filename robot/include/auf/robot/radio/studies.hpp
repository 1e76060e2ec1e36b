#pragma once
/// \file
/// The AuF paper's radio studies, run in the simulated world:
///  (a) two fixed locations observed for 2 h: loss ratio and mean RSSI per AP and band (Fig. 4);
///  (b) 66 points along a 65 m straight corridor, 10 s each, towards an AP at its end: both
///      band traces, their correlation and the band difference along the path (Fig. 5);
///  (c) the 2.4 - 5 GHz difference of two APs over a floor survey with a Gaussian fit (Fig. 6);
///  (d) the corridor path again three days later (Fig. 8);
///  (e) one AP surveyed with 9 s sojourn, 3 s sojourn and on the move over an open area (Fig. 3).
/// The statistics are computed from the simulated scans exactly as from real ones; nothing here
/// sets a result.

#include <string>
#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/statistics.hpp"
#include "auf/core/types/floor_plan.hpp"
#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/radio_study.hpp"
#include "auf/robot/radio/radio_world.hpp"
#include "auf/robot/radio/scanner.hpp"

namespace auf::robot {

struct RadioStudyParams {
  double fixed_duration_s = 7200.0;  ///< (a) observation time per location; paper 2 h.
  double corridor_length_m = 65.0;   ///< (b) path length; paper 65 m.
  int corridor_points = 66;          ///< (b) points along it; paper 66.
  double point_sojourn_s = 10.0;     ///< (b, d) time at each point; paper 10 s.
  int shift_days = 3;                ///< (d) days between the two corridor surveys; paper 3.
  double floor_survey_step_m = 2.0;  ///< (c) grid of the floor survey (one 3 s scan per point).
  double heatmap_step_m = 1.6;       ///< (e) grid of the heatmaps.
  double moving_speed_mps = 0.5;     ///< (e) survey speed without sojourn; paper 0.5 m/s.
  double strong_threshold_dbm = -70.0;  ///< Readings above this true level count as strong.
  double weak_threshold_dbm = -85.0;    ///< Both-band losses below this true level count as weak.
  void Validate() const;
};

/// Runs the five studies: (a)-(d) on `floor`, (e) on `heatmap_floor` (an open area, e.g. 6F).
/// \throws ConfigError on bad params; PlanningError if a floor has no corridor of the length.
RadioStudyResults RunRadioStudies(const Floor& floor, const Floor& heatmap_floor, const RadioParams& radio,
                                  const ScannerParams& scanner, const RadioStudyParams& params, Rng& rng);

}  // namespace auf::robot
