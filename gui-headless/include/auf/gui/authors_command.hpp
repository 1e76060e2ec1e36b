#pragma once
/// \file
/// `auf recover-authors SITE_DIR --ap-list AP.txt`: auf's signal recovery on the AuF authors'
/// own raw robot survey (resurveyed/survey0.csv of a site of ../shared/data/wifi/auf_sldai_robot),
/// compared with the authors' outputs for it: abnormal flags against outlier0.csv, recovered
/// lost readings against recover0.csv, and the GP map at candidate.csv against
/// fingerprint_map/recover0_mean.csv (RMSE per AP).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "auf/core/recovery/signal_recovery.hpp"

namespace auf::gui {

struct AuthorsComparisonRequest {
  std::filesystem::path site_dir;   ///< resurveyed/, fingerprint_map/, candidate.csv.
  std::filesystem::path ap_list;    ///< AP.txt: 2N BSSIDs in column order.
  recovery::SignalRecoveryParams params;
};

/// \throws IoError, InputError naming the file and field.
nlohmann::json CompareWithAuthors(const AuthorsComparisonRequest& request);

}  // namespace auf::gui
