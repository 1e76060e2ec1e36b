#pragma once
/// \file
/// The HTML summary of a folder image comparison: one row per failing image with expected,
/// actual and diff side by side (embedded), self-contained like every auf page.

#include <optional>
#include <string>
#include <vector>

namespace auf::reports {

struct ImageDiffEntry {
  std::string name;       ///< Relative path of the PNG.
  std::string status;     ///< "same", "different", "missing", "new", "unreadable", "size mismatch".
  std::string detail;     ///< Counts or the error message.
  std::optional<std::string> expected_png, actual_png, diff_png;  ///< Encoded images if any.
};

/// Self-contained HTML listing every entry, failures first with their images.
std::string ImageDiffSummaryHtml(const std::string& expected_dir, const std::string& actual_dir,
                                 const std::vector<ImageDiffEntry>& entries);

}  // namespace auf::reports
