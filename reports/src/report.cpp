#include "auf/reports/report.hpp"

#include <cmath>
#include <iomanip>
#include <fstream>
#include <set>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/render/chart.hpp"
#include "auf/render/color.hpp"
#include "auf/render/map_view.hpp"
#include "auf/reports/html.hpp"
#include "report_parts.hpp"

namespace auf::reports {

namespace fs = std::filesystem;

namespace {

// ---- Sections and figure ids, in the paper's order ----------------------------------------

struct FigureInfo {
  const char* id;
  const char* section;
  const char* caption;  // what the figure shows and the paper figure it mirrors
  const char* stage;    // the stage that produces it, for the not-run notice
};

constexpr FigureInfo kFigures[] = {
    {"floor-plan", "initialization", "Ground-truth floor plan of the simulated building with the installed dual-band access points (numbered), at true metric scale.", "scenario"},
    {"map-raw", "initialization", "Gray-scale occupancy grid built by the robot's laser (paper Fig. 2a).", "map discovery"},
    {"map-inflated", "initialization", "Obstacles inflated by the robot's radius (paper Fig. 2b).", "map discovery and inflation"},
    {"free-space", "initialization", "Free-space image: each pixel the largest inscribed-circle radius covering it (paper Fig. 2c).", "segmentation"},
    {"regions-grouped", "initialization", "Zones of equal free-space value (paper Fig. 2d).", "segmentation"},
    {"regions-ripples", "initialization", "Zones after ripple removal (paper Fig. 2e).", "segmentation"},
    {"regions-final", "initialization", "Final regions after merging and removal of tiny zones (paper Fig. 2f).", "segmentation"},
    {"region-axes", "initialization", "Principal (PCA) axis of each region (paper Fig. 2g).", "survey planning"},
    {"survey-grid", "initialization", "The 0.8 m survey grid laid along each region's principal axis (paper Fig. 2h).", "survey planning"},
    {"survey-path", "survey", "The driven survey path over the map, with direction.", "survey execution"},
    {"heatmap-sojourn-9s", "survey", "RSSI heatmap of one AP from a survey with 9 s sojourn (paper Fig. 3a).", "the radio study"},
    {"heatmap-sojourn-3s", "survey", "RSSI heatmap of the same AP with 3 s sojourn (paper Fig. 3b).", "the radio study"},
    {"heatmap-moving", "survey", "RSSI heatmap of the same AP surveyed without sojourn at 0.5 m/s (paper Fig. 3c).", "the radio study"},
    {"sojourn-vs-moving", "survey", "Readings with sojourn against readings on the move (paper Fig. 3d).", "the radio study"},
    {"loss-ratio", "lost-signal", "Loss ratio per AP and band at two fixed locations over 2 h (paper Fig. 4a).", "the radio study"},
    {"mean-rssi-fixed", "lost-signal", "Mean RSSI per AP and band at the two fixed locations (paper Fig. 4b).", "the radio study"},
    {"band-traces", "lost-signal", "2.4 and 5 GHz RSSI along a 65 m corridor towards the AP (paper Fig. 5a).", "the radio study"},
    {"band-difference", "lost-signal", "Band difference RSSI(2.4) − RSSI(5) along the corridor (paper Fig. 5b).", "the radio study"},
    {"band-difference-fit", "lost-signal", "Gaussian fit of the band difference for two APs (paper Fig. 6).", "the radio study"},
    {"table-radio-statistics", "lost-signal", "Dual-band statistics of the simulated floor survey beside imported real surveys, computed by the same rules: pooled correlation of the two bands, the probability that one band is lost while the other is heard, and the band difference.", "the radio study"},
    {"gpmap-lost-recovery", "lost-signal", "GP maps of one AP from the survey without sojourn: measured readings only, with lost-signal recovery, and the baseline survey's map, with the measured and recovered points (paper Fig. 9).", "signal recovery"},
    {"day-shift", "abnormal-signal", "The same path surveyed three days apart (paper Fig. 8).", "the radio study"},
    {"gpmap-abnormal-recovery", "abnormal-signal", "GP maps before and after abnormal-signal recovery (GP prediction, then the resurvey with sojourn), and the baseline survey's map, with the abnormal points (paper Fig. 10).", "signal recovery"},
    {"table-recovery", "fingerprint-map", "Signal recovery per floor and survey day against the simulated truth: lost readings, abnormal flags, replaced values and the GP map, for the first survey (before and after the resurvey), the baseline and the maintenance days.", "signal recovery"},
    {"gpmap-3d", "fingerprint-map", "GP mean of one AP as a lit height field over the floor map.", "the GP fingerprint map"},
    {"cdf-lost-recovery", "localization", "Error CDFs without sojourn vs with lost-signal recovery (paper Fig. 11).", "localization"},
    {"cdf-abnormal-recovery", "localization", "Error CDFs without vs with abnormal-signal recovery (paper Fig. 12).", "localization"},
    {"cdf-vs-baseline", "localization", "Error CDFs of the raw, AuF and baseline databases (paper Fig. 13).", "localization"},
    {"error-map", "localization", "Localization errors as arrows from truth to estimate over the map.", "localization"},
    {"table-localization", "localization", "Localization error statistics per database and algorithm.", "localization"},
    {"table-time-energy", "time-energy", "Survey time and energy per component, AuF vs baseline (paper Tables 1-2).", "survey execution"},
    {"table-compute", "compute", "Computation time per stage.", ""},
    {"table-import", "real-data", "What an import of real logs read, skipped, excluded and paired into dual-band APs.", "an import of real logs (auf import)"},
    {"table-authors", "real-data", "auf's signal recovery on the AuF authors' own robot surveys against their outputs: recovered lost readings, abnormal flags and the GP map.", "the comparison with the authors (auf recover-authors --out)"},
    {"table-authors-localization", "real-data", "The authors' test walk localized by auf on each database's map, beside the authors' own results.", "the comparison with the authors (auf recover-authors --out)"},
    {"authors-map", "real-data", "auf's GP map against the authors' at their grid points, every AP and band.", "the comparison with the authors (auf recover-authors --out)"},
};

struct SectionInfo {
  const char* id;
  const char* title;
};
constexpr SectionInfo kSections[] = {
    {"initialization", "1. Initialization"},        {"survey", "2. Survey without sojourn"},
    {"lost-signal", "3. Lost-signal recovery"},     {"abnormal-signal", "4. Abnormal-signal recovery"},
    {"fingerprint-map", "5. Fingerprint map"},      {"localization", "6. Localization"},
    {"time-energy", "7. Time and energy"},          {"compute", "8. Computation cost"},
    {"real-data", "9. Real data: imports and the AuF authors' surveys"},
};

// ---- HTML pieces ------------------------------------------------------------------------------

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: #222; margin: 0; background: #fafafa; }
main { max-width: 1120px; margin: 0 auto; padding: 24px 32px 64px; background: #fff; }
h1 { font-size: 26px; margin: 8px 0 4px; } h2 { font-size: 20px; margin-top: 40px; border-bottom: 2px solid #0072b2; padding-bottom: 4px; }
.subtitle { color: #555; margin: 0 0 16px; }
nav { font-size: 14px; margin: 12px 0 24px; } nav a { margin-right: 14px; color: #0072b2; text-decoration: none; }
figure { margin: 20px 0; } figure .panels { display: flex; flex-wrap: wrap; gap: 12px; }
figure img { max-width: 100%; height: auto; border: 1px solid #e3e3e3; }
figcaption { font-size: 14px; color: #333; margin-top: 6px; line-height: 1.4; }
.not-run { font-size: 14px; color: #6b6b6b; background: #f4f4f4; border-left: 4px solid #c8c8c8; padding: 8px 12px; margin: 12px 0; }
.not-run b { color: #444; }
table { border-collapse: collapse; font-size: 14px; margin: 10px 0; } th, td { padding: 5px 12px; border-bottom: 1px solid #e0e0e0; }
th { text-align: left; background: #f2f6fa; } td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
.tablecaption { font-size: 14px; color: #333; margin-top: 4px; }
pre { background: #f6f6f6; padding: 12px; font-size: 12.5px; overflow-x: auto; }
code { font-size: 13px; }
)css";

std::string FigureElement(const std::string& id, const std::string& caption,
                          const std::vector<std::pair<std::string, std::string>>& panels) {
  std::ostringstream html;
  html << "<figure id=\"fig-" << HtmlEscape(id) << "\"><div class=\"panels\">";
  for (const auto& [alt, png] : panels) {
    html << "<img alt=\"" << HtmlEscape(alt) << "\" src=\"" << DataUri("image/png", png) << "\">";
  }
  html << "</div><figcaption><b>fig-" << HtmlEscape(id) << ".</b> " << HtmlEscape(caption)
       << "</figcaption></figure>\n";
  return html.str();
}

std::string NotRun(const FigureInfo& info) {
  std::ostringstream html;
  html << "<div class=\"not-run\" id=\"fig-" << info.id << "\"><b>fig-" << info.id << "</b>: "
       << HtmlEscape(info.caption) << " <i>Not available: " << HtmlEscape(info.stage)
       << " has not run in this run.</i></div>\n";
  return html.str();
}

std::string FormatNumber(double value, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

struct Table {
  std::vector<std::string> header;
  std::vector<bool> numeric;
  std::vector<std::vector<std::string>> rows;
};

std::string TableElement(const std::string& id, const std::string& caption, const Table& table) {
  std::ostringstream html;
  html << "<div id=\"fig-" << HtmlEscape(id) << "\"><table><thead><tr>";
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    html << "<th" << (table.numeric[c] ? " class=\"num\"" : "") << ">" << HtmlEscape(table.header[c]) << "</th>";
  }
  html << "</tr></thead><tbody>";
  for (const auto& row : table.rows) {
    html << "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      html << "<td" << (c < table.numeric.size() && table.numeric[c] ? " class=\"num\"" : "") << ">"
           << HtmlEscape(row[c]) << "</td>";
    }
    html << "</tr>";
  }
  html << "</tbody></table><div class=\"tablecaption\"><b>fig-" << HtmlEscape(id) << ".</b> "
       << HtmlEscape(caption) << "</div></div>\n";
  return html.str();
}

// ---- Figures from run data ----------------------------------------------------------------------

render::Image FloorPlanImage(const StoredFloor& floor) {
  render::MapViewSpec spec;
  spec.title = floor.name + ": floor plan and access points";
  spec.map = &floor.map;
  spec.width_px = 520;
  render::MapPoints aps;
  aps.label = "dual-band access point";
  aps.color = render::Rgba{213, 94, 0, 255};
  aps.marker = render::Marker::kTriangle;
  aps.size_px = 10;
  render::MapPoints single = aps;
  single.label = "single-band access point";
  single.color = render::Rgba{0, 114, 178, 255};
  for (std::size_t i = 0; i < floor.aps.size(); ++i) {
    const AccessPoint& ap = floor.aps[i];
    if (!ap.position_m) continue;
    render::MapPoints& group = ap.IsDualBand() ? aps : single;
    group.points_m.push_back(*ap.position_m);
    group.texts.push_back(std::to_string(i + 1));
  }
  for (render::MapPoints* group : {&aps, &single}) {
    if (!group->points_m.empty()) spec.points.push_back(*group);
  }
  return render::RenderMapView(spec);
}

Table ApTableOf(const StoredFloor& floor) {
  Table table;
  table.header = {"#", "name", "SSID", "BSSID 2.4 GHz", "BSSID 5 GHz", "x [m]", "y [m]"};
  table.numeric = {true, false, false, false, false, true, true};
  for (std::size_t i = 0; i < floor.aps.size(); ++i) {
    const AccessPoint& ap = floor.aps[i];
    table.rows.push_back({std::to_string(i + 1), ap.name, ap.ssid,
                          ap.bssid[0] ? ap.bssid[0]->ToString() : "\u2013",
                          ap.bssid[1] ? ap.bssid[1]->ToString() : "\u2013",
                          ap.position_m ? FormatNumber(ap.position_m->x(), 2) : "\u2013",
                          ap.position_m ? FormatNumber(ap.position_m->y(), 2) : "\u2013"});
  }
  return table;
}

}  // namespace

std::string FigureCaption(const std::string& id) {
  for (const FigureInfo& f : kFigures) {
    if (id == f.id) return f.caption;
  }
  return "";
}

const std::vector<std::string>& KnownFigureIds() {
  static const std::vector<std::string> ids = [] {
    std::vector<std::string> v;
    for (const FigureInfo& f : kFigures) v.emplace_back(f.id);
    return v;
  }();
  return ids;
}

BuiltReport BuildRunReport(const RunFolder& run) {
  BuiltReport report;
  const auto floors = run.database->ReadFloors();
  const auto surveys = run.database->ReadSurveys();
  const nlohmann::json& manifest = run.manifest;

  // Figures available from the data, by id.
  detail::FigureSink sink(&report);
  {
    std::vector<detail::Panel> panels;
    for (const StoredFloor& floor : floors) {
      if (floor.map.empty()) continue;
      panels.push_back({floor.name + " floor plan", "floor-plan-" + floor.name, FloorPlanImage(floor), std::nullopt});
    }
    sink.Add("floor-plan", panels);
  }
  detail::AddInitializationFigures(run, floors, sink);
  detail::AddPlanFigures(run, floors, sink);
  detail::AddRecoveryFigures(run, floors, sink);
  detail::AddRadioStudyFigures(run, floors, sink);
  detail::AddAuthorsFigures(run, sink);
  detail::AddImportFigures(run, sink);
  detail::AddLocalizationFigures(run, floors, sink);
  std::map<std::string, std::string> blocks = sink.blocks();
  {
    // Paper Tables 1-2: survey time and energy per component, AuF vs baseline, per floor, from
    // the survey.* metrics.
    Table table;
    table.header = {"floor", "method", "time [min]", "robot [Wh]", "laser [Wh]", "laptop [Wh]", "total [Wh]"};
    table.numeric = {false, false, true, true, true, true, true};
    for (const StoredFloor& floor : floors) {
      const std::string base = "survey." + floor.name + ".";
      if (!run.metrics.Get(base + "auf.time_min")) continue;
      for (const auto& [key, label] : {std::pair<std::string, std::string>{"auf", "AuF (without sojourn)"},
                                       {"baseline", "baseline (10 s sojourn)"}}) {
        auto value = [&](const std::string& field, int decimals) {
          const auto v = run.metrics.Get(base + key + "." + field);
          return v ? FormatNumber(*v, decimals) : std::string("\u2013");
        };
        table.rows.push_back({floor.name, label, value("time_min", 1), value("energy_wh.robot", 1), value("energy_wh.laser", 1),
                              value("energy_wh.laptop", 1), value("energy_wh.total", 1)});
      }
      auto cut = [&](const std::string& field) {
        const auto a = run.metrics.Get(base + "auf." + field), b = run.metrics.Get(base + "baseline." + field);
        return a && b && *b > 0 ? FormatNumber(100.0 * (1.0 - *a / *b), 1) + " %" : std::string("\u2013");
      };
      table.rows.push_back({floor.name, "reduction by AuF", cut("time_min"), cut("energy_wh.robot"), cut("energy_wh.laser"),
                            cut("energy_wh.laptop"), cut("energy_wh.total")});
    }
    if (!table.rows.empty()) {
      blocks["table-time-energy"] = TableElement(
          "table-time-energy",
          "Survey time and energy per component, AuF vs baseline (paper Tables 1-2), from the motion and energy models "
          "over the planned paths: AuF drives lanes at one WiFi scan per grid point and connections at 0.5 m/s; the "
          "baseline stops 10 s at every grid point.",
          table);
    }
  }
  {
    // Signal recovery per floor and survey day, against the simulated truth (recovery.* and
    // gpmap.* metrics of the recovery stage).
    Table table;
    table.header = {"floor", "survey", "scans", "lost recovered", "lost RMSE [dB]", "abnormal flagged", "precision",
                    "recall", "replaced RMSE [dB]", "map RMSE [dB]"};
    table.numeric = {false, false, true, true, true, true, true, true, true, true};
    for (const StoredFloor& floor : floors) {
      const std::string r = "recovery." + floor.name, g = "gpmap." + floor.name;
      if (!run.metrics.Get(r + ".survey_scans")) continue;
      auto value = [&](const std::string& key, int decimals) {
        const auto v = run.metrics.Get(key);
        return v ? FormatNumber(*v, decimals) : std::string("\u2013");
      };
      table.rows.push_back({floor.name, "day 0, before the resurvey", value(r + ".survey_scans", 0), value(r + ".lost_recovered", 0),
                            value(r + ".lost_rmse_db", 2), value(r + ".abnormal_flagged", 0), value(r + ".abnormal_precision", 2),
                            value(r + ".abnormal_recall", 2), value(r + ".abnormal_replaced_rmse_db", 2),
                            value(g + ".before_resurvey_rmse_db", 2)});
      if (run.metrics.Get(r + ".resurvey_replaced")) {
        table.rows.push_back({floor.name,
                              "day 0, resurvey: " + value(r + ".resurvey_points", 0) + " points, " +
                                  value("survey." + floor.name + ".resurvey.time_min", 1) + " min",
                              "", value(r + ".resurvey_replaced", 0) + " replaced", "", "", "", "",
                              value(r + ".resurvey_rmse_db", 2), value(g + ".rmse_db", 2)});
      }
      if (run.metrics.Get(g + ".baseline_rmse_db")) {
        table.rows.push_back({floor.name, "baseline (10 s sojourn)", "", "", "", "", "", "", "", value(g + ".baseline_rmse_db", 2)});
      }
      std::set<int> days;  // the maintenance days, from keys recovery.F.dayD.survey_scans
      const std::string day_prefix = r + ".day", day_suffix = ".survey_scans";
      for (const auto& [key, v] : run.metrics.values()) {
        if (key.size() > day_prefix.size() + day_suffix.size() && key.compare(0, day_prefix.size(), day_prefix) == 0 &&
            key.compare(key.size() - day_suffix.size(), day_suffix.size(), day_suffix) == 0) {
          const std::string digits = key.substr(day_prefix.size(), key.size() - day_prefix.size() - day_suffix.size());
          if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos && digits.size() < 6) {
            days.insert(std::stoi(digits));
          }
        }
      }
      for (const int day : days) {
        const std::string d = r + ".day" + std::to_string(day);
        table.rows.push_back({floor.name, "day " + std::to_string(day) + ", from the previous survey", value(d + ".survey_scans", 0),
                              "", value(d + ".lost_rmse_db", 2), value(d + ".abnormal_flagged", 0),
                              value(d + ".abnormal_precision", 2), value(d + ".abnormal_recall", 2),
                              value(d + ".abnormal_replaced_rmse_db", 2), value(g + ".day" + std::to_string(day) + ".rmse_db", 2)});
      }
    }
    if (!table.rows.empty()) {
      blocks["table-recovery"] = TableElement(
          "table-recovery",
          "Signal recovery of the simulated surveys of the corridors and squares, against the radio world's noise-free "
          "signal: RMSE of the recovered lost readings, the abnormal flags against the injected disturbances, the RMSE "
          "of the values that replaced the truly abnormal readings (GP prediction, resurvey, or the previous day plus "
          "its shift), and the GP map's RMSE where the AP is heard above -85 dBm.",
          table);
    }
  }
  {
    // Stage timings from the manifest: an HTML table (not an image), so that figure files stay
    // pixel-identical between runs while measured times differ.
    Table table;
    table.header = {"stage", "wall time [s]"};
    table.numeric = {false, true};
    if (manifest.contains("stage_timings_s")) {
      for (const auto& [stage, seconds] : manifest["stage_timings_s"].items()) {
        if (seconds.is_number()) table.rows.push_back({stage, FormatNumber(seconds.get<double>(), 3)});
      }
    }
    if (!table.rows.empty()) {
      blocks["table-compute"] = TableElement("table-compute", "Computation time per stage of this run (wall clock).", table);
    }
  }

  // Document.
  std::ostringstream html;
  const std::string scenario_name = manifest.contains("scenario") ? manifest["scenario"].value("name", "") : "";
  const std::string title = "auf report" + (scenario_name.empty() ? std::string() : ": " + scenario_name);
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
       << "<title>" << HtmlEscape(title) << "</title><style>" << kStyle << "</style></head><body><main>\n";
  html << "<h1>" << HtmlEscape(title) << "</h1>\n<p class=\"subtitle\">Autonomous WiFi fingerprinting "
       << "(AuF, Dai, He and Zhang): " << floors.size() << " floor(s), " << surveys.size()
       << " survey(s). Job: " << HtmlEscape(manifest.value("job", "?")) << ".</p>\n<nav>";
  for (const SectionInfo& s : kSections) {
    html << "<a href=\"#sec-" << s.id << "\">" << HtmlEscape(s.title) << "</a>";
  }
  html << "<a href=\"#sec-run\">Run</a></nav>\n";
  for (const SectionInfo& section : kSections) {
    html << "<section id=\"sec-" << section.id << "\"><h2>" << HtmlEscape(section.title) << "</h2>\n";
    for (const FigureInfo& figure : kFigures) {
      if (std::string(figure.section) != section.id) continue;
      const auto it = blocks.find(figure.id);
      if (it != blocks.end()) {
        html << it->second;
        report.rendered_ids.emplace_back(figure.id);
      } else {
        html << NotRun(figure);
        report.not_run_ids.emplace_back(figure.id);
      }
      if (std::string(figure.id) == "floor-plan") {
        for (const StoredFloor& floor : floors) {
          if (floor.aps.empty()) continue;
          html << TableElement("aps-" + floor.name, "Access points of floor " + floor.name + ".", ApTableOf(floor));
        }
      }
    }
    html << "</section>\n";
  }

  // Run information: effective parameters, seed, version, timings.
  html << "<section id=\"sec-run\"><h2>Run</h2>\n<table>";
  auto row = [&](const std::string& key, const std::string& value) {
    html << "<tr><th>" << HtmlEscape(key) << "</th><td><code>" << HtmlEscape(value) << "</code></td></tr>";
  };
  if (manifest.contains("program")) {
    row("program", "auf " + manifest["program"].value("version", "?") + " (" + manifest["program"].value("git", "?") + ")");
  }
  if (manifest.contains("seed")) row("seed", manifest["seed"].dump());
  row("schema version", std::to_string(run.database->schema_version()));
  row("run folder", manifest.value("run_folder", run.dir.filename().string()));
  html << "</table>\n<h3>Effective parameters</h3><pre>"
       << HtmlEscape(manifest.contains("scenario") ? manifest["scenario"].dump(2)
                                                   : manifest.contains("import") ? manifest["import"].dump(2) : "{}")
       << "</pre>\n";
  if (manifest.contains("inputs")) {
    html << "<h3>Inputs</h3><table><tr><th>file</th><th>SHA-256</th></tr>";
    for (const auto& [file, info] : manifest["inputs"].items()) {
      html << "<tr><td><code>" << HtmlEscape(file) << "</code></td><td><code>"
           << HtmlEscape(info.value("sha256", "")) << "</code></td></tr>";
    }
    html << "</table>\n";
  }
  html << "<h3>Metrics</h3><table><tr><th>key</th><th class=\"num\">value</th></tr>";
  for (const auto& [key, value] : run.metrics.values()) {
    std::ostringstream v;
    v << value;
    html << "<tr><td><code>" << HtmlEscape(key) << "</code></td><td class=\"num\">" << HtmlEscape(v.str()) << "</td></tr>";
  }
  html << "</table></section>\n</main></body></html>\n";
  report.html = html.str();
  return report;
}

namespace detail {

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string(), 0, "", std::string("invalid JSON: ") + e.what());
  }
}

void FigureSink::Add(const std::string& id, const std::vector<Panel>& panels, const std::string& note) {
  if (panels.empty()) return;
  std::vector<std::pair<std::string, std::string>> encoded;
  for (const Panel& panel : panels) {
    const std::string png = render::EncodePng(panel.image);
    report_->figure_files[panel.file_stem + ".png"] = png;
    if (panel.svg) report_->figure_files[panel.file_stem + ".svg"] = *panel.svg;
    encoded.emplace_back(panel.label, png);
  }
  const std::string caption = FigureCaption(id) + (note.empty() ? "" : " " + note);
  blocks_[id] = FigureElement(id, caption, encoded);
  report_->panels_by_id[id] = encoded;
}

Panel FigureSink::Chart(const std::string& label, const std::string& file_stem, const render::ChartSpec& spec) {
  return {label, file_stem, render::RenderChart(spec), render::RenderChartSvg(spec)};
}

}  // namespace detail

BuiltReport WriteRunReport(const RunFolder& run, const fs::path& html_path) {
  BuiltReport report = BuildRunReport(run);
  const fs::path figures = html_path.parent_path() / "figures";
  for (const auto& [name, png] : report.figure_files) WriteFileAtomically(figures / name, png);
  WriteFileAtomically(html_path, report.html);
  return report;
}

}  // namespace auf::reports
