#pragma once
/// \file
/// The jobs behind the `auf` commands, composed from core and robot. Each writes one run folder
/// atomically (RunWriter) and returns where it went.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "auf/core/intake/bssid_pairing.hpp"
#include "auf/core/intake/scan_cleaning.hpp"
#include "auf/core/io/dataset_formats.hpp"
#include "auf/core/logging.hpp"
#include "auf/core/scenario.hpp"
#include "auf/core/types/survey.hpp"

namespace auf::gui {

/// Which stages a scenario run executes (later issues add survey, recovery, localization).
struct ScenarioStages {
  bool radio_study = true;  ///< The paper's radio studies on the generated floors.
  /// Laser map discovery on the generated floors (about 1-1.5 min of computing per default
  /// floor), scored against their rasters: the discovery.* metrics and the laser map panels of
  /// fig-map-raw. Opt-in while its maps miss issue 5's targets; the segmentation uses the raster.
  bool discovery = false;
  /// Signal recovery on the generated floors (recovery_stage.hpp: the AuF survey of the corridors
  /// and squares with stages a-d and the resurvey, the baseline survey, the maintenance days; all
  /// scored against the radio world): opt-in until its quality on the simulated world meets
  /// issue 7's targets and its time fits the demo.
  bool recovery = false;
  /// With recovery: the maintenance re-surveys after day 0, each recovering from the previous.
  std::vector<int> maintenance_days = {3, 6, 9, 12};
  /// Imported run folders whose surveys are analysed beside the simulated ones (--from).
  std::vector<std::filesystem::path> real_runs;
};

/// Runs a scenario into `out_dir`: floors (generated or loaded), APs, and the chosen stages.
/// `scenario_file` (may be empty for the embedded default) is hashed into the manifest.
/// \throws auf::Error subclasses on bad input or I/O; nothing is left under `out_dir` then.
std::filesystem::path RunScenario(const ScenarioParams& params, const std::filesystem::path& out_dir,
                                  const std::filesystem::path& scenario_file,
                                  const ProgressHooks& hooks = {}, const ScenarioStages& stages = {});

/// Input of `auf import`: the format, its files, and how to clean, pair and process them.
struct ImportRequest {
  /// scanlog, auf-wide, wigle, wide (UJIIndoorLoc / DSI / SODIndoorLoc), uji-lib, um-dsi, msft,
  /// auf-export (a folder written by `auf export --format csv`), or ros-map (a map alone).
  std::string format;
  std::vector<std::filesystem::path> scans;  ///< Survey files or folders, appended in order.
  std::vector<std::filesystem::path> tests;  ///< Test sets, each localized on the survey's maps.
  std::filesystem::path ap_list;             ///< auf-wide: the AP list (AP.txt).
  std::filesystem::path ap_table;            ///< scanlog: AP table CSV naming BSSIDs' APs.
  std::filesystem::path pairs;               ///< A pair table CSV (bssid_24/bssid_5, ...).
  std::filesystem::path map;                 ///< ROS map YAML of the floor (required for ros-map).
  std::filesystem::path poses;               ///< A trajectory joined to the scans by time.
  TrajectoryFormat pose_format = TrajectoryFormat::kCsv;
  /// Scan time stamps lag the measurement by this: each scan takes the pose at t - latency, from
  /// `poses`, or without it from the log's own poses (a phone whose WiFi results arrive late).
  double pose_latency_s = 0.0;
  std::string uji_set = "trn01";             ///< uji-lib: the survey set of each month folder...
  std::string uji_test_set = "tst01";        ///< ...and the test set of each test folder.
  std::string floor = "F1";                  ///< Floor name when the format has no floors.
  int day = 0;                               ///< Survey day.
  SurveyMethod method = SurveyMethod::kUnspecified;
  bool strict = false;                       ///< Reject a file on its first malformed row.
  bool recover = true;                       ///< Recovery, GP maps and localization after import.
  /// The particle filter's walking speed for the test walks (spread: the same, from standing to
  /// twice it); 0 keeps the pedestrian default (1.2 +- 0.4 m/s). A robot's walk: about 0.45.
  double walk_speed_mps = 0.0;
  /// The particle filter follows the test logs' own displacements between scans (a robot's
  /// logged poses, standing in for its odometry) instead of a walking model.
  bool pf_odometry = false;
  /// Each test walk's phone offset is estimated from the walk and taken off its readings
  /// (LocalizerParams::calibrate_walk_offset): for test walks by another phone than the survey's.
  bool calibrate_walks = false;
  /// A weak fill where the band's GP says the AP is heard keeps no value
  /// (SignalRecoveryParams::weak_in_range); off: the paper's "both lost: -100 dBm".
  bool weak_in_range = false;
  CleaningParams cleaning;
  PairingParams pairing;
};

/// Imports real logs into a run folder: reads the format (malformed rows skipped and counted
/// unless `strict`), cleans, pairs BSSIDs, stores the surveys per floor, then (with `recover`)
/// runs recovery, the GP maps and the localization of the test sets, and writes the report.
/// studies/import.json and floors/F_pairs.csv say what was read, excluded and paired.
/// \throws auf::Error subclasses; nothing is left under `out_dir` then.
std::filesystem::path RunImport(const ImportRequest& request, const std::filesystem::path& out_dir,
                                const ProgressHooks& hooks = {});

/// `auf pairs`: the pair table of a log's radios, from their BSSIDs alone (a format's own pairing
/// is undone first) and the pair table, if given; the formats and inputs are those of `auf import`.
std::string PairsTable(const ImportRequest& request);

/// `auf export RUN --format csv|json|geojson --out DIR`: the run's fingerprint databases and GP
/// maps per location or grid point, AP and band (value, provenance; mean, variance), the AP
/// tables, and (geojson) the grid points and locations in the map frame. The csv folder imports
/// back (`auf import auf-export DIR`) with identical values. \returns the files written.
std::vector<std::filesystem::path> ExportRun(const std::filesystem::path& run_dir, const std::string& format,
                                             const std::filesystem::path& out_dir);

/// Writes the report of an existing run folder (default `RUN/report.html`, figures beside it).
/// \returns the HTML path. \throws IoError, InputError.
std::filesystem::path ReportRun(const std::filesystem::path& run_dir,
                                const std::filesystem::path& html_path = {});

/// `auf compare`: writes OUT_DIR/compare.html (self-contained) and OUT_DIR/compare_metrics.csv.
/// \returns the HTML path. \throws ConfigError (fewer than two runs), IoError, InputError.
std::filesystem::path CompareRunFolders(const std::vector<std::filesystem::path>& run_dirs,
                                        const std::filesystem::path& out_dir);

/// A human-readable summary of a run folder (for `auf info`). \throws IoError, InputError.
std::string DescribeRun(const std::filesystem::path& run_dir);

}  // namespace auf::gui
