#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/core/store/run_store.hpp"
#include "support/test_support.hpp"

namespace auf {
namespace {

namespace fs = std::filesystem;
using test::ReadText;
using test::TempDir;

StoredFloor SampleFloor() {
  StoredFloor floor;
  floor.name = "3F";
  Pose2d origin;
  origin.position_m = Point2d(-1, -1);
  floor.map = OccupancyGrid(6, 4, 0.05, origin, OccupancyGrid::kFree);
  floor.map.at({2, 3}) = OccupancyGrid::kOccupied;
  floor.map.at({0, 0}) = OccupancyGrid::kUnknown;
  AccessPoint ap;
  ap.name = "3F-AP01";
  ap.ssid = "dept";
  ap.bssid[0] = Bssid(0xd494e8000000ull);
  ap.bssid[1] = Bssid(0xd494e8000010ull);
  ap.position_m = Point2d(3.5, 4.25);
  ap.height_m = 2.8;
  floor.aps.Add(ap);
  AccessPoint single;
  single.name = "hotspot";
  single.bssid[1] = Bssid(0x020000000001ull);
  floor.aps.Add(single);
  return floor;
}

Survey SampleSurvey() {
  Survey survey;
  survey.floor = "3F";
  survey.day = 3;
  survey.method = SurveyMethod::kWithoutSojourn;
  survey.duration_s = 12.5;
  survey.energy = EnergyBreakdown{1.5, 0.25, 0.75};
  survey.trajectory = {TimedPose{0.0, Pose2d{Point2d(0, 0), 0.0}},
                       TimedPose{1.0, Pose2d{Point2d(0.5, 0), 0.1}}};
  for (int s = 0; s < 4; ++s) {
    Scan scan;
    scan.t_s = 3.0 * s;
    scan.pose_in_map = Pose2d{Point2d(0.5 * s, 1.0), 0.2 * s};
    scan.readings = {Reading{0, Band::k2G4, -40.0 - s}, Reading{0, Band::k5G, std::nullopt},
                     Reading{1, Band::k5G, -70.5}};
    survey.scans.push_back(scan);
  }
  return survey;
}

TEST(Metrics, SortedDeterministicJsonAndKeyRules) {
  Metrics a, b;
  a.Set("survey.3F.auf.time_min", 61.25);
  a.Set("compute.total_s", 0.5);
  a.Set("floor.6F.aps", 14);
  b.Set("floor.6F.aps", 14);
  b.Set("compute.total_s", 0.5);
  b.Set("survey.3F.auf.time_min", 61.25);
  EXPECT_EQ(a.ToJson(), b.ToJson());
  EXPECT_LT(a.ToJson().find("compute"), a.ToJson().find("floor"));
  EXPECT_EQ(Metrics::FromJson(a.ToJson(), "m.json").values(), a.values());
  EXPECT_THROW(a.Set("Bad Key", 1), ConfigError);
  EXPECT_THROW(a.Set("x.", 1), ConfigError);
  EXPECT_THROW(a.Set("x.y", NAN), ConfigError);
  EXPECT_TRUE(Metrics::IsComputeKey("compute.3F.recovery_s"));
  EXPECT_FALSE(Metrics::IsComputeKey("recovery.3F.compute"));
  EXPECT_THROW(Metrics::FromJson("[1,2]", "m.json"), InputError);
  EXPECT_THROW(Metrics::FromJson("{\"a\": \"x\"}", "m.json"), InputError);
  EXPECT_THROW(Metrics::FromJson("{", "m.json"), InputError);
}

TEST(RunStore, CommittedRunReadsBackEqual) {
  TempDir dir;
  const fs::path run_dir = dir / "run";
  {
    RunWriter writer(run_dir);
    writer.database().WriteScenario("test", 7, "seed: 7\n");
    writer.database().WriteFloor(SampleFloor());
    writer.database().WriteSurvey(SampleSurvey());
    FingerprintDatabase db({Point2d(0, 0), Point2d(0.8, 0)}, 2);
    db.Set(0, 0, Band::k2G4, -41, Provenance::kMeasured);
    db.Set(1, 1, Band::k5G, -100, Provenance::kFilledWeak);
    db.Set(1, 0, Band::k5G, -66.25, Provenance::kRecoveredDualBand);
    writer.database().WriteDatabase({"3F", "raw", db});
    writer.metrics().Set("floor.3F.aps", 2);
    writer.database().WriteErrorSamples({"3F", "auf", "knn_pf", {1.5, 0.25, 3.0}});
    writer.database().WriteErrorSamples({"3F", "baseline", "knn_pf", {2.0}});
    EXPECT_THROW(writer.database().WriteErrorSamples({"3F", "x", "knn", {NAN}}), InternalError);
    writer.manifest()["seed"] = 7;
    writer.RecordTiming("floor.3F", 0.01);
    EXPECT_FALSE(fs::exists(run_dir));  // not visible before Commit
    writer.Commit();
  }
  ASSERT_TRUE(fs::is_directory(run_dir));
  for (const char* file : {"run.sqlite", "manifest.json", "metrics.json"}) {
    EXPECT_TRUE(fs::exists(run_dir / file)) << file;
  }
  const RunFolder run(run_dir);
  EXPECT_EQ(run.manifest["seed"], 7);
  EXPECT_EQ(run.manifest["schema_version"], kRunSchemaVersion);
  EXPECT_TRUE(run.manifest["program"].contains("version"));
  EXPECT_EQ(run.metrics.Get("floor.3F.aps"), 2.0);
  EXPECT_EQ(run.database->schema_version(), kRunSchemaVersion);
  const auto floors = run.database->ReadFloors();
  ASSERT_EQ(floors.size(), 1u);
  EXPECT_EQ(floors[0].map, SampleFloor().map);
  EXPECT_EQ(floors[0].aps, SampleFloor().aps);
  const auto surveys = run.database->ReadSurveys();
  ASSERT_EQ(surveys.size(), 1u);
  EXPECT_EQ(surveys[0], SampleSurvey());
  const auto dbs = run.database->ReadDatabases();
  ASSERT_EQ(dbs.size(), 1u);
  EXPECT_EQ(dbs[0].name, "raw");
  EXPECT_EQ(dbs[0].database.rssi_dbm(1, 0, Band::k5G), -66.25);
  EXPECT_EQ(dbs[0].database.provenance(1, 1, Band::k5G), Provenance::kFilledWeak);
  EXPECT_TRUE(std::isnan(dbs[0].database.rssi_dbm(0, 1, Band::k2G4)));
  EXPECT_EQ(run.database->ReadMetrics().values(), run.metrics.values());
  EXPECT_EQ(run.database->TableCounts().at("readings"), 12);
  const auto errors = run.database->ReadErrorSamples();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], (ErrorSamples{"3F", "auf", "knn_pf", {1.5, 0.25, 3.0}}));
  EXPECT_EQ(errors[1].database, "baseline");
  EXPECT_EQ(run.database->TableCounts().at("localization_errors"), 4);
}

TEST(RunStore, FailedRunLeavesEarlierRunUntouchedAndNoStagingFolder) {
  TempDir dir;
  const fs::path run_dir = dir / "run";
  {
    RunWriter writer(run_dir);
    writer.metrics().Set("generation", 1);
    writer.Commit();
  }
  const std::string before = ReadText(run_dir / "metrics.json");
  {
    RunWriter writer(run_dir);
    writer.metrics().Set("generation", 2);
    // destroyed without Commit, as when a stage throws
  }
  EXPECT_EQ(ReadText(run_dir / "metrics.json"), before);
  {
    RunWriter writer(run_dir);
    writer.metrics().Set("generation", 3);
    writer.Commit();  // replaces the earlier run as a whole
  }
  EXPECT_NE(ReadText(run_dir / "metrics.json").find("3"), std::string::npos);
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), "run") << "leftover: " << entry.path();
  }
  EXPECT_EQ(entries, 1);
}

TEST(RunStore, NotARunFolderIsAClearError) {
  TempDir dir;
  EXPECT_THROW(RunFolder(dir / "missing"), IoError);
  EXPECT_THROW(RunFolder(dir.path()), IoError);
  test::WriteText(dir / "manifest.json", "{}");
  test::WriteText(dir / "metrics.json", "{}");
  test::WriteText(dir / "run.sqlite", "garbage, not sqlite");
  EXPECT_THROW(RunFolder(dir.path()), Error);
}

TEST(AtomicFile, WritesAndReplacesWithoutTempLeftovers) {
  TempDir dir;
  WriteFileAtomically(dir / "sub" / "a.txt", "one");
  WriteFileAtomically(dir / "sub" / "a.txt", "two");
  EXPECT_EQ(ReadText(dir / "sub" / "a.txt"), "two");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "sub")) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  test::WriteText(dir / "file", "x");
  EXPECT_THROW(StagedDirectory(dir / "file"), IoError);
}

TEST(Sha256, KnownVector) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace auf
