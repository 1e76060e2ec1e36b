#include "auf/gui/image_diff_command.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <set>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/reports/image_diff_report.hpp"
#include "io_util.hpp"

namespace auf::gui {

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code = kImagesSame;
  bool size_mismatch = false;
  std::string detail;
  render::ImageDiffResult result;
};

bool WithinTolerance(const ImageDiffRequest& request, const render::ImageDiffResult& result) {
  if (request.max_diff_ratio) return result.different_ratio() <= *request.max_diff_ratio;
  return result.different_pixels <= request.max_diff_pixels.value_or(0);
}

std::string Counts(const render::ImageDiffResult& r) {
  char text[200];
  std::snprintf(text, sizeof(text), "%zu of %zu pixels different (%.4f %%), %zu anti-aliased, mean |diff| %.3f",
                r.different_pixels, r.total_pixels, 100.0 * r.different_ratio(), r.anti_aliased_pixels,
                r.mean_abs_difference);
  return text;
}

Outcome Compare(const ImageDiffRequest& request, const std::string& expected_png,
                const std::string& actual_png, const std::string& expected_label,
                const std::string& actual_label) {
  Outcome outcome;
  try {
    const render::Image expected = render::DecodePng(expected_png, expected_label);
    const render::Image actual = render::DecodePng(actual_png, actual_label);
    if (expected.width_px != actual.width_px || expected.height_px != actual.height_px) {
      outcome.code = kImagesUnreadable;
      outcome.size_mismatch = true;
      outcome.detail = "size mismatch: " + expected_label + " is " + std::to_string(expected.width_px) +
                       " x " + std::to_string(expected.height_px) + " px, " + actual_label + " is " +
                       std::to_string(actual.width_px) + " x " + std::to_string(actual.height_px) + " px";
      return outcome;
    }
    outcome.result = render::DiffImages(expected, actual, request.options);
  } catch (const InputError& e) {
    outcome.code = kImagesUnreadable;
    outcome.detail = e.what();
    return outcome;
  }
  outcome.detail = Counts(outcome.result);
  outcome.code = WithinTolerance(request, outcome.result) ? kImagesSame : kImagesDifferent;
  return outcome;
}

std::set<std::string> PngsUnder(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".png") {
      names.insert(fs::relative(entry.path(), dir).generic_string());
    }
  }
  return names;
}

int CompareFiles(const ImageDiffRequest& request, std::ostream& out, std::ostream& err) {
  std::string expected, actual;
  try {
    expected = ReadBinaryFile(request.expected);
    actual = ReadBinaryFile(request.actual);
  } catch (const IoError& e) {
    err << "auf image-diff: " << e.what() << "\n";
    return kImagesUnreadable;
  }
  const Outcome outcome = Compare(request, expected, actual, request.expected.string(), request.actual.string());
  if (outcome.code == kImagesUnreadable) {
    err << "auf image-diff: " << outcome.detail << "\n";
    return outcome.code;
  }
  if (!request.diff.empty()) WriteFileAtomically(request.diff, render::EncodePng(outcome.result.diff));
  out << (outcome.code == kImagesSame ? "same" : "different") << ": " << outcome.detail << "\n";
  return outcome.code;
}

int CompareFolders(const ImageDiffRequest& request, std::ostream& out, std::ostream& err) {
  const std::set<std::string> expected = PngsUnder(request.expected);
  const std::set<std::string> actual = PngsUnder(request.actual);
  std::set<std::string> all = expected;
  all.insert(actual.begin(), actual.end());
  std::vector<reports::ImageDiffEntry> entries;
  int code = kImagesSame;
  std::size_t updated = 0;
  for (const std::string& name : all) {
    reports::ImageDiffEntry entry;
    entry.name = name;
    const bool has_expected = expected.count(name) > 0, has_actual = actual.count(name) > 0;
    std::string expected_png, actual_png;
    if (has_expected) expected_png = ReadBinaryFile(request.expected / name);
    if (has_actual) actual_png = ReadBinaryFile(request.actual / name);
    int entry_code = kImagesSame;
    if (!has_actual) {
      entry.status = "missing";
      entry.detail = "no actual image (the baseline is kept)";
      entry.expected_png = expected_png;
      entry_code = kImagesDifferent;
    } else if (!has_expected) {
      entry.status = "new";
      entry.detail = "no baseline yet";
      entry.actual_png = actual_png;
      entry_code = kImagesDifferent;
    } else {
      const Outcome outcome = Compare(request, expected_png, actual_png, (request.expected / name).string(),
                                      (request.actual / name).string());
      entry.detail = outcome.detail;
      entry_code = outcome.code;
      entry.status = outcome.code == kImagesSame ? "same"
                     : outcome.code == kImagesDifferent ? "different"
                     : outcome.size_mismatch ? "size mismatch" : "unreadable";
      if (outcome.code != kImagesSame) {
        entry.expected_png = expected_png;
        entry.actual_png = actual_png;
        if (outcome.code == kImagesDifferent) entry.diff_png = render::EncodePng(outcome.result.diff);
      }
    }
    if (request.update && has_actual && entry_code != kImagesSame) {
      WriteFileAtomically(request.expected / name, actual_png);
      entry.detail += " (baseline updated)";
      ++updated;
      entry_code = kImagesSame;
    }
    out << entry.status << ": " << name << (entry.detail.empty() ? "" : " (" + entry.detail + ")") << "\n";
    code = std::max(code, entry_code);
    entries.push_back(std::move(entry));
  }
  std::stable_partition(entries.begin(), entries.end(),
                        [](const reports::ImageDiffEntry& e) { return e.status != "same"; });
  const fs::path summary = request.diff.empty() ? fs::path("image-diff-report.html") : request.diff;
  WriteFileAtomically(summary, reports::ImageDiffSummaryHtml(request.expected.string(), request.actual.string(), entries));
  out << entries.size() << " images compared, " << updated << " baselines updated; summary: " << summary.string() << "\n";
  if (entries.empty()) {
    err << "auf image-diff: no PNG files under " << request.expected.string() << " or " << request.actual.string() << "\n";
    return kImagesUnreadable;
  }
  return code;
}

}  // namespace

int RunImageDiff(const ImageDiffRequest& request, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  const bool expected_dir = fs::is_directory(request.expected, ec);
  const bool actual_dir = fs::is_directory(request.actual, ec);
  if (expected_dir != actual_dir) {
    err << "auf image-diff: give two PNG files or two folders (" << request.expected.string() << ", "
        << request.actual.string() << ")\n";
    return kImagesUnreadable;
  }
  if (request.update && !expected_dir) {
    err << "auf image-diff: --update works on folders only\n";
    return kImagesUnreadable;
  }
  return expected_dir ? CompareFolders(request, out, err) : CompareFiles(request, out, err);
}

}  // namespace auf::gui
