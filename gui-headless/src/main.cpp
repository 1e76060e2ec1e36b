// auf: command-line front end of the AuF workbench.
// Exit codes: 0 success; 2 bad input, configuration or I/O (one line naming file, line and
// field); 3 internal error (a bug); CLI11's own codes for usage errors.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>

#include "auf/core/error.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/core/logging.hpp"
#include "auf/core/process.hpp"
#include "auf/core/version.hpp"
#include "auf/gui/authors_command.hpp"
#include "auf/gui/image_diff_command.hpp"
#include "auf/gui/pipeline.hpp"
#include "auf/gui/recover_command.hpp"
#include "auf/gui/segment_command.hpp"
#include "progress_bar.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

auf::ProgressHooks HooksFor(auf::gui::ProgressBar& bar) {
  auf::ProgressHooks hooks;
  hooks.progress = [&bar](std::string_view stage, double fraction) { bar.Update(stage, fraction); };
  return hooks;
}

void PrintFinished(const std::filesystem::path& run) {
  std::printf("run folder: %s\n", std::filesystem::absolute(run).string().c_str());
  std::printf("report:     %s\n", std::filesystem::absolute(run / "report.html").string().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  auf::KeepLargeBuffersOnHeap();
  CLI::App app{"auf: autonomous WiFi fingerprinting workbench (AuF, Dai, He and Zhang)", "auf"};
  app.set_version_flag("--version", std::string("auf ") + auf::kVersion + " (" + auf::kGitDescribe + ")");
  app.require_subcommand(1);
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "Log debug messages to stderr");
  app.add_flag("-q,--quiet", quiet, "Log only errors");

  // auf demo
  auto* demo = app.add_subcommand("demo", "Run the embedded default scenario (no files needed)");
  std::string demo_out = "auf-demo";
  std::optional<std::uint64_t> demo_seed;
  bool print_scenario = false;
  demo->add_option("--out", demo_out, "Run folder to write (replaced atomically)")->capture_default_str();
  demo->add_option("--seed", demo_seed, "Override the scenario seed");
  auf::gui::ScenarioStages run_stages;
  const char* recovery_help =
      "Also survey the corridors and squares and run signal recovery against the truth: day 0 with the resurvey, "
      "the baseline survey, and the maintenance days";
  const char* days_help = "With --recovery: the maintenance re-surveys after day 0 (comma-separated days, or 'none')";
  std::vector<std::string> maintenance_days;
  const char* discovery_help =
      "Also explore each generated floor with the simulated laser and score the built map against the floor "
      "(discovery.* metrics, laser map panels in fig-map-raw)";
  demo->add_flag("--recovery", run_stages.recovery, recovery_help);
  demo->add_flag("--discovery", run_stages.discovery, discovery_help);
  demo->add_option("--maintenance-days", maintenance_days, days_help)->delimiter(',')->default_str("3,6,9,12");
  demo->add_flag("--print-scenario", print_scenario,
                 "Print the default scenario YAML (a starting point for `auf run`) and exit");

  // auf run
  auto* run = app.add_subcommand("run", "Run a scenario YAML file");
  std::string scenario_path, run_out;
  std::optional<std::uint64_t> run_seed;
  run->add_option("scenario", scenario_path, "Scenario YAML")->required();
  run->add_option("--out", run_out, "Run folder to write (replaced atomically)")->required();
  run->add_option("--seed", run_seed, "Override the scenario seed");
  run->add_flag("--recovery", run_stages.recovery, recovery_help);
  run->add_flag("--discovery", run_stages.discovery, discovery_help);
  run->add_option("--maintenance-days", maintenance_days, days_help)->delimiter(',')->default_str("3,6,9,12");

  // auf import
  auto* import = app.add_subcommand("import", "Import real logs into a run folder, then recover, map and localize");
  import->require_subcommand(1);
  auf::gui::ImportRequest request;
  std::string import_out, method = "unspecified", pose_format = "csv";
  std::vector<std::string> scan_inputs, test_inputs;
  bool no_recovery = false;
  auto add_common = [&](CLI::App* sub, const std::string& what) {
    sub->add_option("scans", scan_inputs, what)->required()->expected(1, -1);
    sub->add_option("--out", import_out, "Run folder to write (replaced atomically)")->required();
    sub->add_option("--test", test_inputs, "Test set(s) of the same format: localized on the survey's maps (repeatable)");
    sub->add_option("--map", request.map, "ROS map YAML of the floor")->check(CLI::ExistingFile);
    sub->add_option("--pairs", request.pairs, "Pair table CSV (bssid_24,bssid_5 columns, or Attribute_2.4,Attribute_5)")
        ->check(CLI::ExistingFile);
    sub->add_option("--poses", request.poses, "Trajectory joined to the scans by time (see --pose-format)")->check(CLI::ExistingFile);
    sub->add_option("--pose-format", pose_format, "tum (t x y z qx qy qz qw) or csv (t,x,y,yaw)")->capture_default_str();
    sub->add_option("--pose-latency", request.pose_latency_s,
                    "Seconds the scan time stamps lag the measurement: each scan takes the pose that long before "
                    "(from --poses, or else from the log's own poses)")->capture_default_str();
    sub->add_option("--floor", request.floor, "Floor name when the format has no floors")->capture_default_str();
    sub->add_option("--day", request.day, "Survey day")->capture_default_str();
    sub->add_option("--method", method, "Survey method: without-sojourn, with-sojourn, resurvey, unspecified")->capture_default_str();
    sub->add_option("--walk-speed", request.walk_speed_mps,
                    "Particle filter walking speed for the test walks, m/s (default: a pedestrian, 1.2)")
        ->check(CLI::NonNegativeNumber);
    sub->add_flag("--pf-odometry", request.pf_odometry,
                  "Particle filter: follow each test log's own pose displacements (a robot's odometry) instead of a walking model");
    sub->add_flag("--calibrate-walks", request.calibrate_walks,
                  "Estimate each test walk's phone offset from the walk itself and take it off its readings (test phone "
                  "other than the survey's)");
    sub->add_flag("--weak-in-range", request.weak_in_range,
                  "A reading lost on both bands where the band's GP says the AP is heard keeps no value, instead of -100 dBm");
    sub->add_flag("--strict", request.strict, "Reject a file on its first malformed row (default: skip and count it)");
    sub->add_flag("--no-recovery", no_recovery, "Store the surveys only: no recovery, maps or localization");
    sub->add_flag("!--keep-local-macs", request.cleaning.exclude_locally_administered,
                  "Keep locally administered BSSIDs without a vendor family (phones, hotspots)");
    sub->add_option("--stale-repeats", request.cleaning.stale_repeat_scans,
                    "Equal values in this many consecutive moving scans are cached (0 = keep)")->capture_default_str();
  };
  auto* scanlog = import->add_subcommand("scanlog", "Long scan-log CSV: one row per reading");
  add_common(scanlog, "Scan-log CSV file(s)");
  scanlog->add_option("--aps", request.ap_table, "AP table CSV (name,ssid,bssid_24,bssid_5,x_m,y_m) pairing BSSIDs into APs");
  auto* wide = import->add_subcommand("auf-wide", "AuF authors' wide CSV with an AP list file");
  add_common(wide, "Wide CSV file(s) (t, x, y, N x 2.4 GHz, N x 5 GHz)");
  wide->add_option("--ap-list", request.ap_list, "AP list (2N BSSIDs in column order)")->required();
  auto* wigle = import->add_subcommand("wigle", "WiGLE CSV export (WigleWifi-1.4 to 1.6)");
  add_common(wigle, "WiGLE CSV file(s)");
  auto* uji_wide = import->add_subcommand("wide", "UJIIndoorLoc-style wide CSV (WAP001.., MAC1.. or 0..; 100 = not heard): "
                                                  "UJIIndoorLoc, DSI, SODIndoorLoc");
  add_common(uji_wide, "Wide fingerprint CSV file(s)");
  auto* uji_lib = import->add_subcommand("uji-lib", "UJI long-term library month folders (db/01 ...)");
  add_common(uji_lib, "Month folder(s) for the survey");
  uji_lib->add_option("--set", request.uji_set, "Survey set of a month folder")->capture_default_str();
  uji_lib->add_option("--test-set", request.uji_test_set, "Test set of each --test month folder")->capture_default_str();
  auto* um_dsi = import->add_subcommand("um-dsi", "UM DSI long-term collection folder(s) (timestamps, coordinates, rssis, channels)");
  add_common(um_dsi, "Collection folder(s) for the survey");
  auto* msft = import->add_subcommand("msft", "Microsoft indoor-location path files (TYPE_WIFI, TYPE_WAYPOINT)");
  add_common(msft, "Path file(s) or folder(s) of them");
  auto* auf_export = import->add_subcommand("auf-export", "A folder written by `auf export --format csv`");
  auf_export->add_option("scans", scan_inputs, "Export folder")->required()->expected(1);
  auf_export->add_option("--out", import_out, "Run folder to write (replaced atomically)")->required();
  auto* ros_map = import->add_subcommand("ros-map", "A ROS map_server map (YAML + PGM/PNG) alone");
  ros_map->add_option("map", request.map, "Map YAML")->required()->check(CLI::ExistingFile);
  ros_map->add_option("--out", import_out, "Run folder to write (replaced atomically)")->required();
  ros_map->add_option("--floor", request.floor, "Floor name")->capture_default_str();

  // auf pairs
  auto* pairs = app.add_subcommand("pairs", "Print the dual-band BSSID pairs of a log, from the BSSIDs alone");
  std::string pairs_format = "scanlog";
  std::vector<std::string> pairs_inputs;
  pairs->add_option("scans", pairs_inputs, "Scan file(s) or folder(s)")->required()->expected(1, -1);
  pairs->add_option("--format", pairs_format, "Input format, as for `auf import`")->capture_default_str();
  pairs->add_option("--ap-list", request.ap_list, "auf-wide: the AP list");
  pairs->add_option("--pairs", request.pairs, "Pair table CSV applied first")->check(CLI::ExistingFile);

  // auf export
  auto* export_run = app.add_subcommand("export", "Export a run's fingerprint databases and GP maps in open formats");
  std::string export_run_dir, export_format = "csv", export_out;
  export_run->add_option("run", export_run_dir, "Run folder")->required();
  export_run->add_option("--format", export_format, "csv, json or geojson")->capture_default_str();
  export_run->add_option("--out", export_out, "Folder to write (replaced atomically)")->required();

  // auf study radio
  auto* study = app.add_subcommand("study", "Run a study of the paper in the simulated world");
  study->require_subcommand(1);
  auto* study_radio = study->add_subcommand(
      "radio", "The paper's radio studies: fixed locations, corridor traces, band difference, day shift, heatmaps");
  std::string study_scenario, study_out;
  std::optional<std::uint64_t> study_seed;
  study_radio->add_option("--scenario", study_scenario, "Scenario YAML (default: the embedded scenario)");
  study_radio->add_option("--seed", study_seed, "Override the scenario seed");
  study_radio->add_option("--out", study_out, "Run folder to write (replaced atomically)")->required();
  std::vector<std::string> study_from;
  study_radio->add_option("--from", study_from,
                          "Imported run folder(s) (auf import ...) whose surveys are analysed beside the simulation")
      ->check(CLI::ExistingDirectory);

  // auf report
  auto* report = app.add_subcommand("report", "Write the self-contained HTML report of a run folder");
  std::string report_run, report_out;
  report->add_option("run", report_run, "Run folder")->required();
  report->add_option("--out", report_out, "HTML file to write (default RUN/report.html; figures/ beside it)");

  // auf compare
  auto* compare = app.add_subcommand("compare", "Compare run folders side by side on one self-contained page");
  std::vector<std::string> compare_runs;
  std::string compare_out;
  compare->add_option("runs", compare_runs, "Two or more run folders; the first is the reference")
      ->required()->expected(2, -1);
  compare->add_option("--out", compare_out, "Folder for compare.html and compare_metrics.csv")->required();

  // auf image-diff
  auto* image_diff = app.add_subcommand(
      "image-diff", "Compare PNGs perceptually (YIQ distance, anti-aliasing aware) for image-regression checks. "
                    "Exit 0 within tolerance, 1 different, 2 unreadable or size mismatch");
  auf::gui::ImageDiffRequest diff_request;
  std::size_t max_diff_pixels = 0;
  double max_diff_ratio = 0.0;
  image_diff->add_option("expected", diff_request.expected, "Expected PNG, or folder of baseline PNGs")->required();
  image_diff->add_option("actual", diff_request.actual, "Actual PNG, or folder of PNGs")->required();
  image_diff->add_option("--threshold", diff_request.options.threshold, "Per-pixel colour distance threshold [0, 1]")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  auto* pixels_option = image_diff->add_option("--max-diff-pixels", max_diff_pixels, "Tolerated different pixels (default 0)");
  auto* ratio_option = image_diff->add_option("--max-diff-ratio", max_diff_ratio, "Tolerated share of different pixels [0, 1]")
      ->check(CLI::Range(0.0, 1.0));
  pixels_option->excludes(ratio_option);
  image_diff->add_flag("--count-anti-aliasing", diff_request.options.count_anti_aliasing,
                       "Count anti-aliased pixels as differences");
  image_diff->add_option("--diff", diff_request.diff,
                         "File mode: diff PNG to write. Folder mode: HTML summary (default image-diff-report.html)");
  image_diff->add_flag("--update", diff_request.update, "Folder mode: overwrite failing and new baselines with the actual PNGs");

  // auf segment
  auto* segment = app.add_subcommand("segment", "Segment a map into regions (MAORIS as in AuF) and write a 16-bit label PNG");
  auf::gui::SegmentRequest segment_request;
  std::string segment_map, segment_labels, segment_overlay, segment_gt;
  segment->add_option("map", segment_map, "Map: map_server YAML, or PNG/PGM (free if gray >= 250)")->required();
  segment->add_option("--resolution", segment_request.resolution_m, "Metres per pixel of an image without YAML")
      ->capture_default_str();
  segment->add_option("--labels", segment_labels, "Label PNG to write (16-bit: 0 = no region, 1..N)")->required();
  segment->add_option("--overlay", segment_overlay, "Coloured overlay PNG to write");
  segment->add_option("--gt", segment_gt, "Ground truth (ipa gray rooms or ROSE2 colours): print the evaluation");
  const char* door_gap_help = "Close gaps up to this long (m) in straight walls before segmenting (doors; 0 = off)";
  segment->add_option("--door-gap", segment_request.params.bridge_max_gap_m, door_gap_help)
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));

  // auf plan
  auto* plan = app.add_subcommand("plan", "Segment and plan the survey of your own map (regions, 0.8 m grids, path)");
  auf::gui::PlanRequest plan_request;
  std::string plan_map, plan_out;
  plan->add_option("map", plan_map, "Map: map_server YAML, or PNG/PGM (free if gray >= 250)")->required();
  plan->add_option("--resolution", plan_request.resolution_m, "Metres per pixel of an image without YAML")
      ->capture_default_str();
  plan->add_option("--out", plan_out, "Folder for plan.json, metrics.json, regions.png, plan_overlay.png")->required();

  // auf segment-eval
  auto* segment_eval = app.add_subcommand("segment-eval", "Segment a folder of maps with ground truth and print the scores");
  std::string eval_dir, eval_csv;
  double eval_resolution = 0.05;
  segment_eval->add_option("maps", eval_dir, "Folder: ipa layout, ROSE2 layout (maps/, gt_colored/), or sets of them")
      ->required();
  segment_eval->add_option("--resolution", eval_resolution, "Metres per pixel of the images")->capture_default_str();
  segment_eval->add_option("--csv", eval_csv, "Per-map CSV to write");
  auf::robot::SegmentationParams eval_params;
  segment_eval->add_option("--door-gap", eval_params.bridge_max_gap_m, door_gap_help)
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));

  // auf recover-peer
  auto* recover_peer = app.add_subcommand(
      "recover-peer", "Signal recovery and GP map (stages a-d) on the scikit-learn peer's input files");
  auf::gui::PeerRecoverRequest recover_request;
  std::string recover_dir, recover_out, recover_refit = "fixed";
  bool recover_no_prev = false, recover_fixed_svr = false;
  recover_peer->add_option("data", recover_dir, "Folder with scans.csv, floor.json (prev_scans.csv, truth*.csv optional)")
      ->required();
  recover_peer->add_option("--out", recover_out, "Folder for stage_a_db.csv, recovered_db.csv, gp_map.csv, timings.json, quality.json");
  recover_peer->add_option("--threads", recover_request.params.threads, "Worker threads over (region, AP, band) tasks")
      ->capture_default_str();
  recover_peer->add_option("--refit", recover_refit,
                           "Hyperparameters: fixed (the first fit), relative (the first fit in units of the kept readings' spread, the peer's), once (refitted once on the inliers) or reoptimise (after every removal)")
      ->check(CLI::IsMember({"fixed", "relative", "once", "reoptimise"}))
      ->capture_default_str();
  recover_peer->add_option("--border-margin", recover_request.params.border_margin_m,
                           "Metres of neighbouring scans each region's map fit also takes (0: the peer's rule)")
      ->capture_default_str();
  recover_peer->add_flag("--refine-lost", recover_request.params.refine_lost,
                         "Lost readings recovered from the other band take the detection GP's posterior mean there");
  bool recover_map_reuse = false;
  recover_peer->add_flag("--map-reuse", recover_map_reuse,
                         "Reuse the detection's hyperparameters for the map instead of re-running ML-II");
  recover_peer->add_option("--restarts", recover_request.params.abnormal.fit.restarts,
                           "Extra ML-II starts per GP fit beyond the data-driven one")
      ->capture_default_str();
  recover_peer->add_option("--fit-points", recover_request.params.abnormal.fit.max_fit_points,
                           "ML-II on likelihood blocks of at most this many readings per task (0 = one exact block)")
      ->capture_default_str();
  recover_peer->add_option("--map-fit-points", recover_request.params.map_max_fit_points,
                           "Map ML-II on likelihood blocks of at most this many cells per task (0 = one exact block)")
      ->capture_default_str();
  recover_peer->add_flag("--fixed-svr", recover_fixed_svr, "SVR with the peer's C = 10, gamma = 0.05, epsilon = 0.5 (no CV)");
  recover_peer->add_flag("--no-prev", recover_no_prev, "Ignore prev_scans.csv (abnormal cells take the GP prediction)");

  // auf recover-authors
  auto* recover_authors = app.add_subcommand(
      "recover-authors", "Signal recovery on an AuF authors' robot survey, compared with their outputs");
  auf::gui::AuthorsComparisonRequest authors_request;
  std::vector<std::string> authors_sites;
  std::string authors_ap_list, authors_out;
  recover_authors->add_option("site", authors_sites, "Site folder(s) (resurveyed/, fingerprint_map/, candidate.csv)")->required();
  recover_authors->add_option("--ap-list", authors_ap_list, "AP.txt: the 2N BSSIDs in column order")->required();
  recover_authors->add_option("--walk-speed", authors_request.walk_speed_mps,
                              "The test walk's speed for the particle filter's motion model, m/s")
      ->capture_default_str();
  recover_authors->add_option("--pose-latency", authors_request.pose_latency_s,
                              "Seconds the survey's readings lag their time stamps (re-times its own poses)")
      ->capture_default_str();
  recover_authors->add_flag("--pf-odometry", authors_request.pf_odometry,
                            "Particle filter: follow the test walk's logged pose displacements (the robot's odometry)");
  recover_authors->add_option("--out", authors_out,
                              "Run folder to write with the comparison's report (default: print the comparison as JSON)");

  // auf info
  auto* info = app.add_subcommand("info", "Summarise a run folder");
  std::string info_run;
  info->add_option("run", info_run, "Run folder")->required();

  CLI11_PARSE(app, argc, argv);
  auf::SetLogLevel(quiet ? spdlog::level::err : verbose ? spdlog::level::debug : spdlog::level::info);
  auto log = auf::Logger("cli");

  try {
    if (!maintenance_days.empty()) {
      run_stages.maintenance_days.clear();
      for (const std::string& day : maintenance_days) {
        if (day == "none") continue;
        std::size_t used = 0;
        int value = 0;
        try {
          value = std::stoi(day, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != day.size()) throw auf::ConfigError("--maintenance-days: '" + day + "' is not a day number");
        run_stages.maintenance_days.push_back(value);
      }
    }
    auf::gui::ProgressBar bar;
    if (*demo) {
      if (print_scenario) {
        std::cout << auf::DefaultScenarioYaml();
        return 0;
      }
      auf::ScenarioParams params = auf::DefaultScenario();
      if (demo_seed) params.seed = *demo_seed;
      log->info("default scenario '{}', seed {}, {} floors", params.name, params.seed,
                params.floors.size());
      const auto folder = auf::gui::RunScenario(params, demo_out, {}, HooksFor(bar), run_stages);
      bar.Finish();
      PrintFinished(folder);
    } else if (*run) {
      auf::ScenarioParams params = auf::LoadScenarioYaml(scenario_path);
      if (run_seed) params.seed = *run_seed;
      log->info("scenario '{}' from {}, seed {}", params.name, scenario_path, params.seed);
      const auto folder = auf::gui::RunScenario(params, run_out, scenario_path, HooksFor(bar), run_stages);
      bar.Finish();
      PrintFinished(folder);
    } else if (*import) {
      for (CLI::App* sub : {scanlog, wide, wigle, uji_wide, uji_lib, um_dsi, msft, auf_export, ros_map}) {
        if (*sub) request.format = sub->get_name();
      }
      const auto parsed = auf::ParseSurveyMethod(method);
      if (!parsed) {
        throw auf::ConfigError("--method '" + method +
                               "': must be without-sojourn, with-sojourn, resurvey or unspecified");
      }
      request.method = *parsed;
      request.scans.assign(scan_inputs.begin(), scan_inputs.end());
      request.tests.assign(test_inputs.begin(), test_inputs.end());
      request.recover = !no_recovery;
      if (pose_format != "csv" && pose_format != "tum") throw auf::ConfigError("--pose-format '" + pose_format + "': tum or csv");
      request.pose_format = pose_format == "tum" ? auf::TrajectoryFormat::kTum : auf::TrajectoryFormat::kCsv;
      const auto folder = auf::gui::RunImport(request, import_out, HooksFor(bar));
      bar.Finish();
      PrintFinished(folder);
    } else if (*pairs) {
      request.format = pairs_format;
      request.scans.assign(pairs_inputs.begin(), pairs_inputs.end());
      std::cout << auf::gui::PairsTable(request);
    } else if (*export_run) {
      for (const auto& file : auf::gui::ExportRun(export_run_dir, export_format, export_out)) {
        std::printf("%s\n", std::filesystem::absolute(file).string().c_str());
      }
    } else if (*compare) {
      const std::vector<std::filesystem::path> dirs(compare_runs.begin(), compare_runs.end());
      const auto html = auf::gui::CompareRunFolders(dirs, compare_out);
      std::printf("comparison: %s\n", std::filesystem::absolute(html).string().c_str());
    } else if (*image_diff) {
      if (*pixels_option) diff_request.max_diff_pixels = max_diff_pixels;
      if (*ratio_option) diff_request.max_diff_ratio = max_diff_ratio;
      return auf::gui::RunImageDiff(diff_request, std::cout, std::cerr);
    } else if (*study) {
      auf::ScenarioParams params = study_scenario.empty() ? auf::DefaultScenario() : auf::LoadScenarioYaml(study_scenario);
      if (study_seed) params.seed = *study_seed;
      auf::gui::ScenarioStages stages;
      stages.real_runs.assign(study_from.begin(), study_from.end());
      const auto folder = auf::gui::RunScenario(params, study_out, study_scenario, HooksFor(bar), stages);
      bar.Finish();
      PrintFinished(folder);
    } else if (*report) {
      const auto html = auf::gui::ReportRun(report_run, report_out);
      std::printf("report: %s\n", std::filesystem::absolute(html).string().c_str());
    } else if (*segment) {
      segment_request.map = segment_map;
      segment_request.labels = segment_labels;
      segment_request.overlay = segment_overlay;
      segment_request.ground_truth = segment_gt;
      auf::gui::RunSegment(segment_request, std::cout);
    } else if (*plan) {
      plan_request.map = plan_map;
      plan_request.out = plan_out;
      auf::gui::RunPlan(plan_request, std::cout);
    } else if (*segment_eval) {
      std::optional<std::filesystem::path> csv;
      if (!eval_csv.empty()) csv = eval_csv;
      auf::gui::RunSegmentEval(eval_dir, eval_resolution, eval_params, std::cout, csv);
    } else if (*recover_peer) {
      recover_request.data_dir = recover_dir;
      if (!recover_out.empty()) recover_request.out_dir = recover_out;
      recover_request.use_previous = !recover_no_prev;
      recover_request.params.abnormal.refit = recover_refit == "fixed"      ? auf::recovery::RefitRule::kFixed
                                              : recover_refit == "relative" ? auf::recovery::RefitRule::kFixedRelative
                                              : recover_refit == "once"     ? auf::recovery::RefitRule::kOnceOnInliers
                                                                            : auf::recovery::RefitRule::kReoptimise;
      recover_request.params.lost.cross_validate = !recover_fixed_svr;
      recover_request.params.map_reoptimise = !recover_map_reuse;
      const auto result = auf::gui::RunPeerRecover(recover_request);
      std::cout << result.timings.dump() << "\n";
      if (result.quality) std::cout << result.quality->dump() << "\n";
    } else if (*recover_authors) {
      std::vector<auf::gui::AuthorsComparisonRequest> sites;
      for (const std::string& site : authors_sites) {
        authors_request.site_dir = site;
        authors_request.ap_list = authors_ap_list;
        sites.push_back(authors_request);
      }
      if (!authors_out.empty()) {
        PrintFinished(auf::gui::WriteAuthorsRun(sites, authors_out));
      } else {
        nlohmann::json all = nlohmann::json::array();
        for (const auto& site : sites) {
          all.push_back(auf::gui::CompareWithAuthors(site));
          all.back().erase("map_values");  // thousands of numbers, for the report's figures
          all.back().erase("localization_errors");
        }
        std::cout << (all.size() == 1 ? all[0] : all).dump(1) << "\n";
      }
    } else if (*info) {
      std::cout << auf::gui::DescribeRun(info_run);
    }
  } catch (const auf::InternalError& e) {
    std::fprintf(stderr, "auf: internal error (please report): %s\n", e.what());
    return kExitInternal;
  } catch (const auf::Error& e) {
    std::fprintf(stderr, "auf: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "auf: internal error (please report): %s\n", e.what());
    return kExitInternal;
  }
  return 0;
}
