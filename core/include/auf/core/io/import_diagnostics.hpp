#pragma once
/// \file
/// What an import skipped and excluded, for the report and the command's summary.
///
/// Every reader of real logs takes an `ImportPolicy`. Under `strict` the first malformed row
/// throws its InputError (`file:line: field 'name' = value: rule`); otherwise the row is skipped
/// and counted here with its message, and the import goes on. Cleaning and format rules that drop
/// whole readings or scans on purpose (a phone's randomised MAC, a cached Android entry, a
/// Bluetooth row of a WiGLE export) count them under a named reason in `excluded`.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "auf/core/error.hpp"

namespace auf {

struct ImportDiagnostics {
  /// Messages kept in full; further skipped rows are only counted.
  static constexpr std::size_t kKeptMessages = 20;

  std::size_t rows_read = 0;     ///< Data rows (or lines) the readers looked at.
  std::size_t rows_skipped = 0;  ///< Malformed rows skipped (lenient mode).
  std::vector<std::string> skipped_messages;  ///< The first kKeptMessages of them.
  /// Reason -> count, e.g. "locally_administered_bssid.readings" -> 120.
  std::map<std::string, std::size_t> excluded;

  void Skip(const InputError& error);
  void Exclude(const std::string& reason, std::size_t count = 1);
  void Merge(const ImportDiagnostics& other);
  /// A few lines for a terminal: rows read and skipped, the first messages, each exclusion.
  std::string Summary() const;
};

/// How a reader treats a malformed row.
struct ImportPolicy {
  bool strict = true;                        ///< Throw on the first malformed row.
  ImportDiagnostics* diagnostics = nullptr;  ///< Where skipped rows are counted (may be null).

  /// Runs `parse_row`; a thrown InputError is rethrown under `strict`, else counted and false.
  template <typename F>
  bool Row(F&& parse_row) const {
    if (diagnostics) ++diagnostics->rows_read;
    try {
      parse_row();
      return true;
    } catch (const InputError& error) {
      if (strict) throw;
      if (diagnostics) diagnostics->Skip(error);
      return false;
    }
  }
  void Exclude(const std::string& reason, std::size_t count = 1) const {
    if (diagnostics && count > 0) diagnostics->Exclude(reason, count);
  }
};

}  // namespace auf
