#include "import_command.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "auf/core/error.hpp"
#include "auf/core/io/dataset_formats.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "auf/core/io/map_io.hpp"

namespace auf::gui {

namespace fs = std::filesystem;

namespace {

// Formats whose test scans follow walks (the particle filter applies) rather than standing at
// reference points.
bool WalkFormat(const std::string& format) {
  return format == "scanlog" || format == "auf-wide" || format == "msft" || format == "wigle";
}

// The files of an input: a folder of msft path files lists its *.txt, sorted.
std::vector<fs::path> InputFiles(const std::string& format, const fs::path& input) {
  if (format == "msft" && fs::is_directory(input)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(input)) {
      if (entry.is_regular_file() && entry.path().extension() == ".txt") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw IoError(input.string() + ": no .txt path files in the folder");
    return files;
  }
  return {input};
}

ScanLog ReadOne(const ImportRequest& request, const fs::path& path, bool test, std::optional<GeoOrigin>* origin,
                const ImportPolicy& policy) {
  const std::string& format = request.format;
  if (format == "scanlog") {
    ScanLogReadOptions options;
    if (!request.ap_table.empty()) options.known_aps = ReadApTableCsv(request.ap_table);
    options.policy = policy;
    return ReadScanLogCsv(path, options);
  }
  if (format == "auf-wide") {
    if (request.ap_list.empty()) throw ConfigError("import auf-wide: --ap-list is required");
    return ReadAufWideCsv(path, request.ap_list, policy);
  }
  if (format == "wigle") return ReadWigleCsv(path, origin, policy);
  if (format == "wide") return ReadWideRssiCsv(path, policy);
  if (format == "uji-lib") return ReadUjiLongTermSet(path, test ? request.uji_test_set : request.uji_set, policy);
  if (format == "um-dsi") return ReadUmDsiCollection(path, policy);
  if (format == "msft") return ReadMsftPathFile(path, {}, policy);
  throw ConfigError("import: unknown format '" + format +
                    "' (scanlog, auf-wide, wigle, wide, uji-lib, um-dsi, msft, auf-export, ros-map)");
}

// Reads inputs into one log; under a lenient policy a file that cannot be read as a whole (no
// waypoints, no rows) is skipped and counted like a row.
ScanLog ReadAll(const ImportRequest& request, const std::vector<fs::path>& inputs, bool test,
                std::optional<GeoOrigin>* origin, const ImportPolicy& policy) {
  ScanLog all;
  for (const fs::path& input : inputs) {
    for (const fs::path& file : InputFiles(request.format, input)) {
      try {
        AppendScanLog(&all, ReadOne(request, file, test, origin, policy));
      } catch (const InputError& error) {
        if (policy.strict) throw;
        if (policy.diagnostics) policy.diagnostics->Skip(error);
      }
    }
  }
  if (all.scans.empty()) throw InputError(inputs.empty() ? "" : inputs.front().string(), 0, "", "no scans could be read");
  return all;
}

// A test set's label: its folder (uji-lib, um-dsi) or file stem.
std::string LabelOf(const std::string& format, const fs::path& input) {
  const fs::path p = input.has_filename() ? input : input.parent_path();
  std::string label = format == "uji-lib" ? "m" + p.filename().string() : p.stem().string();
  std::replace_if(label.begin(), label.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_'; }, '_');
  return label;
}

std::string FloorOf(const ScanLog& log, std::size_t i, const std::string& fallback) {
  return log.floor_of_scan.empty() ? fallback : log.floor_of_scan[i];
}

}  // namespace

ImportedLogs ReadImport(const ImportRequest& request) {
  if (request.scans.empty()) throw ConfigError("import: no scan file given");
  ImportedLogs out;
  const ImportPolicy policy{request.strict, &out.diagnostics};
  std::optional<GeoOrigin> origin;
  ScanLog survey = ReadAll(request, request.scans, false, &origin, policy);
  std::vector<std::pair<std::string, ScanLog>> tests;
  for (const fs::path& test : request.tests) {
    try {
      tests.emplace_back(LabelOf(request.format, test), ReadAll(request, {test}, true, &origin, policy));
    } catch (const InputError& error) {
      if (policy.strict) throw;
      out.diagnostics.Skip(error);  // a test set with nothing readable: the others still run
    }
  }
  if (!request.poses.empty()) {
    const std::vector<TimedPose> trajectory = ReadTrajectory(request.poses, request.pose_format, policy);
    JoinPoses(&survey, trajectory, request.pose_latency_s, policy);
    for (auto& [label, log] : tests) JoinPoses(&log, trajectory, request.pose_latency_s, policy);
    if (survey.scans.empty()) throw InputError(request.poses.string(), 0, "t", "no scan lies within the trajectory's time span");
  } else if (request.pose_latency_s != 0.0) {
    // No trajectory file: each log's own poses are its trajectory, re-timed by the latency.
    auto retime = [&](ScanLog* log) { JoinPoses(log, OwnTrajectory(log->scans), request.pose_latency_s, policy); };
    retime(&survey);
    for (auto& [label, log] : tests) retime(&log);
    if (survey.scans.empty()) throw ConfigError("--pose-latency: no scan is left within the log's own time span");
  }
  // Projected coordinates (UJIIndoorLoc's are Web-Mercator metres, ~10^6): a local origin keeps
  // the GP's distances well conditioned. The shift is recorded.
  Point2d shift = Point2d::Zero();
  {
    Point2d low = survey.scans.front().pose_in_map.position_m;
    double largest = 0;
    for (const Scan& s : survey.scans) {
      low = low.cwiseMin(s.pose_in_map.position_m);
      largest = std::max(largest, s.pose_in_map.position_m.cwiseAbs().maxCoeff());
    }
    if (largest > 1e5) shift = Point2d(std::floor(low.x()), std::floor(low.y()));
  }
  auto apply_shift = [&](ScanLog& log) {
    for (Scan& s : log.scans) s.pose_in_map.position_m -= shift;
  };
  apply_shift(survey);
  for (auto& [label, log] : tests) apply_shift(log);

  // Cached results repeat a value while the device moves: a rule for walks, not for surveys
  // standing at reference points (whose samples repeat values by nature).
  CleaningParams cleaning = request.cleaning;
  if (!WalkFormat(request.format)) cleaning.stale_repeat_scans = 0;
  CleanScanLog(&survey, cleaning, &out.diagnostics);
  for (auto& [label, log] : tests) CleanScanLog(&log, cleaning, &out.diagnostics);
  const std::vector<PairTableEntry> table = request.pairs.empty() ? std::vector<PairTableEntry>() : ReadPairTableCsv(request.pairs);
  out.pairing = FindBssidPairs(survey, table, request.pairing);
  const ScanLog paired = ApplyBssidPairs(survey, out.pairing);
  out.radios = std::move(survey);
  const ImportPolicy counting{false, &out.diagnostics};
  for (auto& [label, log] : tests) RemapToApTable(&log, paired.aps, counting);

  // Split by floor, in order of first appearance.
  std::map<std::string, std::size_t> floor_index;
  for (std::size_t i = 0; i < paired.scans.size(); ++i) {
    const std::string name = FloorOf(paired, i, request.floor);
    auto [it, added] = floor_index.emplace(name, out.floors.size());
    if (added) {
      ImportedFloor floor;
      floor.name = name;
      floor.survey.aps = paired.aps;
      floor.survey.real_bssids = paired.real_bssids;
      floor.survey.bands_known = paired.bands_known;
      floor.tests_are_walks = WalkFormat(request.format);
      for (const auto& [label, log] : tests) floor.tests.push_back({label, {}});
      out.floors.push_back(std::move(floor));
    }
    out.floors[it->second].survey.scans.push_back(paired.scans[i]);
  }
  std::size_t test_off_floor = 0;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const ScanLog& log = tests[t].second;
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      const auto it = floor_index.find(FloorOf(log, i, request.floor));
      if (it == floor_index.end()) {
        ++test_off_floor;
        continue;
      }
      out.floors[it->second].tests[t].scans.push_back(log.scans[i]);
    }
  }
  policy.Exclude("test_floor_not_surveyed.scans", test_off_floor);
  if (!request.map.empty()) {
    if (out.floors.size() != 1) {
      throw ConfigError("import --map: the data has " + std::to_string(out.floors.size()) + " floors; a map fits one");
    }
    out.floors.front().map = ReadRosMap(request.map);
  }

  // The summary for studies/import.json and the report.
  nlohmann::json floors = nlohmann::json::array();
  for (const ImportedFloor& f : out.floors) {
    nlohmann::json test_sets = nlohmann::json::array();
    for (const auto& t : f.tests) test_sets.push_back({{"label", t.label}, {"scans", t.scans.size()}});
    std::size_t readings = 0;
    for (const Scan& s : f.survey.scans) readings += s.readings.size();
    floors.push_back({{"name", f.name}, {"scans", f.survey.scans.size()}, {"readings", readings}, {"tests", test_sets}});
  }
  std::map<std::string, std::size_t> by_rule;
  for (const BssidPair& p : out.pairing.pairs) by_rule[p.rule.substr(0, p.rule.find(" + "))]++;
  std::size_t dual = 0;
  for (const AccessPoint& ap : paired.aps.aps()) dual += ap.IsDualBand() ? 1 : 0;
  out.summary = {{"format", request.format},
                 {"strict", request.strict},
                 {"real_bssids", out.radios.real_bssids},
                 {"bands_known", paired.bands_known},
                 {"origin_shift_m", {shift.x(), shift.y()}},
                 {"rows_read", out.diagnostics.rows_read},
                 {"rows_skipped", out.diagnostics.rows_skipped},
                 {"skipped_messages", out.diagnostics.skipped_messages},
                 {"radios", out.radios.aps.size()},
                 {"aps", paired.aps.size()},
                 {"dual_band_aps", dual},
                 {"single_band_aps", paired.aps.size() - dual},
                 {"pairs", out.pairing.pairs.size()},
                 {"pairs_by_rule", by_rule},
                 {"pair_candidates", out.pairing.candidates},
                 {"pairs_rejected_by_scans", out.pairing.rejected_by_scans},
                 {"table_entries_not_found", out.pairing.table_entries_not_found},
                 {"floors", floors}};
  if (origin) out.summary["geo_origin"] = {{"lat_deg", origin->lat_deg}, {"lon_deg", origin->lon_deg}};
  return out;
}

std::string PairsTable(const ImportRequest& request) {
  if (request.scans.empty()) throw ConfigError("pairs: no scan file given");
  ImportDiagnostics diagnostics;
  const ImportPolicy policy{request.strict, &diagnostics};
  std::optional<GeoOrigin> origin;
  ScanLog log = SplitIntoRadios(ReadAll(request, request.scans, false, &origin, policy));
  CleanScanLog(&log, request.cleaning, &diagnostics);
  const std::vector<PairTableEntry> table = request.pairs.empty() ? std::vector<PairTableEntry>() : ReadPairTableCsv(request.pairs);
  std::string text = FormatPairTable(log, FindBssidPairs(log, table, request.pairing));
  if (diagnostics.rows_skipped > 0 || !diagnostics.excluded.empty()) {
    std::string summary = diagnostics.Summary();
    std::string commented;
    std::size_t begin = 0;
    while (begin < summary.size()) {
      const std::size_t end = summary.find('\n', begin);
      commented += "# " + summary.substr(begin, end - begin) + "\n";
      begin = end == std::string::npos ? summary.size() : end + 1;
    }
    text += commented;
  }
  return text;
}

}  // namespace auf::gui
