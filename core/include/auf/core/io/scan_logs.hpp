#pragma once
/// \file
/// Scan-log formats.
///
/// **Long scan-log CSV** (auf's own; one row per reading). A header names the columns, in any
/// order; lines starting with '#' are comments.
///
/// | column     | required | meaning |
/// |------------|----------|---------|
/// | `t_s`      | yes      | scan time, seconds (any epoch) |
/// | `x_m`,`y_m`| yes      | logged position in the map frame, metres |
/// | `bssid`    | yes      | `aa:bb:cc:dd:ee:ff` |
/// | `band` or `freq_mhz` | one of them | `2.4` / `5`, or the channel frequency in MHz |
/// | `rssi_dbm` | yes      | reading in dBm within [-127, 0]; **empty = lost** (not heard) |
/// | `yaw_rad`  | no       | logged heading |
/// | `scan_id`  | no       | groups rows into scans; without it, consecutive rows with equal (t_s, x_m, y_m) form a scan |
/// | `ssid`     | no       | network name (RFC 4180 quoting allowed) |
///
/// **AuF wide CSV** (the AuF authors' robot surveys): no header; columns t (unix s), x, y (m),
/// then one 2.4 GHz column per AP, then one 5 GHz column per AP, in dBm, `-100` = not heard. A
/// separate AP list file gives the 2N BSSIDs in column order (one per line, optionally quoted
/// and comma-terminated); AP i is the pair (line i, line N + i).
///
/// **AP table CSV**: `name,ssid,bssid_24,bssid_5,x_m,y_m` with a header; empty = absent.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "auf/core/io/import_diagnostics.hpp"
#include "auf/core/types/access_point.hpp"
#include "auf/core/types/scan.hpp"

namespace auf {

/// Scans with the APs they refer to.
struct ScanLog {
  ApTable aps;
  std::vector<Scan> scans;  ///< Sorted by t_s (stable).
  std::size_t readings_lost = 0;  ///< Readings with no value (explicitly lost).
  /// Per scan, the floor the dataset gives it ("3", "B0F1"); empty when the format has none.
  std::vector<std::string> floor_of_scan;
  /// False when the dataset names radios by anonymous ids: their BSSIDs are then auf's stand-ins
  /// (StandInBssid) and MAC rules (pairing, locally-administered exclusion) do not apply.
  bool real_bssids = true;
  /// False when the dataset does not say a radio's band: every radio is then taken as 2.4 GHz
  /// until a pair table says otherwise.
  bool bands_known = true;
};

/// The stand-in BSSID of a radio a dataset knows only by an id: `02:af:` + the 32-bit index, a
/// locally administered address no vendor assigns.
Bssid StandInBssid(std::uint32_t index);

/// Sorts by t_s (stable), keeping floor_of_scan aligned.
void SortScanLog(ScanLog* log);

/// Options of the long-format reader.
struct ScanLogReadOptions {
  /// Known APs (e.g. from an AP table or a pair table); a BSSID found in it gets that AP's index
  /// and band. Other BSSIDs become new single-band APs named after the BSSID.
  ApTable known_aps;
  /// Malformed rows: thrown (strict, the default) or skipped and counted.
  ImportPolicy policy;
};

/// Reads a long scan-log CSV. \throws IoError, InputError (file:line: field ...).
ScanLog ReadScanLogCsv(const std::filesystem::path& path, const ScanLogReadOptions& options = {});
/// Same from text; `label` names the source in messages.
ScanLog ParseScanLogCsv(std::string text, const std::string& label,
                        const ScanLogReadOptions& options = {});
/// Writes the long format with every column; a round trip through ParseScanLogCsv with
/// `known_aps = aps` gives the same scans. \pre every reading's AP has a BSSID on its band.
void WriteScanLogCsv(std::ostream& out, const std::vector<Scan>& scans, const ApTable& aps);

/// Reads an AuF AP list file: 2N BSSIDs. \throws IoError, InputError.
std::vector<Bssid> ReadAufApList(const std::filesystem::path& path);
/// Reads an AuF wide CSV with its AP list. \throws IoError, InputError.
ScanLog ReadAufWideCsv(const std::filesystem::path& csv_path,
                       const std::filesystem::path& ap_list_path, const ImportPolicy& policy = {});
/// Same from text with given BSSIDs (2N, in column order).
ScanLog ParseAufWideCsv(std::string text, const std::string& label,
                        const std::vector<Bssid>& bssids_in_column_order,
                        const ImportPolicy& policy = {});

/// AP table CSV. \throws IoError, InputError.
ApTable ReadApTableCsv(const std::filesystem::path& path);
ApTable ParseApTableCsv(std::string text, const std::string& label);
void WriteApTableCsv(std::ostream& out, const ApTable& aps);

}  // namespace auf
