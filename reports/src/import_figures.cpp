// fig-table-import: what `auf import` read, skipped, excluded and paired (studies/import.json).

#include <filesystem>
#include <sstream>

#include "auf/reports/html.hpp"
#include "report_parts.hpp"

namespace auf::reports::detail {

void AddImportFigures(const RunFolder& run, FigureSink& sink) {
  const std::filesystem::path path = run.dir / "studies" / "import.json";
  if (!std::filesystem::exists(path)) return;
  const nlohmann::json doc = ReadJsonFile(path);
  std::ostringstream html;
  auto row = [&](const std::string& what, const std::string& value) {
    html << "<tr><td>" << HtmlEscape(what) << "</td><td class=\"num\">" << HtmlEscape(value) << "</td></tr>";
  };
  auto count = [&](const char* key) { return doc.contains(key) ? std::to_string(doc[key].get<long long>()) : std::string("\u2013"); };
  html << "<div id=\"fig-table-import\"><table><thead><tr><th>import (" << HtmlEscape(doc.value("format", "?"))
       << ")</th><th class=\"num\">count</th></tr></thead><tbody>";
  row("rows read", count("rows_read"));
  row("malformed rows skipped", count("rows_skipped"));
  // (Bound first: items() of a temporary would dangle.)
  const nlohmann::json excluded = doc.value("excluded", nlohmann::json::object());
  const nlohmann::json by_rule = doc.value("pairs_by_rule", nlohmann::json::object());
  for (const auto& [reason, n] : excluded.items()) {
    row("excluded: " + reason, std::to_string(n.get<long long>()));
  }
  row("radios (BSSIDs) after cleaning", count("radios"));
  row("pairs into dual-band APs", count("pairs"));
  for (const auto& [rule, n] : by_rule.items()) {
    row("  pairs by " + rule, std::to_string(n.get<long long>()));
  }
  row("MAC-rule candidates / rejected by the scans", count("pair_candidates") + " / " + count("pairs_rejected_by_scans"));
  row("single-band APs (no lost-signal recovery)", count("single_band_aps"));
  for (const nlohmann::json& floor : doc.value("floors", nlohmann::json::array())) {
    std::string tests;
    for (const nlohmann::json& t : floor.value("tests", nlohmann::json::array())) {
      tests += (tests.empty() ? "" : ", ") + t.value("label", "?") + " " + std::to_string(t.value("scans", 0));
    }
    row("floor " + floor.value("name", "?") + ": survey scans" + (tests.empty() ? "" : " (test scans: " + tests + ")"),
        std::to_string(floor.value("scans", 0)));
  }
  html << "</tbody></table>";
  const auto messages = doc.value("skipped_messages", std::vector<std::string>());
  if (!messages.empty()) {
    html << "<p class=\"tablecaption\">First skipped rows:</p><pre>";
    for (const std::string& m : messages) html << HtmlEscape(m) << "\n";
    html << "</pre>";
  }
  html << "<p class=\"tablecaption\"><b>fig-table-import.</b> What the import read and what it left out, by rule: "
       << "malformed rows (file and line above), cleaning (duplicate time stamps, cached values repeated while moving, "
       << "locally administered MACs of phones and hotspots), the format's own rules, and radios heard too rarely to map. "
       << (doc.value("real_bssids", true) ? "BSSIDs were paired by the pair table first, then by vendor MAC rules confirmed by the scans "
                                            "(floors/pairs.csv lists every pair with its evidence). "
                                          : "The dataset names radios by anonymous ids, so only a pair table can pair them. ")
       << "An AP left single-band gets no lost-signal recovery.</p></div>\n";
  sink.AddHtml("table-import", html.str());
}

}  // namespace auf::reports::detail
