#pragma once
/// \file
/// `auf recover-peer DATA_DIR --out OUT_DIR`: signal recovery and the GP map (stages a-d) on the
/// scikit-learn peer's input files, with its output files, timings and, where the generator's
/// truth is present, the same quality figures, so the two run side by side on the same data.

#include <filesystem>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "auf/core/recovery/signal_recovery.hpp"

namespace auf::gui {

struct PeerRecoverRequest {
  std::filesystem::path data_dir;          ///< scans.csv, floor.json, optional prev_scans.csv, truth*.csv.
  std::optional<std::filesystem::path> out_dir;  ///< Outputs written here when set.
  bool use_previous = true;                ///< Read prev_scans.csv when present.
  /// The peer's rule for lost readings: every one recovered, however weak, so that both score
  /// the same readings.
  recovery::SignalRecoveryParams params = [] {
    recovery::SignalRecoveryParams p;
    p.lost.too_weak_below_dbm = -std::numeric_limits<double>::infinity();
    return p;
  }();
};

struct PeerRecoverResult {
  recovery::SignalRecoveryResult recovery;
  nlohmann::json timings;                  ///< Seconds per stage (wall) and the thread count.
  std::optional<nlohmann::json> quality;   ///< With truth.csv and truth_grid.csv.
};

PeerRecoverResult RunPeerRecover(const PeerRecoverRequest& request);

}  // namespace auf::gui
