#include "auf/core/io/radio_study_json.hpp"

#include <cmath>
#include <limits>

#include "auf/core/error.hpp"

namespace auf {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::vector<double> ToVector(const nlohmann::json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(x.is_null() ? kNan : x.get<double>());
  return v;
}

nlohmann::json FromVector(const std::vector<double>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (double x : v) {
    if (std::isfinite(x)) {
      j.push_back(x);
    } else {
      j.push_back(nullptr);
    }
  }
  return j;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
double Number(const nlohmann::json& j) { return j.is_null() ? kNan : j.get<double>(); }

nlohmann::json StatisticsToJson(const SurveyRadioStatistics& s) {
  return {{"scans", s.scans}, {"dual_band_aps", s.dual_band_aps}, {"pairs", s.pairs},
          {"pooled_r", Number(s.pooled_r)}, {"median_ap_r", Number(s.median_ap_r)},
          {"p_24_lost_given_5", Number(s.p_24_lost_given_5)}, {"p_5_lost_given_24", Number(s.p_5_lost_given_24)},
          {"mean_difference_db", Number(s.mean_difference_db)}, {"sd_difference_db", Number(s.sd_difference_db)},
          {"fit_ap", s.fit_ap}, {"fit_r2", Number(s.fit_r2)}};
}

SurveyRadioStatistics StatisticsFromJson(const nlohmann::json& j) {
  SurveyRadioStatistics s;
  s.scans = j.at("scans").get<std::size_t>();
  s.dual_band_aps = j.at("dual_band_aps").get<std::size_t>();
  s.pairs = j.at("pairs").get<std::size_t>();
  s.pooled_r = Number(j.at("pooled_r"));
  s.median_ap_r = Number(j.at("median_ap_r"));
  s.p_24_lost_given_5 = Number(j.at("p_24_lost_given_5"));
  s.p_5_lost_given_24 = Number(j.at("p_5_lost_given_24"));
  s.mean_difference_db = Number(j.at("mean_difference_db"));
  s.sd_difference_db = Number(j.at("sd_difference_db"));
  s.fit_ap = j.at("fit_ap").get<std::string>();
  s.fit_r2 = Number(j.at("fit_r2"));
  return s;
}

}  // namespace

nlohmann::json RadioStudiesToJson(const RadioStudyResults& r) {
  nlohmann::json fixed = nlohmann::json::array();
  for (const FixedLocationResult& f : r.fixed) {
    fixed.push_back({{"name", f.name}, {"x_m", f.position_m.x()}, {"y_m", f.position_m.y()},
                     {"loss_ratio_24", FromVector(f.loss_ratio_24)}, {"loss_ratio_5", FromVector(f.loss_ratio_5)},
                     {"mean_dbm_24", FromVector(f.mean_dbm_24)}, {"mean_dbm_5", FromVector(f.mean_dbm_5)}});
  }
  nlohmann::json fits = nlohmann::json::array();
  for (const BandDifferenceResult& f : r.band_difference) {
    fits.push_back({{"ap", f.ap_name}, {"differences_db", FromVector(f.differences_db)}, {"mean_db", f.mean_db},
                    {"sd_db", f.sd_db}, {"fit_r2", std::isfinite(f.fit_r2) ? nlohmann::json(f.fit_r2) : nlohmann::json()}});
  }
  const CorridorTraceResult& c = r.corridor;
  const HeatmapResult& h = r.heatmap;
  return {{"floor", r.floor},
          {"heatmap_floor", r.heatmap_floor},
          {"aps", r.ap_names},
          {"fixed", fixed},
          {"corridor", {{"ap", c.ap_name}, {"distance_m", FromVector(c.distance_m)}, {"rssi_24", FromVector(c.rssi_24)},
                        {"rssi_5", FromVector(c.rssi_5)}, {"rssi_24_later", FromVector(c.rssi_24_later)},
                        {"rssi_5_later", FromVector(c.rssi_5_later)}, {"later_day", c.later_day}, {"correlation", c.correlation},
                        {"day_shift_db_24", c.day_shift_db_24}, {"day_shift_db_5", c.day_shift_db_5},
                        {"day_shift_residual_db", c.day_shift_residual_db}}},
          {"band_difference", fits},
          {"heatmap", {{"ap", h.ap_name}, {"band", std::string(BandName(h.band))},
                       {"grid", {{"width_cells", h.grid.width_cells}, {"height_cells", h.grid.height_cells},
                                 {"resolution_m", h.grid.resolution_m}, {"origin_x_m", h.grid.origin_m.x()},
                                 {"origin_y_m", h.grid.origin_m.y()}}},
                       {"sojourn_9s", FromVector(h.sojourn_9s)}, {"sojourn_3s", FromVector(h.sojourn_3s)},
                       {"moving", FromVector(h.moving)}, {"sojourn_vs_moving_r", h.sojourn_vs_moving_r},
                       {"sojourn_vs_moving_mean_abs_db", h.sojourn_vs_moving_mean_abs_db}}},
          {"floor_survey", StatisticsToJson(r.floor_survey)},
          {"real", [&] {
             nlohmann::json real = nlohmann::json::array();
             for (const auto& [label, stats] : r.real) real.push_back({{"label", label}, {"statistics", StatisticsToJson(stats)}});
             return real;
           }()},
          {"loss_ratio_strong_24", r.loss_ratio_strong_24},
          {"loss_ratio_strong_5", r.loss_ratio_strong_5},
          {"both_lost_weak_share", r.both_lost_weak_share},
          {"readings", r.readings}};
}

RadioStudyResults RadioStudiesFromJson(const nlohmann::json& j, const std::string& label) {
  try {
    RadioStudyResults r;
    r.floor = j.at("floor").get<std::string>();
    r.heatmap_floor = j.at("heatmap_floor").get<std::string>();
    r.ap_names = j.at("aps").get<std::vector<std::string>>();
    for (const auto& f : j.at("fixed")) {
      FixedLocationResult fixed;
      fixed.name = f.at("name").get<std::string>();
      fixed.position_m = Point2d(f.at("x_m").get<double>(), f.at("y_m").get<double>());
      fixed.loss_ratio_24 = ToVector(f.at("loss_ratio_24"));
      fixed.loss_ratio_5 = ToVector(f.at("loss_ratio_5"));
      fixed.mean_dbm_24 = ToVector(f.at("mean_dbm_24"));
      fixed.mean_dbm_5 = ToVector(f.at("mean_dbm_5"));
      r.fixed.push_back(std::move(fixed));
    }
    const auto& c = j.at("corridor");
    r.corridor.ap_name = c.at("ap").get<std::string>();
    r.corridor.distance_m = ToVector(c.at("distance_m"));
    r.corridor.rssi_24 = ToVector(c.at("rssi_24"));
    r.corridor.rssi_5 = ToVector(c.at("rssi_5"));
    r.corridor.rssi_24_later = ToVector(c.at("rssi_24_later"));
    r.corridor.rssi_5_later = ToVector(c.at("rssi_5_later"));
    r.corridor.later_day = c.at("later_day").get<int>();
    r.corridor.correlation = c.at("correlation").get<double>();
    r.corridor.day_shift_db_24 = c.at("day_shift_db_24").get<double>();
    r.corridor.day_shift_db_5 = c.at("day_shift_db_5").get<double>();
    r.corridor.day_shift_residual_db = c.at("day_shift_residual_db").get<double>();
    for (const auto& f : j.at("band_difference")) {
      BandDifferenceResult fit;
      fit.ap_name = f.at("ap").get<std::string>();
      fit.differences_db = ToVector(f.at("differences_db"));
      fit.mean_db = f.at("mean_db").get<double>();
      fit.sd_db = f.at("sd_db").get<double>();
      fit.fit_r2 = f.at("fit_r2").is_null() ? kNan : f.at("fit_r2").get<double>();
      r.band_difference.push_back(std::move(fit));
    }
    const auto& h = j.at("heatmap");
    r.heatmap.ap_name = h.at("ap").get<std::string>();
    r.heatmap.band = ParseBand(h.at("band").get<std::string>()).value_or(Band::k2G4);
    const auto& g = h.at("grid");
    r.heatmap.grid = GridGeometry{g.at("width_cells").get<int>(), g.at("height_cells").get<int>(), g.at("resolution_m").get<double>(),
                                  Point2d(g.at("origin_x_m").get<double>(), g.at("origin_y_m").get<double>())};
    r.heatmap.sojourn_9s = ToVector(h.at("sojourn_9s"));
    r.heatmap.sojourn_3s = ToVector(h.at("sojourn_3s"));
    r.heatmap.moving = ToVector(h.at("moving"));
    r.heatmap.sojourn_vs_moving_r = h.at("sojourn_vs_moving_r").get<double>();
    r.heatmap.sojourn_vs_moving_mean_abs_db = h.at("sojourn_vs_moving_mean_abs_db").get<double>();
    r.floor_survey = StatisticsFromJson(j.at("floor_survey"));
    for (const auto& entry : j.at("real")) {
      r.real.emplace_back(entry.at("label").get<std::string>(), StatisticsFromJson(entry.at("statistics")));
    }
    r.loss_ratio_strong_24 = j.at("loss_ratio_strong_24").get<double>();
    r.loss_ratio_strong_5 = j.at("loss_ratio_strong_5").get<double>();
    r.both_lost_weak_share = j.at("both_lost_weak_share").get<double>();
    r.readings = j.at("readings").get<std::size_t>();
    if (r.heatmap.sojourn_9s.size() != r.heatmap.grid.size()) throw InputError(label, 0, "heatmap", "grid and values disagree");
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(label, 0, "", std::string("malformed radio study: ") + e.what());
  }
}

}  // namespace auf
