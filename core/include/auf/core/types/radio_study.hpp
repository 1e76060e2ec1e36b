#pragma once
/// \file
/// Results of the paper's radio studies (robot/radio/studies.hpp runs them; reports draw them).
/// Series are per point or per AP; NaN marks a value that could not be measured (nothing heard).

#include <string>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/grid_layers.hpp"

namespace auf {

/// Radio statistics of a survey, computed the same way for simulated and real scans.
struct SurveyRadioStatistics {
  std::size_t scans = 0;
  std::size_t dual_band_aps = 0;
  std::size_t pairs = 0;                 ///< (scan, AP) where both bands were heard.
  double pooled_r = 0.0;                 ///< Correlation of RSSI_2.4 and RSSI_5 over those pairs.
  double median_ap_r = 0.0;              ///< Median of the per-AP correlations (APs with >= 10 pairs).
  double p_24_lost_given_5 = 0.0;        ///< P(2.4 GHz lost | 5 GHz heard).
  double p_5_lost_given_24 = 0.0;        ///< P(5 GHz lost | 2.4 GHz heard).
  double mean_difference_db = 0.0;       ///< Mean of RSSI_2.4 - RSSI_5 over the pairs.
  double sd_difference_db = 0.0;
  std::string fit_ap;                    ///< The AP with the most pairs ...
  double fit_r2 = 0.0;                   ///< ... and the R^2 of its band-difference normal fit (2 dB bins).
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
  std::vector<double> rssi_24, rssi_5;  ///< Day 0 sojourn value per point: mean of the received readings within 6 dB of their median (NaN if none).
  int later_day = 3;                    ///< Survey day of the second pass.
  std::vector<double> rssi_24_later, rssi_5_later;  ///< The second pass, on later_day.
  double correlation = 0.0;             ///< Pearson r of the day-0 traces where both are heard.
  double day_shift_db_24 = 0.0, day_shift_db_5 = 0.0;  ///< Median of later - day 0 per band.
  /// Spread of the differences after removing those shifts: 1.4826 * MAD (the standard deviation
  /// for Gaussian noise, not dominated by disturbance bursts).
  double day_shift_residual_db = 0.0;
};

struct BandDifferenceResult {
  std::string ap_name;
  std::vector<double> differences_db;  ///< RSSI_2.4 - RSSI_5 where both were heard.
  double mean_db = 0.0, sd_db = 0.0;
  double fit_r2 = 0.0;                 ///< R^2 of the 2 dB histogram density against the normal fit.
};

struct HeatmapResult {
  std::string ap_name;
  Band band = Band::k2G4;
  GridGeometry grid;                   ///< Over the surveyed area.
  std::vector<double> sojourn_9s, sojourn_3s, moving;  ///< Sojourn value / moving mean per cell, NaN = nothing received.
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
  SurveyRadioStatistics floor_survey;      ///< (c)'s survey, by the same rules as real surveys.
  /// Imported real surveys analysed the same way: (label, statistics).
  std::vector<std::pair<std::string, SurveyRadioStatistics>> real;
  double loss_ratio_strong_24 = 0.0;        ///< Single-band loss share of strong readings.
  double loss_ratio_strong_5 = 0.0;
  double both_lost_weak_share = 0.0;        ///< Share of both-band losses that were weak.
  std::size_t readings = 0;                 ///< Readings behind the loss statistics.
};

}  // namespace auf
