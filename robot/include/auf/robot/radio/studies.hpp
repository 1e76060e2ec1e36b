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

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/types/floor_plan.hpp"
#include "auf/core/types/grid_layers.hpp"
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

struct FixedLocationResult {
  std::string name;
  Point2d position_m = Point2d::Zero();
  std::vector<double> loss_ratio_24, loss_ratio_5;  ///< Per AP: lost scans / scans.
  std::vector<double> mean_dbm_24, mean_dbm_5;      ///< Per AP: mean of received readings (NaN if none).
};

struct CorridorTraceResult {
  std::string ap_name;
  std::vector<double> distance_m;       ///< Along the path, 0 = far end.
  std::vector<double> rssi_24, rssi_5;  ///< Day 0 mean of received readings per point (NaN if none).
  std::vector<double> rssi_24_later, rssi_5_later;  ///< The same `shift_days` later.
  double correlation = 0.0;             ///< Pearson r of the day-0 traces where both are heard.
  double day_shift_db_24 = 0.0, day_shift_db_5 = 0.0;  ///< Mean later - day 0 per band.
  double day_shift_residual_db = 0.0;   ///< Std of the differences after removing those shifts.
};

struct BandDifferenceResult {
  std::string ap_name;
  std::vector<double> differences_db;  ///< RSSI_2.4 - RSSI_5 where both were heard.
  double mean_db = 0.0, sd_db = 0.0;
  double fit_r2 = 0.0;                 ///< R^2 of the histogram density against the normal fit.
};

struct HeatmapResult {
  std::string ap_name;
  Band band = Band::k2G4;
  GridGeometry grid;                   ///< Over the surveyed area.
  std::vector<double> sojourn_9s, sojourn_3s, moving;  ///< Mean per cell, NaN = nothing received.
  double sojourn_vs_moving_r = 0.0;    ///< Correlation of 9 s sojourn and moving cell means.
  double sojourn_vs_moving_mean_abs_db = 0.0;
};

struct RadioStudyResults {
  std::string floor, heatmap_floor;
  std::vector<std::string> ap_names;
  std::vector<FixedLocationResult> fixed;   ///< (a), two locations.
  CorridorTraceResult corridor;             ///< (b) and (d).
  std::vector<BandDifferenceResult> band_difference;  ///< (c), two APs.
  HeatmapResult heatmap;                    ///< (e).
  double loss_ratio_strong_24 = 0.0;        ///< Single-band loss share of strong readings.
  double loss_ratio_strong_5 = 0.0;
  double both_lost_weak_share = 0.0;        ///< Share of both-band losses that were weak.
  std::size_t readings = 0;                 ///< Readings behind the loss statistics.
};

/// Runs the five studies: (a)-(d) on `floor`, (e) on `heatmap_floor` (an open area, e.g. 6F).
/// \throws ConfigError on bad params; PlanningError if a floor has no corridor of the length.
RadioStudyResults RunRadioStudies(const Floor& floor, const Floor& heatmap_floor, const RadioParams& radio,
                                  const ScannerParams& scanner, const RadioStudyParams& params, Rng& rng);

nlohmann::json RadioStudiesToJson(const RadioStudyResults& results);
/// \throws InputError naming `label` on a malformed document.
RadioStudyResults RadioStudiesFromJson(const nlohmann::json& json, const std::string& label);

/// Pearson correlation over pairs where both are finite; NaN with fewer than 3 pairs.
double PearsonR(const std::vector<double>& a, const std::vector<double>& b);
/// R^2 of a density histogram (bins of 1 dB over the data range) against the normal density
/// with the samples' mean and standard deviation.
double NormalFitR2(const std::vector<double>& samples, double bin_width = 1.0);

}  // namespace auf::robot
