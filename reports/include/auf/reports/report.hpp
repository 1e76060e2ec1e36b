#pragma once
/// \file
/// The run report: one self-contained HTML file (images embedded as base64 PNG, CSS inline, no
/// request of any kind) plus the same figures as PNG files, in the paper's section order.
/// Every figure or table has a stable element id `fig-NAME`; a stage that has not run says so in
/// plain words under its id, never with a placeholder picture or a made-up number.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "auf/core/store/run_store.hpp"

namespace auf::reports {

/// Every figure id a report knows, in the paper's order (without the "fig-" prefix).
const std::vector<std::string>& KnownFigureIds();
/// The caption of a known figure id (empty for an unknown id).
std::string FigureCaption(const std::string& id);

struct BuiltReport {
  std::string html;
  /// File name (e.g. "floor-plan-3F.png", "band-traces.svg") -> bytes; the HTML embeds the PNGs.
  std::map<std::string, std::string> figure_files;
  /// Figure id -> its panels (label, PNG bytes), for side-by-side comparisons.
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> panels_by_id;
  /// Figure ids rendered from data, and those reported as not run.
  std::vector<std::string> rendered_ids, not_run_ids;
};

/// Builds the report of an open run folder. \throws IoError, InputError on a broken run.
BuiltReport BuildRunReport(const RunFolder& run);

/// Builds the report and writes `html_path` and `figures/*.png` beside it (each atomically).
/// \returns the report. \throws IoError.
BuiltReport WriteRunReport(const RunFolder& run, const std::filesystem::path& html_path);

}  // namespace auf::reports
