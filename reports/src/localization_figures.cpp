// The localization figures (paper Figs. 11-13) from the error samples in run.sqlite, the table of
// error statistics, and the error map from floors/NAME_localization.json.

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

#include "auf/core/statistics.hpp"
#include "auf/render/color.hpp"
#include "auf/render/map_view.hpp"
#include "auf/reports/html.hpp"
#include "report_parts.hpp"

namespace auf::reports::detail {

namespace {

namespace fs = std::filesystem;

struct DatabaseStyle {
  const char* name;
  const char* label;
};
// In the paper's order, one colour each throughout.
// Short legend labels; the captions and the table say what each database is.
constexpr DatabaseStyle kDatabases[] = {{"raw", "raw"},
                                        {"lost_recovered", "lost rec."},
                                        {"abnormal_recovered", "abnormal rec."},
                                        {"auf", "AuF"},
                                        {"baseline", "baseline"}};

render::Rgba ColourOf(const std::string& database) {
  for (std::size_t k = 0; k < std::size(kDatabases); ++k) {
    if (database == kDatabases[k].name) return render::Categorical(k);
  }
  return render::Rgba{90, 90, 90, 255};
}

std::string LabelOf(const std::string& database) {
  for (const DatabaseStyle& d : kDatabases) {
    if (database == d.name) return d.label;
  }
  return database;
}

using Samples = std::map<std::pair<std::string, std::string>, const ErrorSamples*>;  // (database, algorithm)

// One CDF panel per algorithm family and floor: the databases compared, plain solid, with the
// particle filter dashed.
std::vector<Panel> CdfPanels(const std::string& figure, const std::string& floor, const Samples& samples,
                             const std::vector<std::string>& databases) {
  std::vector<Panel> panels;
  for (const auto& [family, title] : {std::pair<std::string, std::string>{"knn", "KNN"}, {"bayes", "Bayes"}}) {
    render::ChartSpec spec;
    spec.title = floor + ": " + title + " and " + title + " + PF";
    spec.x.label = "Localization error [m]";
    spec.y.label = "CDF";
    spec.x.min = 0.0;
    spec.y.min = 0.0;
    spec.y.max = 1.0;
    spec.width_px = 540;
    spec.height_px = 440;
    spec.legend = render::LegendPosition::kBest;
    double longest = 0;
    for (const std::string& database : databases) {
      for (const bool pf : {false, true}) {
        const auto it = samples.find({database, family + (pf ? "_pf" : "")});
        if (it == samples.end() || it->second->errors_m.empty()) continue;
        const ErrorSummary s = SummarizeErrors(it->second->errors_m);
        std::ostringstream label;
        label << LabelOf(database) << (pf ? " + PF" : "") << " (mean " << std::fixed << std::setprecision(1) << s.mean_m << " m)";
        render::Series cdf = render::EmpiricalCdf(it->second->errors_m, label.str());
        cdf.color = ColourOf(database);
        cdf.dashed = pf;
        spec.series.push_back(std::move(cdf));
        longest = std::max(longest, s.p95_m);
      }
    }
    if (spec.series.empty()) continue;
    const bool any_pf = std::any_of(spec.series.begin(), spec.series.end(), [](const render::Series& c) { return c.dashed; });
    if (!any_pf) spec.title = floor + ": " + title;  // test scans at reference points: no filter
    spec.x.max = std::max(5.0, std::ceil(longest * 1.3));
    panels.push_back(FigureSink::Chart(floor + " " + title, figure + "-" + family + "-" + floor, spec));
  }
  return panels;
}

}  // namespace

void AddLocalizationFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink) {
  const std::vector<ErrorSamples> all = run.database->ReadErrorSamples();
  if (all.empty()) return;
  std::map<std::string, Samples> by_floor;
  for (const ErrorSamples& s : all) by_floor[s.floor][{s.database, s.algorithm}] = &s;
  std::vector<Panel> lost, abnormal, baseline, arrows;
  // Walks calibrated for their phone (LocalizerParams::calibrate_walk_offset): the offset per
  // floor and database, a column of its own.
  auto offset_of = [&](const std::string& floor, const std::string& database) {
    return run.metrics.Get("localization." + floor + "." + database + ".device_offset_db");
  };
  bool calibrated = false;
  for (const ErrorSamples& s : all) calibrated = calibrated || offset_of(s.floor, s.database).has_value();
  std::ostringstream table;
  table << "<div id=\"fig-table-localization\"><table><thead><tr><th>floor</th><th>database</th><th>algorithm</th>"
        << "<th class=\"num\">scans</th><th class=\"num\">mean [m]</th><th class=\"num\">median [m]</th>"
        << "<th class=\"num\">p75 [m]</th><th class=\"num\">p80 [m]</th><th class=\"num\">p95 [m]</th><th class=\"num\">max [m]</th>"
        << (calibrated ? "<th class=\"num\">phone offset [dB]</th>" : "") << "</tr></thead><tbody>";
  const char* algorithms[] = {"knn", "knn_pf", "bayes", "bayes_pf"};
  for (const auto& [floor, samples] : by_floor) {
    auto add = [](std::vector<Panel>& to, std::vector<Panel> panels) {
      for (Panel& p : panels) to.push_back(std::move(p));
    };
    add(lost, CdfPanels("cdf-lost", floor, samples, {"raw", "lost_recovered"}));
    // A run without the resurvey (the authors' surveys) has no "auf" database: its final one is
    // the abnormal-recovered.
    const bool resurveyed = samples.count({"auf", "knn"}) > 0;
    add(abnormal, CdfPanels("cdf-abnormal", floor, samples,
                            resurveyed ? std::vector<std::string>{"lost_recovered", "abnormal_recovered", "auf"}
                                       : std::vector<std::string>{"lost_recovered", "abnormal_recovered"}));
    add(baseline, CdfPanels("cdf-baseline", floor, samples, {"raw", resurveyed ? "auf" : "abnormal_recovered", "baseline"}));
    for (const DatabaseStyle& d : kDatabases) {
      for (const char* algorithm : algorithms) {
        const auto it = samples.find({d.name, algorithm});
        if (it == samples.end()) continue;
        const ErrorSummary s = SummarizeErrors(it->second->errors_m);
        table << "<tr><td>" << HtmlEscape(floor) << "</td><td>" << HtmlEscape(d.label) << "</td><td>" << algorithm
              << "</td><td class=\"num\">" << s.count << std::fixed << std::setprecision(2) << "</td><td class=\"num\">"
              << s.mean_m << "</td><td class=\"num\">" << s.median_m << "</td><td class=\"num\">" << s.p75_m << "</td><td class=\"num\">" << s.p80_m
              << "</td><td class=\"num\">" << s.p95_m << "</td><td class=\"num\">" << s.max_m << "</td>";
        if (calibrated) {
          const std::optional<double> offset = offset_of(floor, d.name);
          table << "<td class=\"num\">";
          if (offset) {
            table << std::setprecision(1) << *offset << std::setprecision(2);
          } else {
            table << "-";
          }
          table << "</td>";
        }
        table << "</tr>";
      }
    }
    const auto map_it = std::find_if(floors.begin(), floors.end(), [&](const StoredFloor& f) { return f.name == floor; });
    const fs::path file = run.dir / "floors" / (floor + "_localization.json");
    if (map_it == floors.end() || map_it->map.empty() || !fs::exists(file)) continue;
    const nlohmann::json doc = ReadJsonFile(file);
    render::MapViewSpec spec;
    const std::string algorithm = doc.value("algorithm", "");
    const std::string shown = algorithm == "bayes_pf" ? "Bayes + PF" : algorithm == "knn_pf" ? "KNN + PF" : algorithm;
    spec.title = floor + ": " + LabelOf(doc.value("database", "")) + ", " + shown + " errors";
    spec.map = &map_it->map;
    spec.width_px = 640;
    render::MapArrows errors;
    errors.label = "error (truth to estimate)";
    const nlohmann::json& truth = doc["truth_m"];
    const nlohmann::json& estimate = doc["estimate_m"];
    render::MapPoints truth_points;
    truth_points.label = "true position";
    truth_points.size_px = 3.0;
    for (std::size_t i = 0; i < truth.size() && i < estimate.size(); ++i) {
      const Point2d t(truth[i][0].get<double>(), truth[i][1].get<double>());
      const Point2d e(estimate[i][0].get<double>(), estimate[i][1].get<double>());
      errors.from_to_m.emplace_back(t, e);
      truth_points.points_m.push_back(t);
    }
    spec.arrows = {errors};
    spec.points = {truth_points};
    arrows.push_back({floor + " error map", "error-map-" + floor, render::RenderMapView(spec), std::nullopt});
  }
  table << "</tbody></table><p class=\"tablecaption\"><b>fig-table-localization.</b> Localization errors of the test "
        << "walks per floor, database and algorithm (PF: refined by the particle filter). Databases: raw = the survey "
        << "without sojourn as logged (not heard = -100 dBm); lost rec. = after lost-signal recovery; abnormal rec. = "
        << "after abnormal-signal recovery by the GP (before any resurvey); AuF = after the resurvey; baseline = the "
        << "survey with sojourn."
        << (calibrated ? " Phone offset: the test phone's receiver offset against the survey's, estimated from each "
                         "walk against that database's map (the walks' mean) and taken off its readings before "
                         "localizing (a map biased low, as the raw one by its -100 dBm fills, shows a higher offset)."
                       : "")
        << "</p></div>\n";
  sink.AddHtml("table-localization", table.str());
  const std::string walks = run.manifest.value("job", "") == "authors"
                                ? "The AuF authors' test walk of each site (their robot, a scan every 5-6 s)."
                                : "Test walks through the surveyed area at about 1.2 m/s, a phone scan every 2.5 s, on day 0.";
  if (!lost.empty()) sink.Add("cdf-lost-recovery", lost, walks);
  if (!abnormal.empty()) sink.Add("cdf-abnormal-recovery", abnormal, walks);
  if (!baseline.empty()) sink.Add("cdf-vs-baseline", baseline, walks);
  if (!arrows.empty()) sink.Add("error-map", arrows);
}

}  // namespace auf::reports::detail
