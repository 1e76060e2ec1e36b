#pragma once
/// \file
/// The jobs behind the `auf` commands, composed from core and robot. Each writes one run folder
/// atomically (RunWriter) and returns where it went.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "auf/core/logging.hpp"
#include "auf/core/scenario.hpp"
#include "auf/core/types/survey.hpp"

namespace auf::gui {

/// Which stages a scenario run executes (later issues add survey, recovery, localization).
struct ScenarioStages {
  bool radio_study = true;  ///< The paper's radio studies on the generated floors.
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

/// Input of `auf import`.
struct ImportRequest {
  std::string format;                      ///< "scanlog", "auf-wide" or "ros-map".
  std::filesystem::path scans;             ///< The scan file.
  std::filesystem::path ap_list;           ///< auf-wide: the AP list (AP.txt).
  std::filesystem::path ap_table;          ///< scanlog: optional AP table CSV pairing BSSIDs.
  std::filesystem::path map;               ///< ROS map YAML of the floor (required for ros-map).
  std::string floor = "F1";                ///< Floor name given to the import.
  int day = 0;                             ///< Survey day.
  SurveyMethod method = SurveyMethod::kUnspecified;
};

/// Imports a real log into a run folder. \throws auf::Error subclasses.
std::filesystem::path RunImport(const ImportRequest& request, const std::filesystem::path& out_dir,
                                const ProgressHooks& hooks = {});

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
