#pragma once
/// \file
/// `auf recover-authors SITE_DIR --ap-list AP.txt`: auf's signal recovery on the AuF authors'
/// own raw robot survey (resurveyed/survey0.csv of a site of ../shared/data/wifi/auf_sldai_robot),
/// compared with the authors' outputs for it: abnormal flags against outlier0.csv, recovered
/// lost readings against recover0.csv, and the GP map at candidate.csv against
/// fingerprint_map/recover0_mean.csv (RMSE per AP).

#include <filesystem>
#include <limits>
#include <vector>

#include <nlohmann/json.hpp>

#include "auf/core/localization/particle_filter.hpp"
#include "auf/core/recovery/signal_recovery.hpp"

namespace auf::gui {

struct AuthorsComparisonRequest {
  std::filesystem::path site_dir;   ///< resurveyed/, fingerprint_map/, candidate.csv.
  std::filesystem::path ap_list;    ///< AP.txt: 2N BSSIDs in column order.
  /// The authors' rule for lost readings: every one recovered, however weak (their recover0.csv
  /// keeps values below -88 dBm), so that the recovered values compare one for one.
  recovery::SignalRecoveryParams params = [] {
    recovery::SignalRecoveryParams p;
    p.lost.too_weak_below_dbm = -std::numeric_limits<double>::infinity();
    return p;
  }();
  /// The test walk's localization (test/survey0.csv against the maps of the raw, lost-recovered,
  /// abnormal-recovered and sojourn databases); the particle filter's walking speed is the test
  /// walk's (the authors' robot drove at about 0.45 m/s, standing in between).
  double walk_speed_mps = 0.45;
  /// The particle filter follows the test walk's logged displacements between scans (the
  /// robot's odometry, which the authors' particle_fusion fuses) instead of the walking model.
  bool pf_odometry = false;
  /// The particle filter's other settings (its walking speed and spread come from walk_speed_mps).
  localization::ParticleFilterParams pf;
  /// The survey's readings were measured this long before their time stamps (the authors' phone
  /// delivers a scan about 5 s late): each takes the log's own pose at t - latency for recovery
  /// and the maps. The test walk keeps its logged poses, the truth the authors scored against.
  double pose_latency_s = 0.0;
};

/// \throws IoError, InputError naming the file and field. The result's "map_values" holds both
/// maps' means, all APs and bands pooled, where either is above -90 dBm (for the scatter);
/// "localization" auf's error statistics per database and algorithm beside the authors' own
/// (local_result/, where they have the database), "localization_errors" auf's error per scan.
nlohmann::json CompareWithAuthors(const AuthorsComparisonRequest& request);

/// `--out RUN`: the comparison of every site as a run folder with its report (the section on the
/// authors' surveys): studies/authors.json, the error samples and localization.SITE.DB.ALGO.*
/// metrics of the test walk, metrics authors.SITE.{scans, abnormal_auf,
/// abnormal_authors, abnormal_both, lost_recovered_auf, lost_recovered_authors,
/// lost_rmse_vs_authors_db, map_rmse_vs_authors_db}, and the input files hashed in the manifest.
/// \throws as CompareWithAuthors; nothing is left under `out_dir` then.
std::filesystem::path WriteAuthorsRun(const std::vector<AuthorsComparisonRequest>& sites, const std::filesystem::path& out_dir);

}  // namespace auf::gui
