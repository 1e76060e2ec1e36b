#include "auf/gui/authors_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <tuple>

#include "auf/core/error.hpp"
#include "auf/core/io/dataset_formats.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "auf/core/statistics.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/core/store/run_store.hpp"
#include "io_util.hpp"
#include "localization_stage.hpp"
#include "run_commit.hpp"
#include "stopwatch.hpp"

namespace auf::gui {

namespace {

// The authors' files in their wide form, read by auf's AuF-wide reader; a map file (x, y, then
// the values) gets a zero time column first.
ScanLog ReadWide(const std::filesystem::path& path, const std::vector<Bssid>& bssids, bool map_file) {
  std::string text = ReadBinaryFile(path);
  if (map_file) {
    std::istringstream in(text);
    std::string prefixed, line;
    while (std::getline(in, line)) {
      if (!line.empty()) prefixed += "0," + line + "\n";
    }
    text = std::move(prefixed);
  }
  return ParseAufWideCsv(std::move(text), path.string(), bssids);
}

using ScanKey = std::tuple<long, long, long>;  // t, x, y in ms / mm
ScanKey KeyOf(const Scan& s) {
  return {std::lround(s.t_s * 1000), std::lround(s.pose_in_map.position_m.x() * 1000),
          std::lround(s.pose_in_map.position_m.y() * 1000)};
}

std::optional<double> ValueOf(const Scan& scan, int ap, Band band) {
  const Reading* r = scan.Find(ap, band);
  return r ? r->rssi_dbm : std::nullopt;
}

// The authors' localization errors: one column (pure_wifi: the error) or two (particle_fusion:
// dx, dy; error = hypot, as their local_performance.py computes it).
std::vector<double> ReadAuthorsErrors(const std::filesystem::path& path) {
  std::istringstream in(ReadBinaryFile(path));
  std::vector<double> errors;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    std::vector<double> values;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || !std::isfinite(v)) throw InputError(path.string(), number, "error", "= '" + cell + "': not a number");
      values.push_back(v);
    }
    if (values.size() == 1) errors.push_back(std::abs(values[0]));
    else if (values.size() == 2) errors.push_back(std::hypot(values[0], values[1]));
    else throw InputError(path.string(), number, "columns", "= " + std::to_string(values.size()) + ": expected 1 (error) or 2 (dx, dy)");
  }
  return errors;
}

}  // namespace

nlohmann::json CompareWithAuthors(const AuthorsComparisonRequest& request) {
  const std::vector<Bssid> bssids = ReadAufApList(request.ap_list);
  const std::filesystem::path& site = request.site_dir;
  const ScanLog survey = ReadWide(site / "resurveyed" / "survey0.csv", bssids, false);
  const ScanLog outliers = ReadWide(site / "resurveyed" / "outlier0.csv", bssids, false);
  const ScanLog recovered = ReadWide(site / "resurveyed" / "recover0.csv", bssids, false);
  const ScanLog map = ReadWide(site / "fingerprint_map" / "recover0_mean.csv", bssids, true);
  const std::size_t aps = survey.aps.size();

  recovery::SignalRecoveryInput input;
  // With a pose latency the survey's readings sit where the robot was latency_s before each time
  // stamp (the log's own poses, interpolated; clamped to the first pose before the log starts).
  // The scans keep their order, so they still match the authors' files one for one.
  std::vector<Scan> located = survey.scans;
  if (request.pose_latency_s != 0.0) {
    const std::vector<TimedPose> trajectory = OwnTrajectory(survey.scans);
    for (Scan& s : located) {
      const double at = std::clamp(s.t_s - request.pose_latency_s, trajectory.front().t_s, trajectory.back().t_s);
      s.pose_in_map = InterpolatePose(trajectory, at).value_or(s.pose_in_map);
    }
  }
  input.survey = DatabaseFromScans(located, aps);
  input.region_of_location.assign(survey.scans.size(), 0);  // one site, one region (86-108 scans)
  input.aps = survey.aps;
  for (const Scan& s : map.scans) input.grid_m.push_back(s.pose_in_map.position_m);
  input.region_of_grid.assign(input.grid_m.size(), 0);
  const recovery::SignalRecoveryResult result = recovery::RecoverSignals(input, request.params);

  std::map<ScanKey, std::size_t> index;
  for (std::size_t i = 0; i < survey.scans.size(); ++i) index[KeyOf(survey.scans[i])] = i;
  auto scan_of = [&](const Scan& s, const std::filesystem::path& file) {
    const auto it = index.find(KeyOf(s));
    if (it == index.end()) {
      throw InputError(file.string(), 0, "t", "a scan at t = " + std::to_string(s.t_s) + " is not in survey0.csv");
    }
    return it->second;
  };
  // Abnormal flags: theirs are the non-zero cells of outlier0.csv.
  std::map<std::tuple<std::size_t, std::size_t, int>, bool> theirs;
  for (const Scan& s : outliers.scans) {
    const std::size_t i = scan_of(s, site / "resurveyed" / "outlier0.csv");
    for (const Reading& r : s.readings) {
      if (r.rssi_dbm && *r.rssi_dbm != 0.0) theirs[{i, static_cast<std::size_t>(r.ap), BandIndex(r.band)}] = true;
    }
  }
  std::size_t ours = 0, both = 0;
  for (std::size_t i = 0; i < survey.scans.size(); ++i) {
    for (std::size_t a = 0; a < aps; ++a) {
      for (const Band band : kBands) {
        const Provenance p = result.recovered.provenance(i, a, band);
        if (p != Provenance::kPredictedByGp) continue;
        ++ours;
        both += theirs.count({i, a, BandIndex(band)});
      }
    }
  }
  // Recovered lost readings: theirs are the non-integer values of recover0.csv where survey0 lost.
  double squared = 0;
  std::size_t compared = 0, theirs_recovered = 0;
  for (const Scan& s : recovered.scans) {
    const std::size_t i = scan_of(s, site / "resurveyed" / "recover0.csv");
    for (std::size_t a = 0; a < aps; ++a) {
      for (const Band band : kBands) {
        const auto value = ValueOf(s, static_cast<int>(a), band);
        if (!value || std::abs(*value - std::round(*value)) < 1e-6) continue;
        ++theirs_recovered;
        if (result.after_lost.provenance(i, a, band) == Provenance::kRecoveredDualBand) {
          const double e = result.after_lost.rssi_dbm(i, a, band) - *value;
          squared += e * e;
          ++compared;
        }
      }
    }
  }
  // The GP map at their grid points, both floored at -90 dBm as their maps are.
  nlohmann::json per_ap = nlohmann::json::array();
  nlohmann::json auf_values = nlohmann::json::array(), authors_values = nlohmann::json::array();
  double map_squared = 0;
  std::size_t map_count = 0;
  for (std::size_t a = 0; a < aps; ++a) {
    for (const Band band : kBands) {
      double ap_squared = 0;
      std::size_t n = 0;
      for (std::size_t g = 0; g < map.scans.size(); ++g) {
        const auto theirs_mean = ValueOf(map.scans[g], static_cast<int>(a), band);
        const double their_value = std::max(-90.0, theirs_mean.value_or(-100.0));
        const double our_value = std::max(-90.0, result.map.mean(g, a, band));
        ap_squared += (our_value - their_value) * (our_value - their_value);
        ++n;
        if (our_value > -90.0 || their_value > -90.0) {
          auf_values.push_back(std::round(our_value * 100) / 100);
          authors_values.push_back(std::round(their_value * 100) / 100);
        }
      }
      map_squared += ap_squared;
      map_count += n;
      per_ap.push_back({{"ap", survey.aps[a].name}, {"band", std::string(BandName(band))},
                        {"rmse_db", std::sqrt(ap_squared / static_cast<double>(std::max<std::size_t>(n, 1)))}});
    }
  }
  // The test walk localized on the maps of each database (not-heard radios as -100 dBm).
  nlohmann::json localization = nlohmann::json::object(), localization_errors = nlohmann::json::object();
  {
    const ScanLog test = ReadWide(site / "test" / "survey0.csv", bssids, false);
    const ScanLog sojourn = ReadWide(site / "sojourn" / "survey0.csv", bssids, false);
    recovery::SignalRecoveryParams map_params = request.params;
    map_params.map_weak_readings = true;
    const double weak = map_params.lost.both_lost_dbm;
    auto map_of = [&](const FingerprintDatabase& db, const std::vector<recovery::DetectionTask>& warm) {
      return recovery::FitFingerprintMap(db, std::vector<int>(db.location_count(), 0), survey.aps, input.grid_m,
                                         input.region_of_grid, map_params, warm);
    };
    const FingerprintMap raw = map_of(WithNotHeardAsWeak(input.survey, survey.aps, weak), result.detection);
    const FingerprintMap lost = map_of(result.after_lost, result.detection);
    const FingerprintMap abnormal = map_of(result.recovered, result.detection);
    const FingerprintMap baseline = map_of(WithNotHeardAsWeak(DatabaseFromScans(sojourn.scans, aps), survey.aps, weak), {});
    robot::TestWalk walk;
    walk.scans = test.scans;
    localization::ParticleFilterParams pf = request.pf;
    pf.speed_mps = request.walk_speed_mps;
    pf.speed_sigma_mps = request.walk_speed_mps;  // from standing to twice the speed
    const std::vector<Localized> localized =
        LocalizeWalks(nullptr, {walk}, {{"raw", &raw}, {"lost_recovered", &lost}, {"abnormal_recovered", &abnormal}, {"baseline", &baseline}},
                      aps, localization::LocalizerParams{}, pf, Rng(1), true, request.pf_odometry);
    // The authors' files for the same database: survey0 raw, recover0 lost-recovered, recover1
    // (with their resurvey) beside auf's abnormal-recovered (no resurvey here), sojourn baseline.
    const std::map<std::string, std::string> theirs_of = {
        {"raw", "survey0"}, {"lost_recovered", "recover0"}, {"abnormal_recovered", "recover1"}, {"baseline", "sojourn"}};
    for (const Localized& l : localized) {
      const ErrorSummary mine = SummarizeErrors(l.errors_m);
      nlohmann::json entry = {{"auf", {{"mean_m", mine.mean_m}, {"median_m", mine.median_m}, {"p80_m", mine.p80_m},
                                       {"max_m", mine.max_m}, {"scans", mine.count}}}};
      const bool pf_algorithm = l.algorithm.size() > 3 && l.algorithm.compare(l.algorithm.size() - 3, 3, "_pf") == 0;
      const std::string family = pf_algorithm ? l.algorithm.substr(0, l.algorithm.size() - 3) : l.algorithm;
      const std::filesystem::path file = site / "local_result" / (pf_algorithm ? "particle_fusion" : "pure_wifi") /
                                         (theirs_of.at(l.database) + "_" + family + ".csv");
      if (std::filesystem::exists(file)) {
        const ErrorSummary authors = SummarizeErrors(ReadAuthorsErrors(file));
        entry["authors"] = {{"mean_m", authors.mean_m}, {"median_m", authors.median_m}, {"p80_m", authors.p80_m},
                            {"max_m", authors.max_m}, {"scans", authors.count}, {"file", file.filename().string()}};
      }
      localization[l.database][l.algorithm] = entry;
      localization_errors[l.database][l.algorithm] = l.errors_m;
    }
  }
  return {{"site", site.filename().string()},
          {"scans", survey.scans.size()},
          {"abnormal", {{"auf", ours}, {"authors", theirs.size()}, {"both", both},
                        {"auf_share_also_authors", ours ? static_cast<double>(both) / static_cast<double>(ours) : 0.0},
                        {"authors_share_also_auf",
                         theirs.empty() ? 0.0 : static_cast<double>(both) / static_cast<double>(theirs.size())}}},
          {"lost_recovery", {{"auf", result.lost.recovered}, {"authors", theirs_recovered}, {"compared", compared},
                             {"rmse_vs_authors_db", compared ? std::sqrt(squared / static_cast<double>(compared)) : 0.0}}},
          {"map", {{"grid_points", map.scans.size()},
                   {"rmse_vs_authors_db", map_count ? std::sqrt(map_squared / static_cast<double>(map_count)) : 0.0},
                   {"per_ap", per_ap}}},
          {"map_values", {{"auf", auf_values}, {"authors", authors_values}}},
          {"localization", localization},
          {"particle_filter", {{"motion", request.pf_odometry ? "odometry" : "walking"},
                               {"walk_speed_mps", request.walk_speed_mps},
                               {"survey_pose_latency_s", request.pose_latency_s}}},
          {"localization_errors", localization_errors}};
}

std::filesystem::path WriteAuthorsRun(const std::vector<AuthorsComparisonRequest>& sites, const std::filesystem::path& out_dir) {
  if (sites.empty()) throw ConfigError("recover-authors: no site given");
  RunWriter writer(out_dir);
  writer.manifest()["job"] = "authors";
  nlohmann::json all = nlohmann::json::array();
  Metrics& metrics = writer.metrics();
  for (const AuthorsComparisonRequest& request : sites) {
    for (const char* file : {"resurveyed/survey0.csv", "resurveyed/outlier0.csv", "resurveyed/recover0.csv",
                             "fingerprint_map/recover0_mean.csv"}) {
      writer.RecordInputFile(request.site_dir / file);
    }
    writer.RecordInputFile(request.ap_list);
    const Stopwatch watch;
    nlohmann::json site = CompareWithAuthors(request);
    const double seconds = watch.Seconds();
    const std::string name = site["site"].get<std::string>();
    const std::string prefix = "authors." + name;
    metrics.Set(prefix + ".scans", site["scans"].get<double>());
    metrics.Set(prefix + ".abnormal_auf", site["abnormal"]["auf"].get<double>());
    metrics.Set(prefix + ".abnormal_authors", site["abnormal"]["authors"].get<double>());
    metrics.Set(prefix + ".abnormal_both", site["abnormal"]["both"].get<double>());
    metrics.Set(prefix + ".lost_recovered_auf", site["lost_recovery"]["auf"].get<double>());
    metrics.Set(prefix + ".lost_recovered_authors", site["lost_recovery"]["authors"].get<double>());
    metrics.Set(prefix + ".lost_rmse_vs_authors_db", site["lost_recovery"]["rmse_vs_authors_db"].get<double>());
    metrics.Set(prefix + ".map_rmse_vs_authors_db", site["map"]["rmse_vs_authors_db"].get<double>());
    metrics.Set("compute.authors." + name + "_s", seconds);
    for (const auto& [database, algorithms] : site["localization_errors"].items()) {
      for (const auto& [algorithm, errors] : algorithms.items()) {
        Localized l{database, algorithm, {}, {}, errors.get<std::vector<double>>(), {}};
        RecordLocalization(writer, name, l);
      }
    }
    site.erase("localization_errors");
    writer.RecordTiming("authors." + name, seconds);
    all.push_back(std::move(site));
  }
  WriteFileAtomically(writer.staging_dir() / "studies" / "authors.json", all.dump() + "\n");
  CommitWithReport(writer);
  return out_dir;
}

}  // namespace auf::gui
