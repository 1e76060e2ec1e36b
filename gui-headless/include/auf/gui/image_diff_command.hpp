#pragma once
/// \file
/// `auf image-diff`: image-regression checks for users' CI. Exit codes: 0 within tolerance,
/// 1 different (counts printed), 2 unreadable input or size mismatch (clear message).

#include <filesystem>
#include <iosfwd>
#include <optional>

#include "auf/render/image_diff.hpp"

namespace auf::gui {

struct ImageDiffRequest {
  std::filesystem::path expected, actual;  ///< Two PNG files, or two folders of PNGs.
  render::ImageDiffOptions options;
  std::optional<std::size_t> max_diff_pixels;  ///< Tolerated different pixels (default 0).
  std::optional<double> max_diff_ratio;        ///< Or tolerated share of pixels, [0, 1].
  std::filesystem::path diff;  ///< File mode: diff PNG to write; folder mode: HTML summary.
  bool update = false;         ///< Folder mode: overwrite failing/new baselines with actual.
};

inline constexpr int kImagesSame = 0;
inline constexpr int kImagesDifferent = 1;
inline constexpr int kImagesUnreadable = 2;

/// Runs the comparison, printing one line per image to `out` and problems to `err`.
int RunImageDiff(const ImageDiffRequest& request, std::ostream& out, std::ostream& err);

}  // namespace auf::gui
