// The signal-recovery figures (paper Figs. 9-10) from floors/NAME_recovery_maps.json.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/render/height_field.hpp"
#include "auf/render/map_view.hpp"
#include "auf/reports/html.hpp"
#include "report_parts.hpp"

namespace auf::reports::detail {

namespace {

namespace fs = std::filesystem;

// A raster of grid-point values: each cell (0.2 m by default) takes its nearest grid point
// within 0.6 m.
ScalarField Rasterise(const OccupancyGrid& map, const nlohmann::json& grid, const nlohmann::json& values, double cell = 0.2) {
  const double reach = 0.6;
  ScalarField field;
  field.geometry = GridGeometry{static_cast<int>(std::ceil(map.width_m() / cell)), static_cast<int>(std::ceil(map.height_m() / cell)),
                                cell, map.origin().position_m};
  field.values.assign(field.geometry.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> best(field.geometry.size(), std::numeric_limits<double>::infinity());
  const int r = static_cast<int>(std::ceil(reach / cell));
  for (std::size_t g = 0; g < grid.size() && g < values.size(); ++g) {
    if (!values[g].is_number()) continue;
    const Point2d p(grid[g][0].get<double>(), grid[g][1].get<double>());
    const auto centre = field.geometry.CellAt(p);
    if (!centre) continue;
    for (int dr = -r; dr <= r; ++dr) {
      for (int dc = -r; dc <= r; ++dc) {
        const CellIndex c{centre->col + dc, centre->row + dr};
        if (!field.geometry.Contains(c)) continue;
        const double d = (field.geometry.CellCenter(c) - p).norm();
        const std::size_t at = field.geometry.Offset(c);
        if (d <= reach && d < best[at]) {
          best[at] = d;
          field.values[at] = values[g].get<double>();
        }
      }
    }
  }
  return field;
}

render::MapPoints Points(const nlohmann::json& list, const std::string& label, render::Rgba color, double size_px,
                         render::Marker marker = render::Marker::kCircle) {
  render::MapPoints points;
  points.label = label;
  points.color = color;
  points.size_px = size_px;
  points.marker = marker;
  for (const auto& p : list) points.points_m.emplace_back(p[0].get<double>(), p[1].get<double>());
  return points;
}

}  // namespace

void AddRecoveryFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink) {
  std::vector<Panel> lost, abnormal, three_d;
  bool baseline_drawn = false;
  for (const StoredFloor& floor : floors) {
    const fs::path file = run.dir / "floors" / (floor.name + "_recovery_maps.json");
    if (floor.map.empty() || !fs::exists(file)) continue;
    const nlohmann::json doc = ReadJsonFile(file);
    const std::string which = doc.value("ap", "?") + " " + doc.value("band", "?") + " GHz";
    const nlohmann::json& grid = doc["grid_m"];
    const nlohmann::json& points = doc["points"];
    auto panel = [&](const std::string& map_key, const std::string& title, std::vector<render::MapPoints> marks,
                     const std::string& stem) {
      const ScalarField field = Rasterise(floor.map, grid, doc["maps"][map_key]);
      render::MapViewSpec spec;
      spec.title = floor.name + " " + which + ": " + title;
      spec.map = &floor.map;
      spec.width_px = 640;
      spec.field = render::MapField{&field};
      spec.points = std::move(marks);
      return Panel{floor.name + " " + title, stem + "-" + floor.name, render::RenderMapView(spec), std::nullopt};
    };
    const render::Rgba blue{0, 114, 178, 255}, green{0, 158, 115, 255}, vermilion{213, 94, 0, 255};
    lost.push_back(panel("without_recovery", "measured only",
                         {Points(points["measured"], "measured", blue, 1.2)}, "gpmap-no-recovery"));
    lost.push_back(panel("lost_recovery", "lost recovered",
                         {Points(points["lost_recovered"],
                                 doc.value("lost_refined", false) ? "recovered + GP-refined"
                                                                  : "recovered (other band)",
                                 green, 1.6)},
                         "gpmap-lost-recovery"));
    abnormal.push_back(panel("lost_recovery", "before abnormal recovery",
                             {Points(points["abnormal"], "abnormal (flagged)", vermilion, 5.0)},
                             "gpmap-before-abnormal"));
    // After the resurvey: the abnormal points it replaced, and those still holding a prediction
    // (from the GP or the previous day).
    std::vector<render::MapPoints> after;
    if (points.contains("resurveyed") && !points["resurveyed"].empty()) {
      std::set<std::pair<double, double>> resurveyed;
      for (const auto& p : points["resurveyed"]) resurveyed.insert({p[0].get<double>(), p[1].get<double>()});
      nlohmann::json kept = nlohmann::json::array();
      for (const auto& p : points["abnormal"]) {
        if (!resurveyed.count({p[0].get<double>(), p[1].get<double>()})) kept.push_back(p);
      }
      after.push_back(Points(points["resurveyed"], "re-surveyed", blue, 5.0, render::Marker::kSquare));
      after.push_back(Points(kept, "still predicted", vermilion, 5.0));
    } else {
      after.push_back(Points(points["abnormal"], "abnormal, replaced", vermilion, 5.0));
    }
    abnormal.push_back(panel("abnormal_recovery", "after abnormal recovery", std::move(after), "gpmap-after-abnormal"));
    if (doc["maps"].contains("baseline")) {
      // The same baseline panel closes both figures, as in the paper.
      Panel baseline = panel("baseline", "baseline (10 s sojourn)", {Points(grid, "sojourn points", render::Rgba{40, 40, 40, 255}, 1.2)},
                             "gpmap-baseline");
      lost.push_back(baseline);
      abnormal.push_back(std::move(baseline));
      baseline_drawn = true;
    }
    // The final map as a lit height field over the floor (OSMesa).
    const ScalarField height = Rasterise(floor.map, grid, doc["maps"]["abnormal_recovery"], 0.4);
    render::HeightFieldSpec spec3d;
    spec3d.title = floor.name + " " + which + ": GP mean after recovery";
    spec3d.height = &height;
    spec3d.floor_map = &floor.map;
    spec3d.width_px = 760;
    spec3d.height_px = 540;
    three_d.push_back({floor.name + " GP map 3-D", "gpmap-3d-" + floor.name, render::RenderHeightField(spec3d), std::nullopt});
  }
  const std::string baseline_note = baseline_drawn ? " The last panel is the baseline survey's map (a 10 s sojourn at every grid point)." : "";
  if (!lost.empty()) {
    sink.Add("gpmap-lost-recovery", lost,
             "Simulated AuF survey of the corridors and squares, day 0, for the AP and band with the most abnormal "
             "readings." + baseline_note);
  }
  if (!three_d.empty()) sink.Add("gpmap-3d", three_d);
  if (!abnormal.empty()) {
    sink.Add("gpmap-abnormal-recovery", abnormal,
             "First survey: the abnormal readings take the GP's prediction, then the robot re-surveys their points "
             "with sojourn and the sojourn's readings replace the predictions." + baseline_note);
  }
}

void AddAuthorsFigures(const RunFolder& run, FigureSink& sink) {
  const fs::path file = run.dir / "studies" / "authors.json";
  if (!fs::exists(file)) return;
  const nlohmann::json sites = ReadJsonFile(file);
  std::vector<Panel> panels;
  std::ostringstream table;
  table << "<div id=\"fig-table-authors\"><table><thead><tr><th>site</th><th class=\"num\">scans</th>"
        << "<th class=\"num\">lost recovered (authors / auf)</th><th class=\"num\">RMSE vs theirs [dB]</th>"
        << "<th class=\"num\">abnormal flags (authors / auf / both)</th><th class=\"num\">GP map RMSE vs theirs [dB]</th>"
        << "</tr></thead><tbody>";
  auto number = [](const nlohmann::json& v, int decimals) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(decimals) << v.get<double>();
    return out.str();
  };
  for (const nlohmann::json& site : sites) {
    const std::string name = site.value("site", "?");
    const nlohmann::json& lost = site["lost_recovery"];
    const nlohmann::json& abnormal = site["abnormal"];
    table << "<tr><td>" << HtmlEscape(name) << "</td><td class=\"num\">" << number(site["scans"], 0) << "</td><td class=\"num\">"
          << number(lost["authors"], 0) << " / " << number(lost["auf"], 0) << "</td><td class=\"num\">"
          << number(lost["rmse_vs_authors_db"], 2) << "</td><td class=\"num\">" << number(abnormal["authors"], 0) << " / "
          << number(abnormal["auf"], 0) << " / " << number(abnormal["both"], 0) << "</td><td class=\"num\">"
          << number(site["map"]["rmse_vs_authors_db"], 2) << "</td></tr>";
    if (!site.contains("map_values")) continue;
    render::ChartSpec spec;
    spec.title = name + ": GP means, auf vs authors";
    spec.x.label = "Authors' GP mean [dBm]";
    spec.y.label = "auf GP mean [dBm]";
    spec.x.min = spec.y.min = -92.0;
    spec.x.max = spec.y.max = -20.0;
    spec.width_px = 520;
    spec.height_px = 480;
    render::Series points;
    points.kind = render::SeriesKind::kScatter;
    points.label = "grid point, AP and band";
    points.opacity = 0.5;
    points.marker_size_px = 4.0;
    points.x = site["map_values"]["authors"].get<std::vector<double>>();
    points.y = site["map_values"]["auf"].get<std::vector<double>>();
    render::Series diagonal;
    diagonal.label = "equal";
    diagonal.x = {-92.0, -20.0};
    diagonal.y = {-92.0, -20.0};
    diagonal.dashed = true;
    diagonal.color = render::Rgba{90, 90, 90, 255};
    spec.series = {points, diagonal};
    spec.legend = render::LegendPosition::kTopLeft;
    panels.push_back(FigureSink::Chart(name, "authors-map-" + name, spec));
  }
  table << "</tbody></table><p class=\"tablecaption\"><b>fig-table-authors.</b> auf's signal recovery on the AuF authors' "
        << "own robot surveys (raw survey0.csv of each site), against their outputs: readings they recovered from the other "
        << "band (recover0.csv) and auf's values for them, their abnormal flags (outlier0.csv) beside auf's, and the GP map "
        << "against theirs (fingerprint_map/recover0_mean.csv, both floored at -90 dBm).</p></div>\n";
  sink.AddHtml("table-authors", table.str());
  // Localization of the authors' test walk: auf's errors beside theirs, per database and algorithm.
  std::ostringstream loc;
  loc << "<div id=\"fig-table-authors-localization\"><table><thead><tr><th>site</th><th>database</th><th>algorithm</th>"
      << "<th class=\"num\">auf mean [m]</th><th class=\"num\">auf median [m]</th><th class=\"num\">auf max [m]</th>"
      << "<th class=\"num\">authors mean [m]</th><th class=\"num\">authors median [m]</th><th class=\"num\">authors max [m]</th>"
      << "<th>authors' file</th></tr></thead><tbody>";
  bool any_localization = false;
  for (const nlohmann::json& site : sites) {
    if (!site.contains("localization")) continue;
    for (const auto& [database, algorithms] : site["localization"].items()) {
      for (const auto& [algorithm, entry] : algorithms.items()) {
        any_localization = true;
        const nlohmann::json& a = entry["auf"];
        loc << "<tr><td>" << HtmlEscape(site.value("site", "?")) << "</td><td>" << HtmlEscape(database) << "</td><td>"
            << HtmlEscape(algorithm) << "</td><td class=\"num\">" << number(a["mean_m"], 2) << "</td><td class=\"num\">"
            << number(a["median_m"], 2) << "</td><td class=\"num\">" << number(a["max_m"], 2) << "</td>";
        if (entry.contains("authors")) {
          const nlohmann::json& t = entry["authors"];
          loc << "<td class=\"num\">" << number(t["mean_m"], 2) << "</td><td class=\"num\">" << number(t["median_m"], 2)
              << "</td><td class=\"num\">" << number(t["max_m"], 2) << "</td><td>" << HtmlEscape(t.value("file", "")) << "</td>";
        } else {
          loc << "<td class=\"num\">\u2013</td><td class=\"num\">\u2013</td><td class=\"num\">\u2013</td><td></td>";
        }
        loc << "</tr>";
      }
    }
  }
  // How auf's filter moved its particles (the same for every site of one run).
  std::string motion = "a walking model";
  double latency_s = 0;
  for (const nlohmann::json& site : sites) {
    if (!site.contains("particle_filter")) continue;
    if (site["particle_filter"].value("motion", "") == "odometry") motion = "the test walk's logged displacements (the robot's odometry)";
    latency_s = site["particle_filter"].value("survey_pose_latency_s", 0.0);
  }
  loc << "</tbody></table><p class=\"tablecaption\"><b>fig-table-authors-localization.</b> The authors' test walk "
      << "(test/survey0.csv) localized by auf on the GP maps of each database, beside the authors' own results for the "
      << "same database (local_result/pure_wifi without, particle_fusion with their particle filter, error = hypot(dx, dy)). "
      << "auf's filter has WiFi and " << motion;
  if (latency_s != 0) loc << "; the survey's readings were placed " << number(latency_s, 1) << " s before their time stamps";
  loc << ". The authors' recover1 includes their resurvey, which auf's abnormal_recovered (GP predictions, no resurvey "
      << "possible here) stands beside.</p></div>\n";
  if (any_localization) sink.AddHtml("table-authors-localization", loc.str());
  if (!panels.empty()) {
    sink.Add("authors-map", panels, "Points on the dashed line agree; both maps are floored at -90 dBm as the authors' are.");
  }
}

}  // namespace auf::reports::detail
