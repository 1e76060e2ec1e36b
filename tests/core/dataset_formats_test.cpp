#include "auf/core/io/dataset_formats.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.hpp"

namespace auf {
namespace {

using test::TempDir;
using test::ThrowsInputError;
using test::WriteText;

constexpr const char* kWigle =
    "WigleWifi-1.6,appRelease=2.70,model=Pixel 7,release=14,device=panther,display=x,board=x,brand=google,star=Sol,body=3,subBody=0\n"
    "MAC,SSID,AuthMode,FirstSeen,Channel,Frequency,RSSI,CurrentLatitude,CurrentLongitude,AltitudeMeters,AccuracyMeters,RCOIs,MfgrId,Type\n"
    "aa:bb:cc:00:00:10,lab,[WPA2],2024-03-01 10:00:00,6,2437,-50,41.0,2.0,10,3,,,WIFI\n"
    "aa:bb:cc:00:00:20,lab,[WPA2],2024-03-01 10:00:00,36,5180,-61,41.0,2.0,10,3,,,WIFI\n"
    "11:22:33:44:55:66,phone,Misc,2024-03-01 10:00:00,0,,-70,41.0,2.0,10,3,,,BLE\n"
    "aa:bb:cc:00:00:10,lab,[WPA2],2024-03-01 10:00:05,6,2437,-55,41.0001,2.0,10,3,,,WIFI\n";

TEST(Wigle, GroupsRowsIntoScansAndProjectsToMetres) {
  ImportDiagnostics diagnostics;
  std::optional<GeoOrigin> origin;
  const ScanLog log = ParseWigleCsv(kWigle, "w.csv", &origin, {false, &diagnostics});
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.scans[0].readings.size(), 2u);
  EXPECT_EQ(log.scans[0].readings[1].band, Band::k5G);
  EXPECT_DOUBLE_EQ(log.scans[1].t_s - log.scans[0].t_s, 5.0);
  EXPECT_DOUBLE_EQ(log.scans[0].t_s, 1709287200.0);  // 2024-03-01 10:00:00 UTC
  // 0.0001 deg of latitude north is 11.1 m.
  EXPECT_NEAR(log.scans[1].pose_in_map.position_m.y(), 11.12, 0.01);
  EXPECT_NEAR(log.scans[1].pose_in_map.position_m.x(), 0.0, 1e-9);
  EXPECT_EQ(diagnostics.excluded.at("wigle_not_wifi.rows"), 1u);
  ASSERT_TRUE(origin);
  EXPECT_DOUBLE_EQ(origin->lat_deg, 41.0);
}

TEST(Wigle, MalformedRowIsSkippedWithItsLineOrRejectedWhenStrict) {
  std::string text = kWigle;
  text += "zz:bb:cc:00:00:10,lab,[WPA2],2024-03-01 10:00:09,6,2437,-55,41.0,2.0,10,3,,,WIFI\n";
  ImportDiagnostics diagnostics;
  std::optional<GeoOrigin> origin;
  const ScanLog log = ParseWigleCsv(text, "w.csv", &origin, {false, &diagnostics});
  EXPECT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(diagnostics.rows_skipped, 1u);
  EXPECT_NE(diagnostics.skipped_messages[0].find("w.csv:7: field 'MAC'"), std::string::npos) << diagnostics.skipped_messages[0];
  EXPECT_TRUE(ThrowsInputError([&] { std::optional<GeoOrigin> o; ParseWigleCsv(text, "w.csv", &o, {true, nullptr}); }, 7, "MAC"));
  EXPECT_TRUE(ThrowsInputError([&] { std::optional<GeoOrigin> o; ParseWigleCsv("MAC,SSID\n", "w.csv", &o); }, 1, nullptr, {"WigleWifi-"}));
}

TEST(WideRssi, DetectsTheThreeLayoutsAndReadsNotHeardAsAbsent) {
  const ScanLog uji = ParseWideRssiCsv(
      "WAP001,WAP002,LONGITUDE,LATITUDE,FLOOR,BUILDINGID,SPACEID,RELATIVEPOSITION,USERID,PHONEID,TIMESTAMP\n"
      "-70,100,-7600.5,4864900.25,2,1,106,2,2,23,1371713733\n",
      "uji.csv");
  ASSERT_EQ(uji.scans.size(), 1u);
  EXPECT_EQ(uji.scans[0].readings.size(), 1u);
  EXPECT_EQ(uji.floor_of_scan[0], "B1F2");
  EXPECT_DOUBLE_EQ(uji.scans[0].t_s, 1371713733.0);
  EXPECT_FALSE(uji.real_bssids);
  EXPECT_EQ(uji.aps[1].name, "WAP002");
  const ScanLog dsi = ParseWideRssiCsv("0,1,2,LONGITUDE,LATITUDE,ALTITUDE,FLOOR,BUILDINGID\n-50,100,-80,1.5,2.5,3.7,1,1\n", "dsi.csv");
  EXPECT_EQ(dsi.aps.size(), 3u);
  EXPECT_EQ(dsi.scans[0].readings.size(), 2u);
  const ScanLog sod = ParseWideRssiCsv("MAC1,MAC2,ECoord,NCoord,FloorID,BuildingID,SceneID\n-44,-48,45,17.5,1,1,1\n", "sod.csv");
  EXPECT_EQ(sod.scans[0].pose_in_map.position_m, Point2d(45, 17.5));
  EXPECT_TRUE(ThrowsInputError([] { ParseWideRssiCsv("WAP001,X,Y\n-50,1,2\n", "bad.csv"); }, 1, "LONGITUDE"));
  EXPECT_TRUE(ThrowsInputError([] { ParseWideRssiCsv("0,1,LONGITUDE,LATITUDE\n-50,5,1,2\n", "bad.csv"); }, 2, "1", {"[-127, 0]"}));
}

TEST(UjiLongTerm, ReadsTheFourFilesOfASet) {
  TempDir dir;
  WriteText(dir / "trn01rss.csv", "-60,100,-80\n100,-70,100\n");
  WriteText(dir / "trn01crd.csv", "12.9,29.2,3\n13.9,29.2,5\n");
  WriteText(dir / "trn01tms.csv", "20160602155217232\n20160602155220780\n");
  WriteText(dir / "trn01ids.csv", "101100101\n101100102\n");
  const ScanLog log = ReadUjiLongTermSet(dir.path(), "trn01");
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.aps[2].name, "WAP003");
  EXPECT_EQ(log.scans[0].readings.size(), 2u);
  EXPECT_EQ(log.floor_of_scan[1], "F5");
  EXPECT_NEAR(log.scans[1].t_s - log.scans[0].t_s, 3.548, 1e-6);
  WriteText(dir / "trn01tms.csv", "20160602155217232\n2016060215522\n");
  EXPECT_TRUE(ThrowsInputError([&] { ReadUjiLongTermSet(dir.path(), "trn01"); }, 2, "timestamp", {"17 digits"}));
  ImportDiagnostics diagnostics;
  EXPECT_EQ(ReadUjiLongTermSet(dir.path(), "trn01", {false, &diagnostics}).scans.size(), 1u);
  EXPECT_EQ(diagnostics.rows_skipped, 1u);
}

TEST(UmDsi, BandsFromChannelsAndIdsStableAcrossCollections) {
  TempDir dir;
  for (const char* day : {"a", "b"}) {
    WriteText(dir / day / "timestamps.csv", "20190219152821980\n20190219152826557\n");
    WriteText(dir / day / "coordinates.csv", "-53.5,5.8,1.00\n-50.0,5.8,1.00\n");
    WriteText(dir / day / "rssis.csv", std::string(day) == "a" ? "10000000:-72,00000001:-88\n00000001:-80\n" : "00000001:-81\n");
    WriteText(dir / day / "channels.csv", std::string(day) == "a" ? "10000000:100,00000001:6\n00000001:6\n" : "00000001:6\n");
  }
  ImportDiagnostics diagnostics;
  const ScanLog a = ReadUmDsiCollection(dir / "a");
  ASSERT_EQ(a.aps.size(), 2u);
  EXPECT_TRUE(a.aps[0].HasBand(Band::k5G));  // channel 100
  EXPECT_TRUE(a.aps[1].HasBand(Band::k2G4));
  // Collection b has one row fewer in rssis.csv: the extra rows of the others are reported.
  const ScanLog b = ReadUmDsiCollection(dir / "b", {false, &diagnostics});
  EXPECT_EQ(b.scans.size(), 1u);
  EXPECT_GE(diagnostics.rows_skipped, 1u);
  EXPECT_EQ(*b.aps[0].bssid[0], *a.aps[1].bssid[0]) << "the same id must get the same stand-in BSSID";
  WriteText(dir / "a" / "channels.csv", "10000000:200,00000001:6\n00000001:6\n");
  EXPECT_TRUE(ThrowsInputError([&] { ReadUmDsiCollection(dir / "a"); }, 1, "channel of 10000000"));
}

TEST(MsftPath, InterpolatesWaypointsAndDropsCachedReadings) {
  const std::string text =
      "#\tstartTime:1574559495255\n"
      "1000\tTYPE_WAYPOINT\t0\t0\n"
      "1500\tTYPE_WIFI\tnet\taa:bb:cc:00:00:01\t-49\t2422\t1400\n"
      "1500\tTYPE_WIFI\tnet\taa:bb:cc:00:00:02\t-60\t5180\t1450\n"
      "1500\tTYPE_WIFI\tnet\taa:bb:cc:00:00:03\t-70\t5180\t-2000\n"
      "1500\tTYPE_ACCELEROMETER\t0.1\t0.2\t9.8\n"
      "3000\tTYPE_WAYPOINT\t10\t0\n"
      "4000\tTYPE_WIFI\tnet\taa:bb:cc:00:00:01\t-49\t2422\t3900\n";
  ImportDiagnostics diagnostics;
  const ScanLog log = ParseMsftPathFile(text, "p.txt", {}, {false, &diagnostics});
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_NEAR(log.scans[0].pose_in_map.position_m.x(), 2.5, 1e-12);
  EXPECT_EQ(log.scans[0].readings.size(), 2u);
  EXPECT_EQ(diagnostics.excluded.at("cached_reading.readings"), 1u);
  EXPECT_EQ(diagnostics.excluded.at("outside_trajectory.scans"), 1u);
  EXPECT_TRUE(ThrowsInputError([] { ParseMsftPathFile("1\tTYPE_WIFI\tn\taa:bb:cc:00:00:01\t-4x\t2422\t1\n", "p.txt"); }, 1, "rssi"));
}

TEST(Trajectory, TumAndCsvJoinedWithLatency) {
  const auto tum = ParseTrajectory("# t x y z qx qy qz qw\n10 0 0 0 0 0 0 1\n20 10 0 0 0 0 0.7071068 0.7071068\n", "t.txt",
                                   TrajectoryFormat::kTum);
  ASSERT_EQ(tum.size(), 2u);
  EXPECT_NEAR(tum[1].pose.yaw_rad, M_PI / 2, 1e-6);
  const auto csv = ParseTrajectory("t,x,y,yaw\n10,0,0,0\n20,10,0,0\n", "t.csv", TrajectoryFormat::kCsv);
  ScanLog log;
  log.scans.resize(3);
  log.scans[0].t_s = 15;
  log.scans[1].t_s = 21;
  log.scans[2].t_s = 25;
  ImportDiagnostics diagnostics;
  JoinPoses(&log, csv, 2.0, {false, &diagnostics});  // pose at t - 2 s
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_NEAR(log.scans[0].pose_in_map.position_m.x(), 3.0, 1e-12);
  EXPECT_NEAR(log.scans[1].pose_in_map.position_m.x(), 9.0, 1e-12);
  EXPECT_EQ(diagnostics.excluded.at("outside_trajectory.scans"), 1u);
  EXPECT_NEAR(InterpolatePose(tum, 15)->yaw_rad, M_PI / 4, 1e-6);
  EXPECT_TRUE(ThrowsInputError([] { ParseTrajectory("1 2 3\n", "t.txt", TrajectoryFormat::kTum); }, 1, nullptr, {"TUM needs 8"}));
}

TEST(ScanLogs, AppendMatchesRadiosAndRemapDropsUnknownOnes) {
  ScanLog a = ParseScanLogCsv("t_s,x_m,y_m,bssid,band,rssi_dbm\n1,0,0,aa:bb:cc:00:00:01,2.4,-50\n", "a.csv");
  ScanLog b = ParseScanLogCsv("t_s,x_m,y_m,bssid,band,rssi_dbm\n2,1,0,aa:bb:cc:00:00:02,5,-60\n2,1,0,aa:bb:cc:00:00:01,2.4,-52\n", "b.csv");
  ScanLog test = b;
  AppendScanLog(&a, std::move(b));
  ASSERT_EQ(a.aps.size(), 2u);
  EXPECT_EQ(a.scans[1].readings[1].ap, 0);  // aa..01 is a's first radio
  ScanLog only_first = ParseScanLogCsv("t_s,x_m,y_m,bssid,band,rssi_dbm\n1,0,0,aa:bb:cc:00:00:01,2.4,-50\n", "c.csv");
  ImportDiagnostics diagnostics;
  RemapToApTable(&test, only_first.aps, {false, &diagnostics});
  ASSERT_EQ(test.scans[0].readings.size(), 1u);
  EXPECT_EQ(test.scans[0].readings[0].ap, 0);
  EXPECT_EQ(diagnostics.excluded.at("radio_not_in_survey.readings"), 1u);
}

TEST(ScanLogs, LenientLongFormatSkipsTheBadRowOnly) {
  const std::string text = "t_s,x_m,y_m,bssid,band,rssi_dbm\n1,0,0,aa:bb:cc:00:00:01,2.4,-50\n1,0,0,aa:bb:cc:00:00:02,7,-50\n2,0,0,aa:bb:cc:00:00:01,2.4,nan\n3,1,0,aa:bb:cc:00:00:01,2.4,-51\n";
  ImportDiagnostics diagnostics;
  ScanLogReadOptions options;
  options.policy = {false, &diagnostics};
  const ScanLog log = ParseScanLogCsv(text, "log.csv", options);
  EXPECT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(diagnostics.rows_skipped, 2u);
  EXPECT_NE(diagnostics.Summary().find("log.csv:3: field 'band'"), std::string::npos) << diagnostics.Summary();
  EXPECT_TRUE(ThrowsInputError([&] { ParseScanLogCsv(text, "log.csv"); }, 3, "band"));
}

}  // namespace
}  // namespace auf
