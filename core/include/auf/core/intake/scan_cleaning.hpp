#pragma once
/// \file
/// Cleaning of imported scan logs before pairing and recovery. Every rule counts what it drops in
/// the ImportDiagnostics, under the reason names below, so the report can say so.

#include <cstddef>

#include "auf/core/io/import_diagnostics.hpp"
#include "auf/core/io/scan_logs.hpp"

namespace auf {

struct CleaningParams {
  /// Scans with the time stamp and position of an earlier scan are dropped
  /// ("duplicate_timestamp.scans"): loggers that write a scan twice. (Equal time stamps at
  /// different positions are kept: multi-device datasets such as UJIIndoorLoc have them.)
  bool drop_duplicate_timestamps = true;
  /// A radio's value repeated unchanged in this many consecutive scans while the device moved at
  /// least `stale_min_move_m` is a cached result (Android returns the last scan's entries): all but
  /// the first of the run are dropped ("stale_reading.readings"). 0 switches the rule off.
  /// Integer dBm values repeat by chance too (the AuF robot's survey, sd about 3 dB: 3 equal in a
  /// row dropped 15 % of its readings over 2 m); 4 over 3 m drops what a cache repeats.
  std::size_t stale_repeat_scans = 4;
  double stale_min_move_m = 3.0;
  /// Locally administered BSSIDs (bit 1 of the first octet) are phones' randomised MACs and
  /// hotspots, excluded ("locally_administered_bssid.radios" / ".readings"), unless the BSSID
  /// belongs to a vendor family: another BSSID of the log with the same octets 2-5 and a last
  /// octet within 16 (multi-SSID APs use such addresses). Only for real BSSIDs.
  bool exclude_locally_administered = true;
};

/// Applies the rules in place (radios left without readings are kept in the table).
void CleanScanLog(ScanLog* log, const CleaningParams& params, ImportDiagnostics* diagnostics);

}  // namespace auf
