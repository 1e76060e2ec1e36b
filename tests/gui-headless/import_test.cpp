// `auf import` on real-log formats end to end: reading, cleaning, pairing, recovery, maps,
// localization of a test set, the report, and `auf export` back into `auf import auf-export`.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "auf/core/io/map_io.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/gui/pipeline.hpp"
#include "cli_runner.hpp"
#include "support/test_support.hpp"

namespace auf::gui {
namespace {

namespace fs = std::filesystem;
using test::ReadText;
using test::CommandResult;
using test::RunAuf;
using test::TempDir;
using test::WriteText;

// A phone walking lanes over a 24 x 12 m floor with three dual-band APs (the 5 GHz BSSID the
// 2.4 GHz one + 0x10) and one single-band AP; 2.4 GHz readings are lost now and then. Values
// follow a log-distance law with a fixed pseudo-random ripple (deterministic).
std::string WalkLog(double t0, double offset_m, int lanes, int lost_every, double gain_db = 0) {
  const double ap_x[] = {3, 12, 21, 12}, ap_y[] = {3, 9, 4, 2};
  std::ostringstream csv;
  csv << "t_s,x_m,y_m,bssid,freq_mhz,rssi_dbm,ssid\n";
  int s = 0;
  for (int lane = 0; lane < lanes; ++lane) {
    for (int k = 0; k <= 24; ++k, ++s) {
      const double x = lane % 2 ? 24 - k : k, y = offset_m + lane * 12.0 / lanes;
      for (int a = 0; a < 4; ++a) {
        const double d = std::max(1.0, std::hypot(x - ap_x[a], y - ap_y[a]));
        const double ripple = 2.0 * std::sin(1.3 * x + 0.7 * y + a);
        const double rssi24 = std::round(-38 - 28 * std::log10(d) + ripple + gain_db);
        const char last = static_cast<char>('0' + a);
        csv << t0 + 2 * s << ',' << x << ',' << y << ",d4:94:e8:00:0" << last << ":00,2437,"
            << ((a + s) % lost_every == 0 ? std::string() : std::to_string(static_cast<int>(rssi24))) << ",lab\n";
        if (a < 3) {
          csv << t0 + 2 * s << ',' << x << ',' << y << ",d4:94:e8:00:0" << last << ":10,5180," << rssi24 - 7 << ",lab\n";
        }
      }
    }
  }
  return csv.str();
}

ImportRequest LabRequest(const TempDir& dir) {
  WriteText(dir / "survey.csv", WalkLog(1000, 0.5, 8, 7));
  WriteText(dir / "test.csv", WalkLog(5000, 1.25, 3, 5));
  ImportRequest request;
  request.format = "scanlog";
  request.scans = {dir / "survey.csv"};
  request.tests = {dir / "test.csv"};
  request.floor = "lab";
  return request;
}

TEST(Import, ScanLogRecoversMapsLocalizesAndReports) {
  TempDir dir;
  RunImport(LabRequest(dir), dir / "run");
  const RunFolder run(dir / "run");
  // Pairing by the +0x10 rule, from the BSSIDs and the scans: three dual-band APs, one single.
  EXPECT_EQ(run.metrics.Get("import.lab.dual_band_aps"), 3.0);
  EXPECT_EQ(run.metrics.Get("import.lab.aps"), 4.0);
  EXPECT_EQ(run.metrics.Get("recovery.lab.single_band_aps"), 1.0);
  EXPECT_GT(run.metrics.Get("recovery.lab.lost_recovered").value_or(std::nan("")), 10.0);
  EXPECT_GT(run.metrics.Get("gpmap.lab.grid_points").value_or(std::nan("")), 300.0);
  for (const char* db : {"raw", "lost_recovered", "abnormal_recovered"}) {
    for (const char* algorithm : {"knn", "bayes", "knn_pf", "bayes_pf"}) {
      const std::string key = std::string("localization.lab.") + db + "." + algorithm + ".mean_m";
      ASSERT_TRUE(run.metrics.Get(key).has_value()) << key;
      EXPECT_LT(run.metrics.Get(key).value_or(std::nan("")), 4.0) << key;  // a 24 x 12 m floor, 4 APs
    }
  }
  EXPECT_EQ(run.metrics.Get("localization.lab.test_scans"), 75.0);
  EXPECT_EQ(run.database->ReadFingerprintMaps().size(), 3u);
  const nlohmann::json summary = nlohmann::json::parse(ReadText(dir / "run" / "studies" / "import.json"));
  EXPECT_EQ(summary["pairs_by_rule"]["last octet +0x10"], 3);
  const std::string html = ReadText(dir / "run" / "report.html");
  EXPECT_NE(html.find("id=\"fig-table-import\""), std::string::npos);
  EXPECT_NE(html.find("fig-cdf-lost-recovery"), std::string::npos);
  EXPECT_NE(ReadText(dir / "run" / "floors" / "pairs.csv").find("d4:94:e8:00:01:00,d4:94:e8:00:01:10"), std::string::npos);
}

TEST(Import, WithAMapTheFloorIsSegmentedAndPlannedAsASimulatedOne) {
  TempDir dir;
  ImportRequest request = LabRequest(dir);
  // A 26 x 14 m room with walls, 0.1 m cells, around the lab's walk.
  OccupancyGrid map(260, 140, 0.1, Pose2d{Point2d(-1, -1), 0.0}, OccupancyGrid::kFree);
  for (int c = 0; c < 260; ++c) map.at({c, 0}) = map.at({c, 139}) = OccupancyGrid::kOccupied;
  for (int r = 0; r < 140; ++r) map.at({0, r}) = map.at({259, r}) = OccupancyGrid::kOccupied;
  WriteRosMap(map, dir / "lab.yaml");
  request.map = dir / "lab.yaml";
  RunImport(request, dir / "run");
  const RunFolder run(dir / "run");
  ASSERT_TRUE(run.metrics.Get("segmentation.lab.regions").has_value());
  EXPECT_EQ(run.metrics.Get("recovery.lab.regions"), run.metrics.Get("segmentation.lab.regions"));
  // The plan's 0.8 m grid over the room's reachable part, about 25 x 13 m: 510 points.
  EXPECT_GT(run.metrics.Get("gpmap.lab.grid_points").value_or(0), 450.0);
  EXPECT_LT(run.metrics.Get("gpmap.lab.grid_points").value_or(1e9), 600.0);
  EXPECT_LT(run.metrics.Get("localization.lab.abnormal_recovered.bayes_pf.mean_m").value_or(std::nan("")), 4.0);
  EXPECT_TRUE(fs::exists(dir / "run" / "floors" / "lab_plan.json"));
  EXPECT_NE(ReadText(dir / "run" / "report.html").find("<figure id=\"fig-regions-final\""), std::string::npos);
}

TEST(Import, ExportReimportsWithIdenticalValues) {
  TempDir dir;
  ImportRequest request = LabRequest(dir);
  request.tests.clear();
  RunImport(request, dir / "run");
  const auto files = ExportRun(dir / "run", "csv", dir / "csv");
  EXPECT_EQ(files.size(), 1u + 3u + 3u + 1u);  // aps, 3 databases, 3 maps, index
  ImportRequest back;
  back.format = "auf-export";
  back.scans = {dir / "csv"};
  RunImport(back, dir / "back");
  ExportRun(dir / "back", "csv", dir / "csv2");
  for (const fs::path& file : files) {
    EXPECT_EQ(ReadText(file), ReadText(dir / "csv2" / file.filename())) << file.filename();
  }
  const RunFolder original(dir / "run"), reimported(dir / "back");
  const auto a = original.database->ReadDatabases(), b = reimported.database->ReadDatabases();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].database == b[i].database) << a[i].name;
  const auto ma = original.database->ReadFingerprintMaps(), mb = reimported.database->ReadFingerprintMaps();
  ASSERT_EQ(ma.size(), mb.size());
  for (std::size_t i = 0; i < ma.size(); ++i) {
    EXPECT_EQ(ma[i].map.points_m, mb[i].map.points_m);
    for (std::size_t k = 0; k < ma[i].map.mean_dbm.size(); ++k) {
      const double x = ma[i].map.mean_dbm[k], y = mb[i].map.mean_dbm[k];
      ASSERT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << ma[i].name << " value " << k;
    }
  }
  // json and geojson: one document, and one feature per grid point of the final map.
  ExportRun(dir / "run", "json", dir / "json");
  const nlohmann::json doc = nlohmann::json::parse(ReadText(dir / "json" / "export.json"));
  EXPECT_EQ(doc["floors"][0]["maps"]["abnormal_recovered"]["points"].size(), ma.back().map.points_m.size());
  ExportRun(dir / "run", "geojson", dir / "geo");
  const nlohmann::json geo = nlohmann::json::parse(ReadText(dir / "geo" / "lab_grid_abnormal_recovered.geojson"));
  EXPECT_EQ(geo["type"], "FeatureCollection");
  EXPECT_EQ(geo["features"].size(), ma.back().map.points_m.size());
}

TEST(Import, StrictRejectsAMalformedRowThatLenientSkipsAndCounts) {
  TempDir dir;
  ImportRequest request = LabRequest(dir);
  request.tests.clear();
  request.recover = false;
  std::string text = ReadText(dir / "survey.csv");
  text.insert(text.find('\n') + 1, "1000,0.5,0.5,d4:94:e8:00:00:00,2437,-45x,lab\n");
  WriteText(dir / "survey.csv", text);
  request.strict = true;
  try {
    RunImport(request, dir / "strict");
    ADD_FAILURE() << "strict import accepted a malformed row";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_EQ(e.field(), "rssi_dbm");
  }
  EXPECT_FALSE(fs::exists(dir / "strict"));
  request.strict = false;
  RunImport(request, dir / "lenient");
  const RunFolder run(dir / "lenient");
  EXPECT_EQ(run.metrics.Get("import.rows_skipped"), 1.0);
  const nlohmann::json summary = nlohmann::json::parse(ReadText(dir / "lenient" / "studies" / "import.json"));
  ASSERT_EQ(summary["skipped_messages"].size(), 1u);
  EXPECT_NE(summary["skipped_messages"][0].get<std::string>().find("survey.csv:2: field 'rssi_dbm'"), std::string::npos);
}

TEST(Import, PoseLatencyRetimesTheLogsOwnPoses) {
  TempDir dir;
  ImportRequest request = LabRequest(dir);
  request.tests.clear();
  request.recover = false;
  RunImport(request, dir / "plain");
  request.pose_latency_s = 2.0;  // one scan period: each scan takes the previous scan's pose
  RunImport(request, dir / "late");
  const auto plain = RunFolder(dir / "plain").database->ReadSurveys().at(0).scans;
  const auto late = RunFolder(dir / "late").database->ReadSurveys().at(0).scans;
  ASSERT_EQ(late.size() + 1, plain.size());  // the first scan has no pose 2 s before it
  for (std::size_t i = 0; i < late.size(); ++i) {
    EXPECT_EQ(late[i].t_s, plain[i + 1].t_s);
    EXPECT_EQ(late[i].pose_in_map.position_m, plain[i].pose_in_map.position_m) << i;
  }
  EXPECT_EQ(RunFolder(dir / "late").metrics.Get("import.excluded.outside_trajectory.scans"), 1.0);
}


// --pf-odometry: the filter follows the test log's own displacements (a robot's odometry)
// instead of walking at a pedestrian's speed, and the single-scan estimates are unchanged.
TEST(Import, PfOdometryFollowsTheTestLogsPoses) {
  TempDir dir;
  RunImport(LabRequest(dir), dir / "walking");
  ImportRequest odometry = LabRequest(dir);
  odometry.pf_odometry = true;
  RunImport(odometry, dir / "odometry");
  const RunFolder walking(dir / "walking"), followed(dir / "odometry");
  EXPECT_EQ(followed.manifest["import"]["pf_odometry"], true);
  for (const char* db : {"raw", "lost_recovered", "abnormal_recovered"}) {
    SCOPED_TRACE(db);
    const std::string key = std::string("localization.lab.") + db + ".";
    EXPECT_EQ(followed.metrics.Get(key + "bayes.mean_m"), walking.metrics.Get(key + "bayes.mean_m"));
    const double pf = followed.metrics.Get(key + "bayes_pf.mean_m").value_or(99);
    RecordProperty(std::string(db) + "_bayes_pf", std::to_string(pf) + " with odometry, " +
                                                      std::to_string(walking.metrics.Get(key + "bayes_pf.mean_m").value_or(99)) +
                                                      " walking");
    EXPECT_LT(pf, walking.metrics.Get(key + "bayes_pf.mean_m").value_or(0));
    EXPECT_LT(pf, followed.metrics.Get(key + "bayes.mean_m").value_or(0));
  }
}

// A test phone that reads 4 dB low: --calibrate-walks finds the offset from the walk and the
// walk localizes better for it; --weak-in-range drops the single-band AP's lost readings (weak
// fills among its heard ones) and leaves the localization of the heard readings to the maps.
TEST(Import, CalibratedWalksAndWeakFillsInRange) {
  TempDir dir;
  ImportRequest plain = LabRequest(dir);
  WriteText(dir / "test.csv", WalkLog(5000, 1.25, 3, 5, -4.0));
  RunImport(plain, dir / "plain");
  ImportRequest calibrated = plain;
  calibrated.calibrate_walks = true;
  calibrated.weak_in_range = true;
  RunImport(calibrated, dir / "calibrated");
  const RunFolder before(dir / "plain"), after(dir / "calibrated");
  EXPECT_EQ(after.manifest["import"]["calibrate_walks"], true);
  EXPECT_EQ(after.manifest["import"]["weak_in_range"], true);
  EXPECT_FALSE(before.metrics.Get("recovery.lab.weak_in_range").has_value());
  EXPECT_GT(after.metrics.Get("recovery.lab.weak_in_range").value_or(0), 10);
  EXPECT_FALSE(before.metrics.Get("localization.lab.raw.device_offset_db").has_value());
  for (const char* db : {"raw", "lost_recovered", "abnormal_recovered"}) {
    SCOPED_TRACE(db);
    const std::string key = std::string("localization.lab.") + db + ".";
    EXPECT_NEAR(after.metrics.Get(key + "device_offset_db").value_or(0), -4.0, 1.5);
    const double was = before.metrics.Get(key + "bayes.mean_m").value_or(0);
    const double now = after.metrics.Get(key + "bayes.mean_m").value_or(99);
    RecordProperty(std::string(db) + "_bayes", std::to_string(was) + " -> " + std::to_string(now) + " m");
    EXPECT_LT(now, was);
  }
}

TEST(ImportCli, PairsStrictAndExport) {
  TempDir dir;
  LabRequest(dir);
  const CommandResult pairs = RunAuf("pairs " + (dir / "survey.csv").string(), dir.path());
  ASSERT_EQ(pairs.exit_code, 0) << pairs.err;
  EXPECT_NE(pairs.out.find("d4:94:e8:00:02:00,d4:94:e8:00:02:10,"), std::string::npos) << pairs.out;
  EXPECT_NE(pairs.out.find("# 3 pairs from 4 radios at 2.4 GHz and 3 at 5 GHz"), std::string::npos) << pairs.out;
  WriteText(dir / "bad.csv", "t_s,x_m,y_m,bssid,band,rssi_dbm\n1,0,0,d4:94:e8:00:00:00,2.4,-40\n2,0,0,d4:94:e8:00:00:00,2.4,loud\n");
  const CommandResult strict = RunAuf("import scanlog " + (dir / "bad.csv").string() + " --strict --no-recovery --out " +
                                          (dir / "bad").string(), dir.path());
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_NE(strict.err.find("bad.csv:3: field 'rssi_dbm'"), std::string::npos) << strict.err;
  const CommandResult run = RunAuf("-q import scanlog " + (dir / "survey.csv").string() + " --test " + (dir / "test.csv").string() +
                                       " --walk-speed 0.5 --out " + (dir / "run").string(), dir.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(RunFolder(dir / "run").manifest["import"]["walk_speed_mps"], 0.5);
  ImportRequest pedestrian = LabRequest(dir);
  RunImport(pedestrian, dir / "pedestrian");
  EXPECT_NE(RunFolder(dir / "run").metrics.Get("localization.F1.raw.bayes_pf.mean_m"),
            RunFolder(dir / "pedestrian").metrics.Get("localization.lab.raw.bayes_pf.mean_m"))
      << "the walking speed reaches the filter";
  EXPECT_EQ(RunFolder(dir / "run").metrics.Get("localization.F1.raw.bayes.mean_m"),
            RunFolder(dir / "pedestrian").metrics.Get("localization.lab.raw.bayes.mean_m"));
  const CommandResult exported = RunAuf("export " + (dir / "run").string() + " --format geojson --out " + (dir / "geo").string(), dir.path());
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_NE(exported.out.find("F1_grid_abnormal_recovered.geojson"), std::string::npos) << exported.out;
  const CommandResult wrong = RunAuf("export " + (dir / "run").string() + " --format kml --out " + (dir / "kml").string(), dir.path());
  EXPECT_EQ(wrong.exit_code, 2);
}

// Every dataset of ../shared/data/wifi imports without hand edits and gets a report.
TEST(Import, EverySharedDatasetImportsAndGetsAReport) {
  AUF_SKIP_WITHOUT_SHARED_DATA(shared);
  const fs::path wifi = shared / "wifi";
  TempDir dir;
  struct Case {
    std::string name, format;
    std::vector<fs::path> scans, tests;
    fs::path pairs, ap_list;
    bool recover;
    std::string metric;  // a metric the run must have
  };
  const fs::path uji = wifi / "uji_lib_longterm" / "db", um = wifi / "um_dsi_longterm" / "site_surveys";
  const std::vector<Case> cases = {
      {"dsi1", "wide", {wifi / "dsi1_moreira2020" / "Train.csv"}, {wifi / "dsi1_moreira2020" / "Test.csv"}, {}, {}, true,
       "localization.B1F1.raw.knn.mean_m"},
      {"sod", "wide", {wifi / "sodindoorloc_cetc331" / "Training_CETC331.csv"}, {wifi / "sodindoorloc_cetc331" / "Testing_CETC331.csv"},
       wifi / "sodindoorloc_cetc331" / "preinstalled_aps_CETC331.csv", {}, true, "localization.B1F2.lost_recovered.knn.mean_m"},
      {"uji", "uji-lib", {uji / "01"}, {uji / "01", uji / "05"}, {}, {}, true, "localization.F3-m05.raw.knn.mean_m"},
      {"umdsi", "um-dsi", {um / "2019-06-11"}, {um / "2019-02-19"}, {}, {}, false, "import.F1.scans"},
      {"msft", "msft", {wifi / "msft_indoor_site1_f1" / "path_data_files"}, {}, {}, {}, false, "import.F1.dual_band_aps"},
      {"auf", "auf-wide", {wifi / "auf_sldai_robot" / "3F_square" / "resurveyed" / "survey0.csv"},
       {wifi / "auf_sldai_robot" / "3F_square" / "test" / "survey0.csv"}, {}, wifi / "auf_sldai_robot" / "AP.txt", true,
       "localization.F1.lost_recovered.bayes_pf.mean_m"},
  };
  for (const Case& c : cases) {
    ImportRequest request;
    request.format = c.format;
    request.scans = c.scans;
    request.tests = c.tests;
    request.pairs = c.pairs;
    request.ap_list = c.ap_list;
    request.recover = c.recover;
    RunImport(request, dir / c.name);
    const RunFolder run(dir / c.name);
    EXPECT_TRUE(run.metrics.Get(c.metric).has_value()) << c.name << ": " << c.metric;
    EXPECT_NE(ReadText(dir / c.name / "report.html").find("fig-table-import"), std::string::npos) << c.name;
    EXPECT_EQ(run.metrics.Get("import.rows_skipped"), c.name == "msft" ? 1.0 : 0.0) << c.name;  // msft: one empty path file
  }
  // Pairing: SODIndoorLoc's explicit table, 26 dual-band APs per floor.
  EXPECT_EQ(RunFolder(dir / "sod").metrics.Get("import.B1F1.dual_band_aps"), 26.0);
  // Literature sanity (dataset READMEs, KNN K=2 on raw fingerprints): DSI1 5.10 m, CETC331 2.83 m.
  EXPECT_LT(RunFolder(dir / "dsi1").metrics.Get("localization.B1F1.raw.knn.mean_m").value_or(std::nan("")), 5.10);
  EXPECT_LT(RunFolder(dir / "sod").metrics.Get("localization.B1F2.raw.knn.mean_m").value_or(std::nan("")), 2.83);
}

}  // namespace
}  // namespace auf::gui
