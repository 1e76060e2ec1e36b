// End-to-end: the jobs behind `auf demo`, `auf run`, `auf import`, `auf info`, through the
// library and through the real `auf` binary (exit codes and one-line errors).

#include <gtest/gtest.h>

#include <set>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "auf/core/error.hpp"
#include "auf/core/io/map_io.hpp"
#include "auf/core/io/raster_image_io.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/gui/pipeline.hpp"
#include "auf/robot/map_discovery/discovery.hpp"
#include "auf/render/image.hpp"
#include "auf/robot/segmentation/maoris.hpp"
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

constexpr const char* kSmallScenario = R"(name: small
seed: 5
floors:
  - name: A
    layout: corridors
    width_m: 50
    height_m: 60
    resolution_m: 0.1
    access_points: 6
  - name: B
    layout: square
    width_m: 50
    height_m: 60
    resolution_m: 0.1
    access_points: 5
)";


nlohmann::json NonComputeMetrics(const fs::path& run) {
  nlohmann::json metrics = nlohmann::json::parse(ReadText(run / "metrics.json"));
  nlohmann::json kept = nlohmann::json::object();
  for (const auto& [key, value] : metrics.items()) {
    if (key.rfind("compute.", 0) != 0) kept[key] = value;
  }
  return kept;
}

TEST(Pipeline, ScenarioRunWritesACompleteFolder) {
  TempDir dir;
  const ScenarioParams params = ParseScenarioYaml(kSmallScenario, "small.yaml");
  RunScenario(params, dir / "run", {});
  for (const char* file : {"run.sqlite", "manifest.json", "metrics.json", "floors/A.yaml",
                           "floors/A.pgm", "floors/A_aps.csv", "floors/B.yaml", "floors/B_aps.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / file)) << file;
  }
  const RunFolder run(dir / "run");
  EXPECT_EQ(run.manifest["seed"], 5);
  EXPECT_EQ(run.manifest["scenario"]["floors"][1]["layout"], "square");
  EXPECT_TRUE(run.manifest["stage_timings_s"].contains("floor.A"));
  EXPECT_EQ(run.metrics.Get("floor.A.aps"), 6.0);
  EXPECT_EQ(run.metrics.Get("floor.B.dual_band_aps"), 5.0);
  EXPECT_GT(*run.metrics.Get("floor.B.free_area_m2"), 1500.0);
  EXPECT_GT(*run.metrics.Get("floor.A.rooms.office"), 10.0);
  const auto floors = run.database->ReadFloors();
  ASSERT_EQ(floors.size(), 2u);
  // The stored map and the ROS map files are the same grid.
  EXPECT_EQ(ReadRosMap(dir / "run" / "floors" / "B.yaml"), floors[1].map);
  EXPECT_EQ(ReadApTableCsv(dir / "run" / "floors" / "A_aps.csv").size(), 6u);
  EXPECT_NE(DescribeRun(dir / "run").find("B         map 520 x 620 cells"), std::string::npos)
      << DescribeRun(dir / "run");
}

TEST(Pipeline, FailingRunLeavesThePreviousRunAsItWas) {
  TempDir dir;
  const ScenarioParams good = ParseScenarioYaml(kSmallScenario, "small.yaml");
  RunScenario(good, dir / "run", {});
  const std::string before = ReadText(dir / "run" / "metrics.json");
  ScenarioParams bad = good;
  bad.floors[1].layout = FloorLayout::kMap;
  bad.floors[1].map_file = (dir / "missing.yaml").string();
  EXPECT_THROW(RunScenario(bad, dir / "run", {}), IoError);
  EXPECT_EQ(ReadText(dir / "run" / "metrics.json"), before);
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "run") << "leftover " << entry.path();
  }
}

TEST(Pipeline, MapFloorWithApTableRuns) {
  TempDir dir;
  const ScenarioParams generated = ParseScenarioYaml(kSmallScenario, "small.yaml");
  RunScenario(generated, dir / "gen", {});
  WriteText(dir / "site.yaml", "name: site\nfloors:\n  - name: L\n    layout: map\n"
                               "    map_file: gen/floors/A.yaml\n    ap_table_file: gen/floors/A_aps.csv\n");
  const ScenarioParams params = LoadScenarioYaml(dir / "site.yaml");
  RunScenario(params, dir / "site", dir / "site.yaml");
  const RunFolder run(dir / "site");
  EXPECT_EQ(run.metrics.Get("floor.L.aps"), 6.0);
  EXPECT_EQ(run.metrics.Get("floor.L.free_area_m2"), RunFolder(dir / "gen").metrics.Get("floor.A.free_area_m2"));
  EXPECT_EQ(run.manifest["inputs"].size(), 3u);  // scenario, map, AP table, each hashed
}

TEST(Pipeline, ScanLogImportRoundTripsThroughTheStore) {
  TempDir dir;
  WriteText(dir / "aps.csv", "name,ssid,bssid_24,bssid_5,x_m,y_m\nAP1,dept,aa:bb:cc:00:00:00,aa:bb:cc:00:00:10,1,2\n");
  WriteText(dir / "log.csv", "t_s,x_m,y_m,bssid,band,rssi_dbm\n"
                             "100,0,0,aa:bb:cc:00:00:00,2.4,-40\n100,0,0,aa:bb:cc:00:00:10,5,\n"
                             "103,1,0,aa:bb:cc:00:00:00,2.4,-43\n103,1,0,aa:bb:cc:00:00:10,5,-51\n");
  ImportRequest request;
  request.format = "scanlog";
  request.scans = {dir / "log.csv"};
  request.ap_table = dir / "aps.csv";
  request.floor = "lab";
  request.recover = false;  // two scans: nothing to fit
  request.method = SurveyMethod::kWithoutSojourn;
  RunImport(request, dir / "run");
  const RunFolder run(dir / "run");
  EXPECT_EQ(run.metrics.Get("import.lab.scans"), 2.0);
  EXPECT_EQ(run.metrics.Get("import.lab.readings_lost"), 1.0);
  EXPECT_EQ(run.metrics.Get("import.lab.dual_band_aps"), 1.0);
  const auto surveys = run.database->ReadSurveys();
  ASSERT_EQ(surveys.size(), 1u);
  EXPECT_EQ(surveys[0].method, SurveyMethod::kWithoutSojourn);
  EXPECT_DOUBLE_EQ(surveys[0].duration_s, 3.0);
  EXPECT_EQ(surveys[0].scans, ReadScanLogCsv(dir / "log.csv", {ReadApTableCsv(dir / "aps.csv"), {}}).scans);
}

TEST(Cli, DemoTwiceWithTheSameSeedGivesTheSameMetricsAndDatabase) {
  TempDir dir;
  const CommandResult first = RunAuf("demo --seed 7 --out " + (dir / "a").string(), dir.path());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("run folder: "), std::string::npos) << first.out;
  const CommandResult second = RunAuf("-q demo --seed 7 --out " + (dir / "b").string(), dir.path());
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(NonComputeMetrics(dir / "a"), NonComputeMetrics(dir / "b"));
  EXPECT_EQ(NonComputeMetrics(dir / "a")["floor.3F.map_width_m"], 72.0);
  EXPECT_EQ(ReadText(dir / "a" / "studies" / "radio.json"), ReadText(dir / "b" / "studies" / "radio.json"));
  for (const char* figure : {"band-traces.png", "heatmap-moving.png", "day-shift.svg"}) {
    EXPECT_EQ(ReadText(dir / "a" / "figures" / figure), ReadText(dir / "b" / "figures" / figure)) << figure;
  }
  const RunFolder a(dir / "a"), b(dir / "b");
  const auto fa = a.database->ReadFloors(), fb = b.database->ReadFloors();
  ASSERT_EQ(fa.size(), 2u);
  for (std::size_t i = 0; i < fa.size(); ++i) {
    EXPECT_EQ(fa[i].map, fb[i].map);
    EXPECT_EQ(fa[i].aps, fb[i].aps);
  }
  EXPECT_EQ(ReadText(dir / "a" / "floors" / "6F.pgm"), ReadText(dir / "b" / "floors" / "6F.pgm"));
  const CommandResult other = RunAuf("-q demo --seed 8 --out " + (dir / "c").string(), dir.path());
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(NonComputeMetrics(dir / "a"), NonComputeMetrics(dir / "c"));

  const CommandResult info = RunAuf("info " + (dir / "a").string(), dir.path());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("3F        map 1440 x 1840 cells at 0.05 m"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("seed       7"), std::string::npos) << info.out;
}

// Issue 4's targets on the default scenario (seed 1): the statistics emerge from the simulated
// world, computed as from real scans.
TEST(Cli, DefaultScenarioRadioStatisticsMeetThePapersObservations) {
  TempDir dir;
  const CommandResult result = RunAuf("-q study radio --out " + (dir / "run").string(), dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json m = NonComputeMetrics(dir / "run");
  EXPECT_GE(m["radio.band_trace_r"].get<double>(), 0.85);
  EXPECT_LE(m["radio.band_trace_r"].get<double>(), 0.96);
  for (const char* key : {"radio.loss_ratio_strong_24", "radio.loss_ratio_strong_5"}) {
    EXPECT_GE(m[key].get<double>(), 0.03) << key;
    EXPECT_LE(m[key].get<double>(), 0.30) << key;
  }
  EXPECT_GT(m["radio.both_lost_weak_share"].get<double>(), 0.8);
  EXPECT_GE(m["radio.diff_fit_r2"].get<double>(), 0.9);
  EXPECT_LE(m["radio.day_shift_residual_db"].get<double>(), 2.5);
  const std::string html = ReadText(dir / "run" / "report.html");
  for (const char* id : {"loss-ratio", "mean-rssi-fixed", "band-traces", "band-difference", "band-difference-fit",
                         "day-shift", "heatmap-sojourn-9s", "heatmap-sojourn-3s", "heatmap-moving", "sojourn-vs-moving"}) {
    EXPECT_NE(html.find(std::string("<figure id=\"fig-") + id + "\""), std::string::npos) << id;
  }
}

TEST(Cli, BadInputExitsTwoWithOneLineNamingFileLineAndField) {
  TempDir dir;
  WriteText(dir / "s.yaml", "name: x\nfloors:\n  - name: A\n    width_m: 30\n    colour: red\n");
  const CommandResult result = RunAuf("run " + (dir / "s.yaml").string() + " --out " + (dir / "r").string(), dir.path());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err, "auf: error: " + (dir / "s.yaml").string() +
                            ":5: field 'floors[0].colour' unknown key (known keys: name, layout, "
                            "width_m, height_m, resolution_m, access_points, map_file, "
                            "ap_table_file)\n");
  EXPECT_FALSE(fs::exists(dir / "r"));
  const CommandResult missing = RunAuf("info " + (dir / "nothing").string(), dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("not a folder"), std::string::npos) << missing.err;
  const CommandResult usage = RunAuf("frobnicate", dir.path());
  EXPECT_NE(usage.exit_code, 0);
  const CommandResult help = RunAuf("import auf-wide --help", dir.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--ap-list"), std::string::npos);
}

TEST(Cli, RosMapImportStoresTheMapAlone) {
  TempDir dir;
  RunScenario(ParseScenarioYaml(kSmallScenario, "small.yaml"), dir / "gen", {});
  const CommandResult result = RunAuf("import ros-map " + (dir / "gen" / "floors" / "A.yaml").string() +
                                          " --floor lab --out " + (dir / "map").string(),
                                      dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const RunFolder run(dir / "map");
  const auto floors = run.database->ReadFloors();
  ASSERT_EQ(floors.size(), 1u);
  EXPECT_EQ(floors[0].name, "lab");
  EXPECT_EQ(floors[0].map, RunFolder(dir / "gen").database->ReadFloors()[0].map);
  EXPECT_EQ(run.metrics.Get("floor.lab.free_area_m2"),
            RunFolder(dir / "gen").metrics.Get("floor.A.free_area_m2"));
}

TEST(Cli, PrintScenarioIsTheEmbeddedDefaultAndRunsAsAFile) {
  TempDir dir;
  const CommandResult printed = RunAuf("demo --print-scenario", dir.path());
  ASSERT_EQ(printed.exit_code, 0);
  EXPECT_EQ(printed.out, std::string(DefaultScenarioYaml()));
  WriteText(dir / "default.yaml", printed.out);
  const CommandResult from_file = RunAuf("-q run " + (dir / "default.yaml").string() + " --out " +
                                             (dir / "file").string(), dir.path());
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  const CommandResult demo = RunAuf("-q demo --out " + (dir / "demo").string(), dir.path());
  ASSERT_EQ(demo.exit_code, 0) << demo.err;
  EXPECT_EQ(NonComputeMetrics(dir / "file"), NonComputeMetrics(dir / "demo"));
}

TEST(Cli, DemoWritesItsReportInsideTheRunFolder) {
  TempDir dir;
  const CommandResult result = RunAuf("-q demo --out " + (dir / "run").string(), dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("report:     " + (dir / "run" / "report.html").string()), std::string::npos) << result.out;
  EXPECT_TRUE(fs::exists(dir / "run" / "figures" / "floor-plan-3F.png"));
  const std::string html = ReadText(dir / "run" / "report.html");
  EXPECT_NE(html.find("id=\"fig-floor-plan\""), std::string::npos);
  // The report is built before the staging folder is renamed, yet names the final folder.
  EXPECT_NE(html.find("<th>run folder</th><td><code>run</code></td>"), std::string::npos);
  EXPECT_EQ(html.find("staging"), std::string::npos);
  // `auf report` rewrites it to another place with the same figures.
  const CommandResult again = RunAuf("report " + (dir / "run").string() + " --out " + (dir / "copy" / "r.html").string(), dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(ReadText(dir / "copy" / "figures" / "floor-plan-6F.png"), ReadText(dir / "run" / "figures" / "floor-plan-6F.png"));
}

TEST(Cli, ImageDiffExitCodes) {
  TempDir dir;
  const CommandResult a = RunAuf("-q demo --seed 1 --out " + (dir / "a").string(), dir.path());
  const CommandResult b = RunAuf("-q demo --seed 2 --out " + (dir / "b").string(), dir.path());
  ASSERT_EQ(a.exit_code + b.exit_code, 0);
  const std::string a3 = (dir / "a" / "figures" / "floor-plan-3F.png").string();
  const std::string b3 = (dir / "b" / "figures" / "floor-plan-3F.png").string();
  const CommandResult same = RunAuf("image-diff " + a3 + " " + a3, dir.path());
  EXPECT_EQ(same.exit_code, 0);
  EXPECT_NE(same.out.find("same: 0 of"), std::string::npos) << same.out;
  const CommandResult different = RunAuf("image-diff " + a3 + " " + b3 + " --diff " + (dir / "d.png").string(), dir.path());
  EXPECT_EQ(different.exit_code, 1);
  EXPECT_NE(different.out.find("pixels different"), std::string::npos) << different.out;
  EXPECT_TRUE(fs::exists(dir / "d.png"));
  const CommandResult tolerated = RunAuf("image-diff " + a3 + " " + b3 + " --max-diff-ratio 0.5", dir.path());
  EXPECT_EQ(tolerated.exit_code, 0) << tolerated.out;
  WriteText(dir / "small.png", render::EncodePng(render::Image(10, 10)));
  const CommandResult mismatch = RunAuf("image-diff " + a3 + " " + (dir / "small.png").string(), dir.path());
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_NE(mismatch.err.find("size mismatch"), std::string::npos) << mismatch.err;
  WriteText(dir / "broken.png", "not a png");
  const CommandResult unreadable = RunAuf("image-diff " + a3 + " " + (dir / "broken.png").string(), dir.path());
  EXPECT_EQ(unreadable.exit_code, 2);
  EXPECT_NE(unreadable.err.find("broken.png: not a readable PNG"), std::string::npos) << unreadable.err;
  const CommandResult missing = RunAuf("image-diff " + a3 + " " + (dir / "nothing.png").string(), dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  const CommandResult both = RunAuf("image-diff " + a3 + " " + b3 + " --max-diff-pixels 3 --max-diff-ratio 0.1", dir.path());
  EXPECT_NE(both.exit_code, 0);  // mutually exclusive options
}

TEST(Cli, ImageDiffFolderModeSummaryAndUpdate) {
  TempDir dir;
  ASSERT_EQ(RunAuf("-q demo --seed 1 --out " + (dir / "a").string(), dir.path()).exit_code, 0);
  ASSERT_EQ(RunAuf("-q demo --seed 2 --out " + (dir / "b").string(), dir.path()).exit_code, 0);
  // The two floor plans of each run (other figures' names depend on the seed).
  fs::create_directories(dir / "expected");
  fs::create_directories(dir / "actual");
  for (const char* name : {"floor-plan-3F.png", "floor-plan-6F.png"}) {
    fs::copy_file(dir / "a" / "figures" / name, dir / "expected" / name);
    fs::copy_file(dir / "b" / "figures" / name, dir / "actual" / name);
  }
  fs::copy_file(dir / "actual" / "floor-plan-3F.png", dir / "actual" / "extra.png");
  const std::string folders = (dir / "expected").string() + " " + (dir / "actual").string();
  const CommandResult failing = RunAuf("image-diff " + folders + " --diff " + (dir / "summary.html").string(), dir.path());
  EXPECT_EQ(failing.exit_code, 1);
  EXPECT_NE(failing.out.find("new: extra.png"), std::string::npos) << failing.out;
  EXPECT_NE(failing.out.find("different: floor-plan-6F.png"), std::string::npos) << failing.out;
  const std::string summary = ReadText(dir / "summary.html");
  EXPECT_NE(summary.find("3 image(s), 3 failure(s)"), std::string::npos);
  EXPECT_NE(summary.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(summary.find("http"), std::string::npos);
  // Baselines are untouched without --update, replaced with it.
  EXPECT_EQ(ReadText(dir / "expected" / "floor-plan-6F.png"), ReadText(dir / "a" / "figures" / "floor-plan-6F.png"));
  const CommandResult update = RunAuf("image-diff " + folders + " --update --diff " + (dir / "s2.html").string(), dir.path());
  EXPECT_EQ(update.exit_code, 0) << update.out;
  EXPECT_EQ(ReadText(dir / "expected" / "floor-plan-6F.png"), ReadText(dir / "actual" / "floor-plan-6F.png"));
  EXPECT_TRUE(fs::exists(dir / "expected" / "extra.png"));
  EXPECT_EQ(RunAuf("image-diff " + folders + " --diff " + (dir / "s3.html").string(), dir.path()).exit_code, 0);
}

TEST(Cli, CompareWritesOnePageAndNeedsTwoRuns) {
  TempDir dir;
  ASSERT_EQ(RunAuf("-q demo --seed 1 --out " + (dir / "a").string(), dir.path()).exit_code, 0);
  ASSERT_EQ(RunAuf("-q demo --seed 2 --out " + (dir / "b").string(), dir.path()).exit_code, 0);
  const CommandResult result = RunAuf("compare " + (dir / "a").string() + " " + (dir / "b").string() + " " +
                                          (dir / "a").string() + " --out " + (dir / "cmp").string(),
                                      dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string html = ReadText(dir / "cmp" / "compare.html");
  EXPECT_NE(html.find("auf compare: 3 runs"), std::string::npos);
  EXPECT_NE(html.find("<th class=\"num\">a#2</th>"), std::string::npos);  // duplicate folder made unique
  EXPECT_TRUE(fs::exists(dir / "cmp" / "compare_metrics.csv"));
  const CommandResult one = RunAuf("compare " + (dir / "a").string() + " --out " + (dir / "x").string(), dir.path());
  EXPECT_NE(one.exit_code, 0);
  const CommandResult missing = RunAuf("compare " + (dir / "a").string() + " " + (dir / "nope").string() +
                                           " --out " + (dir / "y").string(), dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("not a folder"), std::string::npos) << missing.err;
}

// The statistics of the AuF authors' own surveys, computed by auf, against the values the
// dataset's README computed independently (pooled r 0.92 square / 0.67-0.74 corridor,
// P(2.4 lost | 5 heard) 0.22-0.31, P(5 lost | 2.4 heard) 0.02-0.15, 2.4 GHz 5-11 dB stronger).
TEST(CliRealData, RadioStatisticsOfTheAuthorsSurveysBesideTheSimulation) {
  AUF_SKIP_WITHOUT_SHARED_DATA(shared);
  const fs::path site = shared / "wifi" / "auf_sldai_robot";
  if (!fs::exists(site / "AP.txt")) GTEST_SKIP() << "auf_sldai_robot is absent";
  TempDir dir;
  for (const char* name : {"3F_square", "3F_corridor"}) {
    const CommandResult imported =
        RunAuf("-q import auf-wide " + (site / name / "resurveyed" / "survey0.csv").string() + " --ap-list " +
                   (site / "AP.txt").string() + " --floor " + name + " --out " + (dir / name).string(),
               dir.path());
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
  }
  const CommandResult study = RunAuf("-q study radio --from " + (dir / "3F_square").string() + " --from " +
                                         (dir / "3F_corridor").string() + " --out " + (dir / "study").string(),
                                     dir.path());
  ASSERT_EQ(study.exit_code, 0) << study.err;
  const nlohmann::json m = NonComputeMetrics(dir / "study");
  EXPECT_NEAR(m["radio.real.3F_square.pooled_r"].get<double>(), 0.92, 0.02);
  EXPECT_GT(m["radio.real.3F_corridor.pooled_r"].get<double>(), 0.65);
  EXPECT_LT(m["radio.real.3F_corridor.pooled_r"].get<double>(), 0.80);
  for (const char* s : {"3F_square", "3F_corridor"}) {
    const std::string p = std::string("radio.real.") + s;
    EXPECT_GE(m[p + ".p_24_lost_given_5"].get<double>(), 0.22) << s;
    EXPECT_LE(m[p + ".p_24_lost_given_5"].get<double>(), 0.31) << s;
    EXPECT_GE(m[p + ".p_5_lost_given_24"].get<double>(), 0.02) << s;
    EXPECT_LE(m[p + ".p_5_lost_given_24"].get<double>(), 0.15) << s;
    EXPECT_GE(m[p + ".mean_difference_db"].get<double>(), 5.0) << s;
    EXPECT_LE(m[p + ".mean_difference_db"].get<double>(), 11.0) << s;
  }
  const std::string html = ReadText(dir / "study" / "report.html");
  EXPECT_NE(html.find("real: 3F_square"), std::string::npos);
  EXPECT_NE(html.find("simulated 3F floor survey"), std::string::npos);
}

TEST(CliRealData, ImportsTheAuthorsSquareSurvey) {
  AUF_SKIP_WITHOUT_SHARED_DATA(shared);
  const fs::path site = shared / "wifi" / "auf_sldai_robot";
  if (!fs::exists(site / "AP.txt")) GTEST_SKIP() << "auf_sldai_robot is absent";
  TempDir dir;
  const CommandResult result =
      RunAuf("import auf-wide " + (site / "3F_square" / "resurveyed" / "survey0.csv").string() +
                 " --ap-list " + (site / "AP.txt").string() + " --floor 3F_square --method " +
                 "without-sojourn --out " + (dir / "run").string(),
             dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const RunFolder run(dir / "run");
  EXPECT_EQ(run.metrics.Get("import.3F_square.scans"), 86.0);
  EXPECT_EQ(run.metrics.Get("import.3F_square.dual_band_aps"), 19.0);
  EXPECT_EQ(run.manifest["inputs"].size(), 2u);
}

}  // namespace
}  // namespace auf::gui

namespace auf::gui {
namespace {

TEST(Cli, SegmentWritesLabelsAndOverlayAndScoresAgainstGroundTruth) {
  TempDir dir;
  RunScenario(ParseScenarioYaml(kSmallScenario, "small.yaml"), dir / "gen", {});
  const RunFolder run(dir / "gen");
  EXPECT_GT(run.metrics.Get("segmentation.A.regions").value_or(0), 10);
  EXPECT_GT(run.metrics.Get("segmentation.B.regions").value_or(0), 10);
  for (const char* layer : {"A_inflated.yaml", "A_free_space_mm.png", "A_regions_grouped.png", "A_regions_ripples.png",
                            "A_regions_final.png"}) {
    EXPECT_TRUE(fs::exists(dir / "gen" / "floors" / layer)) << layer;
  }
  // The survey plan of each floor (issue 6, planning): coverage, fewer turns than axis-aligned lanes.
  for (const char* floor : {"A", "B"}) {
    const std::string prefix = std::string("plan.") + floor;
    EXPECT_GT(run.metrics.Get(prefix + ".coverage_pct").value_or(0), 98.0) << floor;
    EXPECT_LT(run.metrics.Get(prefix + ".turns").value_or(1e9), run.metrics.Get(prefix + ".turns_axis_aligned").value_or(0)) << floor;
    EXPECT_GT(run.metrics.Get(prefix + ".path_length_m").value_or(0), 100.0) << floor;
    EXPECT_EQ(run.metrics.Get(prefix + ".unreachable_regions").value_or(-1), 0.0) << floor;
    // Survey time and energy from the motion and energy models (issue 6): AuF well below the baseline.
    const std::string survey = std::string("survey.") + floor;
    const double time_cut = run.metrics.Get(survey + ".time_reduction_pct").value_or(0);
    const double energy_cut = run.metrics.Get(survey + ".energy_reduction_pct").value_or(0);
    EXPECT_GT(time_cut, 50.0) << floor;
    EXPECT_LT(time_cut, 80.0) << floor;
    EXPECT_GT(energy_cut, 45.0) << floor;
    EXPECT_LT(energy_cut, time_cut) << floor << ": driving costs AuF more power per second than standing";
    for (const char* component : {"robot", "laser", "laptop", "total"}) {
      EXPECT_GT(run.metrics.Get(survey + ".auf.energy_wh." + component).value_or(0), 0.0) << component;
    }
  }
  for (const char* figure : {"map-raw-A.png", "map-inflated-A.png", "free-space-A.png", "regions-grouped-A.png",
                             "regions-ripples-A.png", "regions-final-B.png", "region-axes-A.png", "survey-grid-A.png",
                             "survey-grid-detail-B.png", "survey-path-A.png", "survey-path-detail-B.png"}) {
    EXPECT_TRUE(fs::exists(dir / "gen" / "figures" / figure)) << figure;
  }
  // The floor's map_server map, segmented from the command line; the map's own PGM is a valid
  // (one-room-per-free-component) ground truth image for the scoring path.
  const fs::path yaml = dir / "gen" / "floors" / "A.yaml";
  const CommandResult result = RunAuf("segment " + yaml.string() + " --labels " + (dir / "labels.png").string() +
                                          " --overlay " + (dir / "overlay.png").string() + " --gt " +
                                          (dir / "gen" / "floors" / "A.pgm").string(),
                                      dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("regions in"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("MCC"), std::string::npos) << result.out;
  const OccupancyGrid map = ReadRosMap(yaml);
  const RegionLabels labels =
      ReadLabelPng(dir / "labels.png", GridGeometry{map.width_cells(), map.height_cells(), map.resolution_m(), map.origin().position_m});
  EXPECT_GT(robot::CountRegions(labels), 10);
  for (std::size_t i = 0; i < labels.labels.size(); ++i) {
    if (labels.labels[i] != 0) {
      ASSERT_EQ(map.cells()[i], OccupancyGrid::kFree);
    }
  }
  EXPECT_GT(render::DecodePng(ReadText(dir / "overlay.png"), "overlay").width_px, 500);
  // With the floor's doors closed first: the rooms stay, the door cells change hands.
  const CommandResult closing = RunAuf("segment " + yaml.string() + " --door-gap 1.2 --labels " + (dir / "doors.png").string(), dir.path());
  ASSERT_EQ(closing.exit_code, 0) << closing.err;
  const RegionLabels closed = ReadLabelPng(dir / "doors.png", labels.geometry);
  EXPECT_NEAR(robot::CountRegions(closed), robot::CountRegions(labels), 2);
  EXPECT_NE(closed.labels, labels.labels);
  // auf plan on the same map: a complete folder with the plan and its metrics.
  const CommandResult planned = RunAuf("plan " + yaml.string() + " --out " + (dir / "plan").string(), dir.path());
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const nlohmann::json plan_metrics = nlohmann::json::parse(ReadText(dir / "plan" / "metrics.json"));
  EXPECT_GT(plan_metrics.at("coverage_pct").get<double>(), 98.0);
  EXPECT_GT(plan_metrics.at("grid_points").get<int>(), 100);
  for (const char* file : {"plan.json", "regions.png", "plan_overlay.png"}) EXPECT_TRUE(fs::exists(dir / "plan" / file)) << file;
  // Bad input: one line naming the file.
  WriteText(dir / "broken.png", "not a png");
  const CommandResult broken = RunAuf("segment " + (dir / "broken.png").string() + " --labels " + (dir / "x.png").string(), dir.path());
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.err.find("broken.png"), std::string::npos) << broken.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  // segment-eval over a folder in the ipa layout.
  fs::create_directories(dir / "set");
  fs::copy_file(dir / "gen" / "floors" / "A.pgm", dir / "set" / "floorA.png");
  fs::copy_file(dir / "gen" / "floors" / "A.pgm", dir / "set" / "floorA_gt_segmentation.png");
  const CommandResult eval = RunAuf("segment-eval " + (dir / "set").string() + " --resolution 0.1 --csv " +
                                        (dir / "eval.csv").string(), dir.path());
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("floorA"), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("mean"), std::string::npos) << eval.out;
  EXPECT_NE(ReadText(dir / "eval.csv").find("set,floorA,"), std::string::npos);
  // Doorway closing is an option of both commands, bounded.
  const CommandResult doors = RunAuf("segment-eval " + (dir / "set").string() + " --resolution 0.1 --door-gap 1", dir.path());
  ASSERT_EQ(doors.exit_code, 0) << doors.err;
  EXPECT_NE(doors.out.find("floorA"), std::string::npos) << doors.out;
  const CommandResult too_wide = RunAuf("segment-eval " + (dir / "set").string() + " --door-gap 7", dir.path());
  EXPECT_NE(too_wide.exit_code, 0);
  EXPECT_NE(too_wide.err.find("door-gap"), std::string::npos) << too_wide.err;
  const CommandResult empty = RunAuf("segment-eval " + dir.path().string() + "/gen/studies", dir.path());
  EXPECT_EQ(empty.exit_code, 2);
}

}  // namespace
}  // namespace auf::gui

namespace auf::gui {
namespace {

TEST(Cli, RecoveryStageSurveysTheOpenAreasAndScoresAgainstTheTruth) {
  TempDir dir;
  ScenarioStages stages;
  stages.radio_study = false;
  stages.recovery = true;
  stages.maintenance_days = {3};
  RunScenario(ParseScenarioYaml(kSmallScenario, "small.yaml"), dir / "gen", {}, {}, stages);
  const RunFolder run(dir / "gen");
  double bayes_pf_sum = 0, bayes_sum = 0;
  for (const char* floor : {"A", "B"}) {
    SCOPED_TRACE(floor);
    const std::string r = std::string("recovery.") + floor;
    EXPECT_GT(run.metrics.Get(r + ".survey_scans").value_or(0), 500);
    EXPECT_GT(run.metrics.Get(r + ".lost_recovered").value_or(0), 100);
    // Refined by the detection GP: all but the flagged ones.
    EXPECT_GT(run.metrics.Get(r + ".lost_refined").value_or(0), 0.8 * run.metrics.Get(r + ".lost_recovered").value_or(0));
    // Measured on the simulated world (issue 7 targets 3.5 dB, 0.85 and 0.9; not met yet): hold
    // the present level so a regression shows.
    EXPECT_LT(run.metrics.Get(r + ".lost_rmse_db").value_or(99), 5.5);
    EXPECT_GT(run.metrics.Get(r + ".abnormal_precision").value_or(0), 0.4);
    EXPECT_GT(run.metrics.Get(r + ".abnormal_recall").value_or(0), 0.5);
    // The maps fit the readings not heard on either band as -100 dBm, which pulls them down at the
    // edge of an AP's coverage where the truth is still above -85 dBm (4.6 dB here, 3.7 without).
    EXPECT_LT(run.metrics.Get(std::string("gpmap.") + floor + ".rmse_db").value_or(99), 5.0);
    EXPECT_GT(run.metrics.Get(std::string("compute.") + floor + ".recovery_s").value_or(0), 0.0);
    EXPECT_GT(run.metrics.Get(std::string("compute.") + floor + ".gpmap_s").value_or(0), 0.0);
    // The resurvey of the abnormal points: driven and merged. Its values are within the readings'
    // own scatter of the truth (the sojourn stands where the scan was logged, up to half a metre
    // from where the disturbed reading was taken, and the static multipath decorrelates in 1 m):
    // 3.3-3.8 dB, like the GP's predictions it replaces (3.6-3.8 dB).
    EXPECT_GT(run.metrics.Get(std::string("survey.") + floor + ".resurvey.time_min").value_or(0), 1.0);
    EXPECT_GT(run.metrics.Get(r + ".resurvey_replaced").value_or(0), 100);
    EXPECT_LT(run.metrics.Get(r + ".resurvey_rmse_db").value_or(99), 4.5);
    // The baseline's map and a maintenance day recovering from day 0.
    EXPECT_LT(run.metrics.Get(std::string("gpmap.") + floor + ".baseline_rmse_db").value_or(99), 5.0);
    EXPECT_LT(run.metrics.Get(std::string("gpmap.") + floor + ".day3.rmse_db").value_or(99), 5.0);
    EXPECT_GT(run.metrics.Get(r + ".day3.from_previous").value_or(0), 100);
    EXPECT_FALSE(run.metrics.Get(r + ".day6.survey_scans"));
    // Localization of the test walks on every database's map, each algorithm (paper §VI-D).
    const std::string l = std::string("localization.") + floor;
    EXPECT_GT(run.metrics.Get(l + ".test_scans").value_or(0), 100);
    for (const char* database : {"raw", "lost_recovered", "abnormal_recovered", "auf", "baseline"}) {
      for (const char* algorithm : {"knn", "bayes", "knn_pf", "bayes_pf"}) {
        const std::string key = l + "." + database + "." + algorithm;
        EXPECT_LT(run.metrics.Get(key + ".mean_m").value_or(99), 10.0) << key;
        EXPECT_LE(run.metrics.Get(key + ".median_m").value_or(99), run.metrics.Get(key + ".p80_m").value_or(0)) << key;
      }
    }
    // The walks' phone reads 3 dB low (TestWalkParams::phone_gain_db): each map finds it.
    EXPECT_NEAR(run.metrics.Get(l + ".auf.device_offset_db").value_or(0), -3.0, 1.5);
    EXPECT_NEAR(run.metrics.Get(l + ".baseline.device_offset_db").value_or(0), -3.0, 1.5);
    // Weak fills where the AP is heard keep no value (SignalRecoveryParams::weak_in_range).
    EXPECT_GT(run.metrics.Get(r + ".weak_in_range").value_or(0), 0);
    // AuF is about as good as the baseline.
    EXPECT_LT(run.metrics.Get(l + ".auf.bayes_pf.mean_m").value_or(99),
              1.25 * run.metrics.Get(l + ".baseline.bayes_pf.mean_m").value_or(0));
    bayes_pf_sum += run.metrics.Get(l + ".auf.bayes_pf.mean_m").value_or(99);
    bayes_sum += run.metrics.Get(l + ".auf.bayes.mean_m").value_or(0);
  }
  // The particle filter refines Bayes on the AuF database, over both floors (on floor A, whose
  // maps fit every "not heard" reading, single-scan Bayes is already within 3 % of it).
  EXPECT_LT(bayes_pf_sum, bayes_sum);
  EXPECT_EQ(run.database->ReadErrorSamples().size(), 2u * 5u * 4u);
  std::set<std::string> databases;
  for (const StoredDatabase& db : run.database->ReadDatabases()) databases.insert(db.floor + "/" + db.name);
  for (const char* name : {"A/raw", "A/lost_recovered", "A/abnormal_recovered", "A/auf", "A/baseline", "B/auf-day3"}) {
    EXPECT_TRUE(databases.count(name)) << name;
  }
  // The GP maps before and after recovery are drawn (paper Figs. 9-10), one pair per floor, and
  // the final map in 3-D.
  const std::string html = ReadText(dir / "gen" / "report.html");
  EXPECT_NE(html.find("<figure id=\"fig-gpmap-lost-recovery\""), std::string::npos);
  EXPECT_NE(html.find("<figure id=\"fig-gpmap-abnormal-recovery\""), std::string::npos);
  EXPECT_NE(html.find("<figure id=\"fig-gpmap-3d\""), std::string::npos);
  for (const char* id : {"cdf-lost-recovery", "cdf-abnormal-recovery", "cdf-vs-baseline", "error-map"}) {
    EXPECT_NE(html.find("<figure id=\"fig-" + std::string(id) + "\""), std::string::npos) << id;
  }
  EXPECT_NE(html.find("id=\"fig-table-localization\""), std::string::npos);
  EXPECT_NE(html.find("phone offset [dB]"), std::string::npos);
  EXPECT_NE(html.find("id=\"fig-table-recovery\""), std::string::npos);
  for (const char* png : {"gpmap-no-recovery-A.png", "gpmap-lost-recovery-B.png", "gpmap-after-abnormal-A.png", "gpmap-baseline-B.png",
                          "gpmap-3d-B.png", "cdf-baseline-bayes-A.png", "error-map-B.png"}) {
    EXPECT_TRUE(fs::exists(dir / "gen" / "figures" / png)) << png;
  }
  // Off by default: a plain run has no recovery metrics.
  ScenarioStages plain;
  plain.radio_study = false;
  RunScenario(ParseScenarioYaml(kSmallScenario, "small.yaml"), dir / "plain", {}, {}, plain);
  EXPECT_FALSE(RunFolder(dir / "plain").metrics.Get("recovery.A.survey_scans"));
}

TEST(Pipeline, DiscoveryStageScoresTheLaserMapAndDrawsIt) {
  // One small floor: discovery explores it with the simulated laser and scores the built grid.
  constexpr const char* kOneFloor = R"(name: one
seed: 3
floors:
  - name: C
    layout: corridors
    width_m: 32
    height_m: 36
    resolution_m: 0.1
    access_points: 3
)";
  TempDir dir;
  ScenarioStages stages;
  stages.radio_study = false;
  stages.discovery = true;
  RunScenario(ParseScenarioYaml(kOneFloor, "one.yaml"), dir / "run", {}, {}, stages);
  const RunFolder run(dir / "run");
  const OccupancyGrid truth = ReadRosMap(dir / "run" / "floors" / "C.yaml");
  const OccupancyGrid discovered = ReadRosMap(dir / "run" / "floors" / "C_discovered.yaml");
  // The stored metrics are the stored map's agreement with the floor.
  const robot::MapAgreement agreement = robot::CompareMaps(discovered, truth);
  EXPECT_DOUBLE_EQ(*run.metrics.Get("discovery.C.free_cell_accuracy"), agreement.free_cell_accuracy);
  EXPECT_DOUBLE_EQ(*run.metrics.Get("discovery.C.wall_cell_accuracy"), agreement.wall_cell_accuracy);
  EXPECT_GT(agreement.free_cell_accuracy, 0.9);
  EXPECT_GT(agreement.wall_cell_accuracy, 0.8);
  EXPECT_EQ(run.metrics.Get("discovery.C.complete"), 1.0);
  // Beside the raw scores, those after the path's rigid alignment to the truth.
  ASSERT_TRUE(run.metrics.Get("discovery.C.aligned_wall_cell_accuracy"));
  EXPECT_GT(*run.metrics.Get("discovery.C.aligned_wall_cell_accuracy"), 0.8);
  EXPECT_LE(*run.metrics.Get("discovery.C.aligned_pose_error_mean_m"), *run.metrics.Get("discovery.C.pose_error_mean_m"));
  EXPECT_LT(std::abs(*run.metrics.Get("discovery.C.alignment_rotation_deg")), 1.0);
  // The floor's walls run along two axes: its scans' walls measured their headings.
  ASSERT_TRUE(run.metrics.Get("discovery.C.heading_axis_share"));
  ASSERT_TRUE(run.metrics.Get("discovery.C.heading_measurements"));
  EXPECT_GT(*run.metrics.Get("discovery.C.heading_axis_share"), 0.5);
  EXPECT_GT(*run.metrics.Get("discovery.C.heading_measurements"), 0.5 * *run.metrics.Get("discovery.C.scans"));
  EXPECT_GT(*run.metrics.Get("discovery.C.path_m"), 20.0);
  EXPECT_GT(*run.metrics.Get("discovery.C.time_min") * 60 * 0.5, *run.metrics.Get("discovery.C.path_m") * 0.9);
  EXPECT_TRUE(fs::exists(dir / "run" / "figures" / "map-discovered-C.png"));
  const std::string html = ReadText(dir / "run" / "report.html");
  EXPECT_NE(html.find("the grid the robot built by frontier exploration"), std::string::npos);
  // Off by default.
  ScenarioStages plain;
  plain.radio_study = false;
  RunScenario(ParseScenarioYaml(kOneFloor, "one.yaml"), dir / "plain", {}, {}, plain);
  EXPECT_FALSE(RunFolder(dir / "plain").metrics.Get("discovery.C.free_cell_accuracy"));
  EXPECT_FALSE(fs::exists(dir / "plain" / "floors" / "C_discovered.yaml"));
}

}  // namespace
}  // namespace auf::gui
