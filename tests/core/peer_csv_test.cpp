#include "auf/core/io/peer_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "support/test_support.hpp"

namespace auf {
namespace {

const char* kFloor = R"({"width": 8.0, "height": 3.2, "obstacles": [[3.2, 0.0, 4.8, 1.6]], "regions": [2, 1],
  "grid_step": 0.8, "aps": [{"ap_id": 0, "x": 1.0, "y": 1.5}, {"ap_id": 1, "x": 7.0, "y": 2.5}]})";

TEST(PeerCsv, ReadsTheFloorWithThePeersRegionAndGridRules) {
  test::TempDir dir;
  test::WriteText(dir / "floor.json", kFloor);
  const PeerFloor floor = ReadPeerFloor(dir / "floor.json");
  EXPECT_EQ(floor.RegionOf(Point2d(1, 1)), 0);
  EXPECT_EQ(floor.RegionOf(Point2d(4.1, 1)), 1);
  EXPECT_EQ(floor.RegionOf(Point2d(99, -5)), 1);  // clamped
  EXPECT_FALSE(floor.IsFree(Point2d(4.0, 1.0)));
  EXPECT_FALSE(floor.IsFree(Point2d(8.0, 1.0)));  // half-open
  // 10 x 4 points, minus the 2 x 2 under the obstacle.
  const std::vector<Point2d> grid = floor.GridPoints();
  ASSERT_EQ(grid.size(), 36u);
  EXPECT_DOUBLE_EQ(grid[0].x(), 0.4);
  const ApTable aps = PeerApTable(floor, 2);
  EXPECT_TRUE(aps[1].IsDualBand());
  EXPECT_EQ(aps[1].position_m->x(), 7.0);
  test::WriteText(dir / "bad.json", R"({"width": 8, "height": 3.2, "grid_step": 0.8, "regions": [2]})");
  EXPECT_TRUE(test::ThrowsInputError([&] { ReadPeerFloor(dir / "bad.json"); }, 0, "regions"));
}

TEST(PeerCsv, ReadsScansWithLossesAndWritesThemBack) {
  test::TempDir dir;
  test::WriteText(dir / "scans.csv",
                  "scan_id,t,x,y,ap_id,rssi24,rssi5\n"
                  "0,1.5,0.5,0.5,0,-50,-57\n"
                  "0,1.5,0.5,0.5,1,,-80\n"
                  "1,4.5,1.5,0.5,0,-52,\n"
                  "1,4.5,1.5,0.5,1,-100,-100\n");
  const PeerScans today = ReadPeerScans(dir / "scans.csv", false);
  ASSERT_EQ(today.database.location_count(), 2u);
  EXPECT_EQ(today.database.ap_count(), 2u);
  EXPECT_EQ(today.database.provenance(0, 1, Band::k2G4), Provenance::kLost);
  EXPECT_EQ(today.database.rssi_dbm(1, 0, Band::k2G4), -52);
  EXPECT_EQ(today.database.provenance(1, 1, Band::k5G), Provenance::kMeasured);
  const PeerScans previous = ReadPeerScans(dir / "scans.csv", true);
  EXPECT_EQ(previous.database.provenance(1, 1, Band::k5G), Provenance::kFilledWeak);
  WritePeerScans(dir / "out.csv", today, today.database);
  const PeerScans again = ReadPeerScans(dir / "out.csv", false);
  EXPECT_EQ(again.database, today.database);
  EXPECT_EQ(again.t_s, today.t_s);
}

TEST(PeerCsv, BadScanFilesNameTheLineAndField) {
  test::TempDir dir;
  test::WriteText(dir / "a.csv", "scan_id,t,x,y,ap_id,rssi24,rssi5\n0,1,0.5,0.5,0,-50,abc\n");
  EXPECT_TRUE(test::ThrowsInputError([&] { ReadPeerScans(dir / "a.csv", false); }, 2, "rssi5"));
  test::WriteText(dir / "b.csv", "scan_id,t,x,y,ap_id,rssi24,rssi5\n0,1,0.5,0.5,0,-50,-60\n0,1,0.6,0.5,1,-50,-60\n");
  EXPECT_TRUE(test::ThrowsInputError([&] { ReadPeerScans(dir / "b.csv", false); }, 3, "x", {"moves"}));
  test::WriteText(dir / "c.csv",
                  "scan_id,t,x,y,ap_id,rssi24,rssi5\n0,1,0.5,0.5,0,-50,-60\n0,1,0.5,0.5,1,-50,-60\n1,2,1,1,0,-50,-60\n");
  EXPECT_TRUE(test::ThrowsInputError([&] { ReadPeerScans(dir / "c.csv", false); }, 4, "ap_id", {"every AP"}));
  test::WriteText(dir / "d.csv", "scan,t,x,y\n");
  EXPECT_TRUE(test::ThrowsInputError([&] { ReadPeerScans(dir / "d.csv", false); }, 1, "header"));
  EXPECT_THROW(ReadPeerScans(dir / "missing.csv", false), IoError);
}

}  // namespace
}  // namespace auf
