#include "auf/reports/compare.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/render/chart.hpp"
#include "auf/render/ticks.hpp"
#include "auf/reports/html.hpp"
#include "auf/reports/report.hpp"

namespace auf::reports {

namespace {

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: #222; margin: 0; background: #fafafa; }
main { max-width: 1400px; margin: 0 auto; padding: 24px 32px 64px; background: #fff; }
h1 { font-size: 26px; } h2 { font-size: 20px; margin-top: 36px; border-bottom: 2px solid #0072b2; padding-bottom: 4px; }
table { border-collapse: collapse; font-size: 13.5px; } th, td { padding: 4px 10px; border-bottom: 1px solid #e2e2e2; }
th { background: #f2f6fa; text-align: left; } td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
td.up { color: #b72020; } td.down { color: #005ebe; }
.row { display: grid; gap: 12px; margin: 14px 0 26px; } .row img { max-width: 100%; border: 1px solid #e3e3e3; }
.row .cell { font-size: 13px; color: #444; } .missing { color: #888; font-style: italic; padding: 20px 0; }
.toggle { margin: 10px 0; font-size: 14px; }
#changed-only:checked ~ table.metrics tr.same { display: none; }
.note { color: #666; font-size: 14px; }
)css";

std::string Number(double v) {
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

std::string Metres(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << v;
  return out.str();
}

}  // namespace

Comparison CompareRuns(const std::vector<ComparedRun>& runs) {
  if (runs.size() < 2) throw ConfigError("compare: give at least two run folders");
  Comparison comparison;
  std::vector<BuiltReport> reports;
  for (const ComparedRun& r : runs) reports.push_back(BuildRunReport(*r.run));

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>auf compare</title><style>"
       << kStyle << "</style></head><body><main>\n<h1>auf compare: " << runs.size() << " runs</h1>\n<table><tr><th>run</th><th>job</th><th>seed</th><th>program</th></tr>";
  for (const ComparedRun& r : runs) {
    const auto& m = r.run->manifest;
    html << "<tr><td><b>" << HtmlEscape(r.label) << "</b></td><td>" << HtmlEscape(m.value("job", "?"))
         << "</td><td>" << HtmlEscape(m.contains("seed") ? m["seed"].dump() : "\u2013") << "</td><td><code>"
         << HtmlEscape(m.contains("program") ? m["program"].value("git", "?") : "?") << "</code></td></tr>";
  }
  html << "</table>\n";

  // Metrics with deltas against the first run.
  std::set<std::string> keys;
  for (const ComparedRun& r : runs) {
    for (const auto& [key, value] : r.run->metrics.values()) keys.insert(key);
  }
  std::ostringstream csv;
  csv << "key";
  for (const ComparedRun& r : runs) csv << "," << r.label;
  for (std::size_t i = 1; i < runs.size(); ++i) csv << ",delta_" << runs[i].label << ",rel_delta_" << runs[i].label;
  csv << "\n";
  html << "<h2 id=\"metrics\">Metrics</h2>\n<input type=\"checkbox\" id=\"changed-only\">"
       << "<label class=\"toggle\" for=\"changed-only\"> show changed metrics only</label>\n"
       << "<table class=\"metrics\"><tr><th>metric</th>";
  for (const ComparedRun& r : runs) html << "<th class=\"num\">" << HtmlEscape(r.label) << "</th>";
  for (std::size_t i = 1; i < runs.size(); ++i) {
    html << "<th class=\"num\">\u0394 " << HtmlEscape(runs[i].label) << "</th><th class=\"num\">\u0394 %</th>";
  }
  html << "</tr>\n";
  for (const std::string& key : keys) {
    std::vector<std::optional<double>> values;
    for (const ComparedRun& r : runs) values.push_back(r.run->metrics.Get(key));
    // Equal within 1e-9 relative: summation order must not make a metric "changed".
    auto same = [](const std::optional<double>& a, const std::optional<double>& b) {
      if (!a || !b) return a.has_value() == b.has_value();
      return std::abs(*a - *b) <= 1e-9 * std::max({1.0, std::abs(*a), std::abs(*b)});
    };
    bool changed = false;
    for (const auto& v : values) changed = changed || !same(v, values[0]);
    ++comparison.compared_metrics;
    comparison.changed_metrics += changed ? 1 : 0;
    html << "<tr class=\"" << (changed ? "changed" : "same") << "\"><td><code>" << HtmlEscape(key) << "</code></td>";
    csv << key;
    for (const auto& v : values) {
      html << "<td class=\"num\">" << (v ? Number(*v) : "\u2013") << "</td>";
      csv << "," << (v ? Number(*v) : "");
    }
    for (std::size_t i = 1; i < values.size(); ++i) {
      if (values[0] && values[i]) {
        const double delta = same(values[0], values[i]) ? 0.0 : *values[i] - *values[0];
        const std::string cls = delta > 0 ? "up" : delta < 0 ? "down" : "";
        html << "<td class=\"num " << cls << "\">" << (delta > 0 ? "+" : "") << Number(delta) << "</td>";
        if (*values[0] != 0.0) {
          const double relative = 100.0 * delta / std::abs(*values[0]);
          html << "<td class=\"num " << cls << "\">" << (relative > 0 ? "+" : "") << Number(relative) << "</td>";
          csv << "," << Number(delta) << "," << Number(relative);
        } else {
          html << "<td class=\"num\">\u2013</td>";
          csv << "," << Number(delta) << ",";
        }
      } else {
        html << "<td class=\"num\">\u2013</td><td class=\"num\">\u2013</td>";
        csv << ",,";
      }
    }
    html << "</tr>\n";
    csv << "\n";
  }
  html << "</table>\n<p class=\"note\">" << comparison.changed_metrics << " of " << comparison.compared_metrics
       << " metrics differ from " << HtmlEscape(runs[0].label) << ". Keys under <code>compute.</code> are measured "
       << "times and differ between any two runs.</p>\n";

  // Localization CDFs of every run overlaid, one chart per (floor, database, algorithm), on
  // shared axes: errors from 0 to the largest of any run.
  html << "<h2 id=\"cdfs\">Localization error CDFs</h2>\n";
  std::vector<std::vector<ErrorSamples>> errors;
  std::vector<std::string> keys_in_order;
  double max_error_m = 0.0;
  for (const ComparedRun& r : runs) {
    errors.push_back(r.run->database->ReadErrorSamples());
    for (const ErrorSamples& g : errors.back()) {
      const std::string key = g.floor + "/" + g.database + "/" + g.algorithm;
      if (std::find(keys_in_order.begin(), keys_in_order.end(), key) == keys_in_order.end()) keys_in_order.push_back(key);
      for (double e : g.errors_m) max_error_m = std::max(max_error_m, e);
    }
  }
  if (keys_in_order.empty()) {
    html << "<p class=\"note\">No run in this comparison has localization results: localization has not run, "
         << "so there is no CDF to overlay.</p>\n";
  }
  for (const std::string& key : keys_in_order) {
    render::ChartSpec spec;
    spec.title = key;
    spec.x.label = "Error [m]";
    spec.y.label = "CDF";
    spec.x.min = 0.0;
    spec.x.max = render::NiceTicks(0.0, std::max(1.0, max_error_m)).hi;
    spec.y.min = 0.0;
    spec.y.max = 1.0;
    spec.width_px = 640;
    spec.height_px = 380;
    std::ostringstream stats;
    stats << "<table><tr><th>run</th><th class=\"num\">n</th><th class=\"num\">mean [m]</th><th class=\"num\">median [m]</th>"
          << "<th class=\"num\">p80 [m]</th><th class=\"num\">max [m]</th></tr>";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      for (const ErrorSamples& g : errors[i]) {
        if (g.floor + "/" + g.database + "/" + g.algorithm != key) continue;
        render::Series cdf = render::EmpiricalCdf(g.errors_m, runs[i].label);
        cdf.color = render::Categorical(i);
        spec.series.push_back(cdf);
        const double mean = g.errors_m.empty() ? 0.0 : std::accumulate(g.errors_m.begin(), g.errors_m.end(), 0.0) / g.errors_m.size();
        stats << "<tr><td>" << HtmlEscape(runs[i].label) << "</td><td class=\"num\">" << g.errors_m.size()
              << "</td><td class=\"num\">" << Metres(mean) << "</td><td class=\"num\">" << Metres(render::Percentile(g.errors_m, 50))
              << "</td><td class=\"num\">" << Metres(render::Percentile(g.errors_m, 80)) << "</td><td class=\"num\">"
              << Metres(*std::max_element(g.errors_m.begin(), g.errors_m.end())) << "</td></tr>";
      }
    }
    stats << "</table>";
    std::string id = "cdf-" + key;
    std::replace(id.begin(), id.end(), '/', '-');
    html << "<h3 id=\"" << HtmlEscape(id) << "\">" << HtmlEscape(key) << "</h3><img alt=\"" << HtmlEscape(key)
         << "\" src=\"" << DataUri("image/png", render::EncodePng(render::RenderChart(spec))) << "\">" << stats.str() << "\n";
  }

  // Figures side by side, in the paper's order.
  html << "<h2 id=\"figures\">Figures</h2>\n";
  const std::string columns = "repeat(" + std::to_string(runs.size()) + ", minmax(0, 1fr))";
  for (const std::string& id : KnownFigureIds()) {
    bool any = false;
    for (const BuiltReport& r : reports) any = any || r.panels_by_id.count(id) > 0;
    if (!any) continue;
    // Every panel label (e.g. each floor) gets its own row across the runs.
    std::vector<std::string> labels;
    for (const BuiltReport& r : reports) {
      const auto it = r.panels_by_id.find(id);
      if (it == r.panels_by_id.end()) continue;
      for (const auto& [label, png] : it->second) {
        if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
      }
    }
    html << "<h3 id=\"fig-" << HtmlEscape(id) << "\">fig-" << HtmlEscape(id) << "</h3><p class=\"note\">"
         << HtmlEscape(FigureCaption(id)) << "</p>\n";
    for (const std::string& label : labels) {
      html << "<div class=\"row\" style=\"grid-template-columns: " << columns << "\">";
      for (std::size_t i = 0; i < runs.size(); ++i) {
        html << "<div class=\"cell\"><b>" << HtmlEscape(runs[i].label) << "</b>: " << HtmlEscape(label) << "<br>";
        const auto it = reports[i].panels_by_id.find(id);
        const std::string* png = nullptr;
        if (it != reports[i].panels_by_id.end()) {
          for (const auto& [l, p] : it->second) {
            if (l == label) png = &p;
          }
        }
        if (png) {
          html << "<img alt=\"" << HtmlEscape(runs[i].label + " " + label) << "\" src=\"" << DataUri("image/png", *png) << "\">";
        } else {
          html << "<div class=\"missing\">not in this run</div>";
        }
        html << "</div>";
      }
      html << "</div>\n";
    }
  }
  html << "</main></body></html>\n";
  comparison.html = html.str();
  comparison.metrics_csv = csv.str();
  return comparison;
}

}  // namespace auf::reports
