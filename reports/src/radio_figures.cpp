// The radio-study figures (paper Figs. 3-6 and 8) from a run's studies/radio.json.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <tuple>

#include "auf/core/error.hpp"
#include "auf/core/io/radio_study_json.hpp"
#include "auf/render/map_view.hpp"
#include "auf/reports/html.hpp"
#include "report_parts.hpp"

namespace auf::reports::detail {

namespace {

namespace fs = std::filesystem;
using render::ChartSpec;
using render::Series;
using render::SeriesKind;

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

std::vector<std::string> ApNumbers(std::size_t count) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < count; ++i) names.push_back(std::to_string(i + 1));
  return names;
}

Series BandSeries(SeriesKind kind, Band band, std::vector<double> x, std::vector<double> y) {
  Series s;
  s.kind = kind;
  s.label = band == Band::k2G4 ? "2.4 GHz" : "5 GHz";
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = band == Band::k2G4 ? render::Categorical(0) : render::Categorical(1);
  if (kind == SeriesKind::kScatter) s.marker = band == Band::k2G4 ? render::Marker::kCircle : render::Marker::kSquare;
  return s;
}

std::vector<double> Indices(std::size_t n) {
  std::vector<double> x;
  for (std::size_t i = 0; i < n; ++i) x.push_back(static_cast<double>(i));
  return x;
}

const StoredFloor* FindFloor(const std::vector<StoredFloor>& floors, const std::string& name) {
  for (const StoredFloor& f : floors) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

}  // namespace

void AddRadioStudyFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink) {
  const fs::path path = run.dir / "studies" / "radio.json";
  if (!fs::exists(path)) return;
  const RadioStudyResults r = RadioStudiesFromJson(ReadJsonFile(path), path.string());
  const std::size_t aps = r.ap_names.size();

  // (a) Loss ratio and mean RSSI at the two fixed locations.
  {
    std::vector<Panel> loss, mean;
    for (const FixedLocationResult& f : r.fixed) {
      ChartSpec spec;
      spec.title = r.floor + ", " + f.name + " (" + Format("%.1f", f.position_m.x()) + ", " + Format("%.1f", f.position_m.y()) + ") m";
      spec.x.categories = ApNumbers(aps);
      spec.x.label = "Access point";
      spec.y.label = "Loss ratio";
      spec.y.min = 0.0;
      spec.y.max = 1.0;
      spec.width_px = 520;
      spec.height_px = 360;
      spec.legend = render::LegendPosition::kBelow;
      spec.series = {BandSeries(SeriesKind::kBar, Band::k2G4, Indices(aps), f.loss_ratio_24),
                     BandSeries(SeriesKind::kBar, Band::k5G, Indices(aps), f.loss_ratio_5)};
      loss.push_back(FigureSink::Chart(f.name, "loss-ratio-" + f.name, spec));
      ChartSpec means = spec;
      means.y.label = "Mean RSSI [dBm]";
      means.y.min = -100.0;
      means.y.max = -30.0;
      means.series = {BandSeries(SeriesKind::kScatter, Band::k2G4, Indices(aps), f.mean_dbm_24),
                      BandSeries(SeriesKind::kScatter, Band::k5G, Indices(aps), f.mean_dbm_5)};
      mean.push_back(FigureSink::Chart(f.name, "mean-rssi-fixed-" + f.name, means));
    }
    sink.Add("loss-ratio", loss, "Simulated over " + std::to_string(aps) + " APs of " + r.floor +
                                     "; a ratio of 1 means the AP is never heard there.");
    sink.Add("mean-rssi-fixed", mean, "Mean of the received readings; APs never heard have no point.");
  }

  // (b) Both band traces along the corridor, and their difference.
  const CorridorTraceResult& c = r.corridor;
  {
    ChartSpec spec;
    spec.title = r.floor + ": towards " + c.ap_name + " along the corridor";
    spec.x.label = "Distance along the path [m]";
    spec.y.label = "RSSI [dBm]";
    spec.width_px = 640;
    spec.height_px = 380;
    spec.series = {BandSeries(SeriesKind::kLine, Band::k2G4, c.distance_m, c.rssi_24),
                   BandSeries(SeriesKind::kLine, Band::k5G, c.distance_m, c.rssi_5)};
    for (Series& s : spec.series) s.marker = render::Marker::kCircle, s.marker_size_px = 4;
    spec.x.min = 0.0;
    spec.x.max = c.distance_m.empty() ? 1.0 : c.distance_m.back();
    spec.annotations = {{0.02, 0.96, "r = " + Format("%.3f", c.correlation)}};
    sink.Add("band-traces", {FigureSink::Chart("traces", "band-traces", spec)},
             "Pearson r = " + Format("%.3f", c.correlation) + " where both bands are heard (paper: 0.92).");
    std::vector<double> diff;
    for (std::size_t i = 0; i < c.rssi_24.size(); ++i) diff.push_back(c.rssi_24[i] - c.rssi_5[i]);
    ChartSpec d;
    d.title = "RSSI(2.4 GHz) \u2212 RSSI(5 GHz) along the corridor";
    d.x.min = 0.0;
    d.x.max = c.distance_m.empty() ? 1.0 : c.distance_m.back();
    d.legend = render::LegendPosition::kNone;
    d.x.label = "Distance along the path [m]";
    d.y.label = "Difference [dB]";
    d.width_px = 640;
    d.height_px = 340;
    Series line;
    line.kind = SeriesKind::kLine;
    line.label = "difference";
    line.x = c.distance_m;
    line.y = diff;
    line.marker = render::Marker::kCircle;
    line.marker_size_px = 4;
    line.color = render::Categorical(2);
    d.series = {line};
    sink.Add("band-difference", {FigureSink::Chart("difference", "band-difference", d)});
  }

  // (c) Band difference histograms with the normal fit.
  {
    std::vector<Panel> panels;
    for (const BandDifferenceResult& f : r.band_difference) {
      if (f.differences_db.size() < 10) continue;
      const double lo = std::floor((f.mean_db - 4 * f.sd_db) / 2) * 2, hi = std::ceil((f.mean_db + 4 * f.sd_db) / 2) * 2;
      auto [histogram, fit] = render::HistogramWithNormalFit(f.differences_db, static_cast<int>((hi - lo) / 2), lo, hi,
                                                             "measured");
      ChartSpec spec;
      spec.title = f.ap_name;
      spec.x.label = "RSSI(2.4 GHz) \u2212 RSSI(5 GHz) [dB]";
      spec.y.label = "Density [1/dB]";
      spec.x.min = lo;
      spec.x.max = hi;
      spec.width_px = 520;
      spec.height_px = 340;
      spec.series = {histogram, fit};
      spec.annotations = {{0.02, 0.96, "R\u00b2 = " + Format("%.3f", f.fit_r2)},
                          {0.02, 0.88, "n = " + std::to_string(f.differences_db.size())}};
      panels.push_back(FigureSink::Chart(f.ap_name, "band-difference-fit-" + f.ap_name, spec));
    }
    sink.Add("band-difference-fit", panels, "Readings of a floor survey (one 3 s scan per 2 m grid point) where both bands were heard; R\u00b2 of the 2 dB histogram against the normal fit.");
  }

  // Simulated and real dual-band statistics side by side.
  {
    std::vector<std::pair<std::string, const SurveyRadioStatistics*>> columns = {{"simulated " + r.floor + " floor survey", &r.floor_survey}};
    for (const auto& [label, stats] : r.real) columns.emplace_back("real: " + label, &stats);
    const auto cell = [](double v, const char* format) { return std::isfinite(v) ? Format(format, v) : std::string("\u2013"); };
    const std::pair<const char*, std::function<std::string(const SurveyRadioStatistics&)>> rows[] = {
        {"scans", [](const SurveyRadioStatistics& s) { return std::to_string(s.scans); }},
        {"dual-band APs", [](const SurveyRadioStatistics& s) { return std::to_string(s.dual_band_aps); }},
        {"pairs (both bands heard)", [](const SurveyRadioStatistics& s) { return std::to_string(s.pairs); }},
        {"pooled r (2.4 vs 5 GHz)", [&](const SurveyRadioStatistics& s) { return cell(s.pooled_r, "%.3f"); }},
        {"median per-AP r", [&](const SurveyRadioStatistics& s) { return cell(s.median_ap_r, "%.3f"); }},
        {"P(2.4 lost | 5 heard)", [&](const SurveyRadioStatistics& s) { return cell(s.p_24_lost_given_5, "%.3f"); }},
        {"P(5 lost | 2.4 heard)", [&](const SurveyRadioStatistics& s) { return cell(s.p_5_lost_given_24, "%.3f"); }},
        {"mean RSSI_2.4 \u2212 RSSI_5 [dB]", [&](const SurveyRadioStatistics& s) { return cell(s.mean_difference_db, "%.2f"); }},
        {"sd of the difference [dB]", [&](const SurveyRadioStatistics& s) { return cell(s.sd_difference_db, "%.2f"); }},
        {"normal-fit R\u00b2 (AP with most pairs)", [&](const SurveyRadioStatistics& s) { return cell(s.fit_r2, "%.3f"); }},
    };
    std::ostringstream html;
    html << "<div id=\"fig-table-radio-statistics\"><table><thead><tr><th>statistic</th>";
    for (const auto& [label, stats] : columns) html << "<th class=\"num\">" << HtmlEscape(label) << "</th>";
    html << "</tr></thead><tbody>";
    for (const auto& [name, value] : rows) {
      html << "<tr><td>" << HtmlEscape(name) << "</td>";
      for (const auto& [label, stats] : columns) html << "<td class=\"num\">" << HtmlEscape(value(*stats)) << "</td>";
      html << "</tr>";
    }
    html << "</tbody></table><div class=\"tablecaption\"><b>fig-table-radio-statistics.</b> " << HtmlEscape(FigureCaption("table-radio-statistics"));
    if (r.real.empty()) html << " No real survey was given: run <code>auf study radio --from RUN</code> with an imported run to add one.";
    html << "</div></div>\n";
    sink.AddHtml("table-radio-statistics", html.str());
  }

  // (d) The corridor again, days later.
  {
    ChartSpec spec;
    const std::string later = "day " + std::to_string(c.later_day);
    spec.title = "The corridor path on day 0 and " + later;
    spec.x.min = 0.0;
    spec.x.max = c.distance_m.empty() ? 1.0 : c.distance_m.back();
    spec.x.label = "Distance along the path [m]";
    spec.y.label = "RSSI [dBm]";
    spec.width_px = 640;
    spec.height_px = 380;
    // Per band: day 0 solid, the later day dashed in the same colour.
    for (const auto& [band, name, first, second] :
         {std::tuple{Band::k2G4, "2.4 GHz", &c.rssi_24, &c.rssi_24_later}, {Band::k5G, "5 GHz", &c.rssi_5, &c.rssi_5_later}}) {
      Series day0 = BandSeries(SeriesKind::kLine, band, c.distance_m, *first);
      day0.label = std::string(name) + ", day 0";
      Series day_later = day0;
      day_later.label = std::string(name) + ", " + later;
      day_later.y = *second;
      day_later.dashed = true;
      spec.series.push_back(day0);
      spec.series.push_back(day_later);
    }
    spec.annotations = {{0.02, 0.96, "shift " + Format("%+.1f", c.day_shift_db_24) + " / " + Format("%+.1f", c.day_shift_db_5) + " dB, residual " + Format("%.2f", c.day_shift_residual_db) + " dB"}};
    sink.Add("day-shift", {FigureSink::Chart("day shift", "day-shift", spec)},
             "Shift = median day-to-day difference per band; residual = 1.4826 MAD of the differences after removing it.");
  }

  // (e) Heatmaps of one AP and sojourn vs moving.
  const HeatmapResult& h = r.heatmap;
  if (const StoredFloor* floor = FindFloor(floors, r.heatmap_floor); floor && !floor->map.empty()) {
    const std::pair<const char*, const std::vector<double>*> surveys[3] = {
        {"heatmap-sojourn-9s", &h.sojourn_9s}, {"heatmap-sojourn-3s", &h.sojourn_3s}, {"heatmap-moving", &h.moving}};
    const char* titles[3] = {"9 s sojourn", "3 s sojourn", "moving at 0.5 m/s"};
    for (int k = 0; k < 3; ++k) {
      ScalarField field{h.grid, *surveys[k].second};
      render::MapViewSpec spec;
      spec.title = h.ap_name + " (" + std::string(BandName(h.band)) + " GHz), " + titles[k];
      spec.map = &floor->map;
      spec.width_px = 620;
      const Point2d lo = h.grid.origin_m - Point2d(2, 2);
      const Point2d hi = h.grid.origin_m + Point2d(h.grid.width_cells, h.grid.height_cells) * h.grid.resolution_m + Point2d(2, 2);
      spec.view_m = std::make_pair(lo, hi);
      spec.field = render::MapField{&field};
      Panel panel;
      panel.label = titles[k];
      panel.file_stem = surveys[k].first;
      panel.image = render::RenderMapView(spec);
      sink.Add(surveys[k].first, {panel}, "Fixed colour scale \u2212100 to \u221230 dBm; cells of " + Format("%.1f", h.grid.resolution_m) + " m; white cells got no reading.");
    }
    ChartSpec scatter;
    scatter.title = "Sojourn vs moving, " + h.ap_name;
    scatter.x.label = "RSSI, 9 s sojourn [dBm]";
    scatter.y.label = "RSSI, moving [dBm]";
    scatter.x.min = scatter.y.min = -100.0;
    scatter.x.max = scatter.y.max = -20.0;
    scatter.width_px = 480;
    scatter.height_px = 440;
    Series points;
    points.kind = SeriesKind::kScatter;
    points.label = "grid cells";
    points.opacity = 0.75;
    points.x = h.sojourn_9s;
    points.y = h.moving;
    Series diagonal;
    diagonal.label = "y = x";
    diagonal.x = {-100, -20};
    diagonal.y = {-100, -20};
    diagonal.dashed = true;
    diagonal.line_width_px = 1.2;
    diagonal.color = render::Rgba{80, 80, 80, 255};
    scatter.series = {points, diagonal};
    scatter.annotations = {{0.02, 0.96, "r = " + Format("%.3f", h.sojourn_vs_moving_r)},
                           {0.02, 0.89, "mean |diff| " + Format("%.2f", h.sojourn_vs_moving_mean_abs_db) + " dB"}};
    sink.Add("sojourn-vs-moving", {FigureSink::Chart("sojourn vs moving", "sojourn-vs-moving", scatter)});
  }
}

}  // namespace auf::reports::detail
