#include "auf/reports/image_diff_report.hpp"

#include <sstream>

#include "auf/reports/html.hpp"

namespace auf::reports {

std::string ImageDiffSummaryHtml(const std::string& expected_dir, const std::string& actual_dir,
                                 const std::vector<ImageDiffEntry>& entries) {
  std::size_t failures = 0;
  for (const ImageDiffEntry& e : entries) failures += e.status == "same" ? 0 : 1;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>auf image-diff</title><style>"
       << "body{font-family:\"DejaVu Sans\",Arial,sans-serif;color:#222;margin:24px;}"
       << "table{border-collapse:collapse;font-size:14px;}td,th{padding:4px 10px;border-bottom:1px solid #ddd;text-align:left;}"
       << ".failure{margin:24px 0;border-top:2px solid #d55e00;padding-top:8px;}.panels{display:flex;gap:12px;flex-wrap:wrap;}"
       << ".panels div{font-size:13px;color:#555;}.panels img{max-width:360px;border:1px solid #ccc;display:block;}"
       << ".same{color:#009e73;}.bad{color:#d55e00;font-weight:bold;}</style></head><body>\n";
  html << "<h1>auf image-diff</h1><p>expected <code>" << HtmlEscape(expected_dir) << "</code>, actual <code>"
       << HtmlEscape(actual_dir) << "</code>: " << entries.size() << " image(s), " << failures
       << " failure(s).</p>\n<table><tr><th>image</th><th>status</th><th>detail</th></tr>";
  for (const ImageDiffEntry& e : entries) {
    html << "<tr><td><code>" << HtmlEscape(e.name) << "</code></td><td class=\""
         << (e.status == "same" ? "same" : "bad") << "\">" << HtmlEscape(e.status) << "</td><td>"
         << HtmlEscape(e.detail) << "</td></tr>";
  }
  html << "</table>\n";
  for (const ImageDiffEntry& e : entries) {
    if (e.status == "same") continue;
    html << "<div class=\"failure\"><h3><code>" << HtmlEscape(e.name) << "</code>: " << HtmlEscape(e.status)
         << "</h3><p>" << HtmlEscape(e.detail) << "</p><div class=\"panels\">";
    const std::pair<const char*, const std::optional<std::string>*> panels[] = {
        {"expected", &e.expected_png}, {"actual", &e.actual_png}, {"diff", &e.diff_png}};
    for (const auto& [title, png] : panels) {
      if (!*png) continue;
      html << "<div>" << title << "<img alt=\"" << title << "\" src=\"" << DataUri("image/png", **png) << "\"></div>";
    }
    html << "</div></div>\n";
  }
  html << "</body></html>\n";
  return html.str();
}

}  // namespace auf::reports
