#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/core/types/access_point.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/occupancy_grid.hpp"
#include "auf/core/types/survey.hpp"

namespace auf {
namespace {

TEST(Bssid, ParsesBothSeparatorsAndCasesAndFormatsLowerColon) {
  const auto a = Bssid::Parse("D4:94:E8:21:0B:60");
  const auto b = Bssid::Parse("d4-94-e8-21-0b-60");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, *b);
  EXPECT_EQ(a->ToString(), "d4:94:e8:21:0b:60");
  EXPECT_EQ(a->value(), 0xd494e8210b60ull);
  EXPECT_EQ(a->octet(0), 0xd4);
  EXPECT_EQ(a->octet(5), 0x60);
}

TEST(Bssid, RejectsMalformed) {
  for (const char* text : {"", "d4:94:e8:21:0b", "d4:94:e8:21:0b:6", "d4:94:e8:21:0b:6g",
                           "d4:94-e8:21:0b:60", "d4.94.e8.21.0b.60", "d4:94:e8:21:0b:600"}) {
    EXPECT_FALSE(Bssid::Parse(text)) << text;
  }
}

TEST(Band, ParsesNamesAndFrequencies) {
  EXPECT_EQ(ParseBand("2.4"), Band::k2G4);
  EXPECT_EQ(ParseBand("2.4GHz"), Band::k2G4);
  EXPECT_EQ(ParseBand("5"), Band::k5G);
  EXPECT_EQ(ParseBand("5g"), Band::k5G);
  EXPECT_FALSE(ParseBand("6"));
  EXPECT_EQ(BandFromFrequencyMhz(2412), Band::k2G4);
  EXPECT_EQ(BandFromFrequencyMhz(5180), Band::k5G);
  EXPECT_FALSE(BandFromFrequencyMhz(5955));  // 6 GHz is not modelled
  EXPECT_EQ(BandName(Band::k2G4), "2.4");
}

TEST(ApTable, RejectsDuplicatesAndFindsRadios) {
  ApTable table;
  AccessPoint ap;
  ap.name = "AP1";
  ap.bssid[0] = Bssid(0x10);
  ap.bssid[1] = Bssid(0x20);
  EXPECT_EQ(table.Add(ap), 0);
  EXPECT_THROW(table.Add(ap), ConfigError);  // same name
  AccessPoint other = ap;
  other.name = "AP2";
  EXPECT_THROW(table.Add(other), ConfigError);  // same BSSIDs
  AccessPoint none;
  none.name = "AP3";
  EXPECT_THROW(table.Add(none), ConfigError);  // no radio
  AccessPoint same;
  same.name = "AP4";
  same.bssid[0] = same.bssid[1] = Bssid(0x30);
  EXPECT_THROW(table.Add(same), ConfigError);
  const auto found = table.Find(Bssid(0x20));
  ASSERT_TRUE(found);
  EXPECT_EQ(found->first, 0);
  EXPECT_EQ(found->second, Band::k5G);
  EXPECT_FALSE(table.Find(Bssid(0x99)));
  EXPECT_TRUE(table[0].IsDualBand());
}

TEST(OccupancyGrid, CellsAndMetresConvertBothWays) {
  Pose2d origin;
  origin.position_m = Point2d(-1.0, 2.0);
  OccupancyGrid grid(10, 5, 0.5, origin, OccupancyGrid::kFree);
  EXPECT_DOUBLE_EQ(grid.width_m(), 5.0);
  const Point2d center = grid.CellCenter({3, 1});
  EXPECT_DOUBLE_EQ(center.x(), -1.0 + 1.75);
  EXPECT_DOUBLE_EQ(center.y(), 2.0 + 0.75);
  const auto cell = grid.CellAt(center);
  ASSERT_TRUE(cell);
  EXPECT_EQ(*cell, (CellIndex{3, 1}));
  EXPECT_FALSE(grid.CellAt(Point2d(-1.01, 2.1)));
  EXPECT_FALSE(grid.CellAt(Point2d(4.0, 4.5)));
  EXPECT_FALSE(grid.CellAt(Point2d(NAN, 0)));
  EXPECT_EQ(grid.Count(OccupancyGrid::kFree), 50u);
}

TEST(OccupancyGrid, RotatedOriginIsHonoured) {
  Pose2d origin;
  origin.yaw_rad = M_PI / 2;  // grid x axis points along map +y
  OccupancyGrid grid(4, 4, 1.0, origin);
  const Point2d c = grid.CellCenter({2, 0});
  EXPECT_NEAR(c.x(), -0.5, 1e-12);
  EXPECT_NEAR(c.y(), 2.5, 1e-12);
  EXPECT_EQ(*grid.CellAt(c), (CellIndex{2, 0}));
}

TEST(OccupancyGrid, RejectsBadSizeAndResolution) {
  EXPECT_THROW(OccupancyGrid(0, 5, 0.05), ConfigError);
  EXPECT_THROW(OccupancyGrid(5, 5, -0.05), ConfigError);
  EXPECT_THROW(OccupancyGrid(5, 5, NAN), ConfigError);
}

TEST(FingerprintDatabase, ValuesCarryProvenanceAndLostIsNan) {
  FingerprintDatabase db({Point2d(0, 0), Point2d(1, 0)}, 3);
  EXPECT_EQ(db.Count(Provenance::kLost), 2u * 3u * 2u);
  EXPECT_TRUE(std::isnan(db.rssi_dbm(1, 2, Band::k5G)));
  db.Set(1, 2, Band::k5G, -61.5, Provenance::kRecoveredDualBand);
  EXPECT_EQ(db.rssi_dbm(1, 2, Band::k5G), -61.5);
  EXPECT_EQ(db.provenance(1, 2, Band::k5G), Provenance::kRecoveredDualBand);
  EXPECT_TRUE(std::isnan(db.rssi_dbm(1, 2, Band::k2G4)));
  EXPECT_EQ(db.Count(Provenance::kRecoveredDualBand), 1u);
  FingerprintDatabase copy = db;
  EXPECT_EQ(copy, db);  // NaN == NaN for database equality
  copy.Set(0, 0, Band::k2G4, -100, Provenance::kFilledWeak);
  EXPECT_FALSE(copy == db);
  EXPECT_THROW(db.Set(2, 0, Band::k2G4, -50, Provenance::kMeasured), InternalError);
  EXPECT_THROW(db.Set(0, 0, Band::k2G4, NAN, Provenance::kMeasured), InternalError);
}

// A survey's raw database: one location per scan at its logged position, heard readings
// measured; as a fingerprint without recovery, every radio of the table not heard is weak, and a
// band the AP does not have stays empty.
TEST(FingerprintDatabase, FromScansAndNotHeardAsWeak) {
  ApTable aps;
  AccessPoint dual, single;
  dual.name = "D";
  dual.bssid[0] = Bssid(0x10);
  dual.bssid[1] = Bssid(0x11);
  single.name = "S";
  single.bssid[0] = Bssid(0x20);
  aps.Add(dual);
  aps.Add(single);
  Scan a, b;
  a.pose_in_map.position_m = Point2d(1, 2);
  a.readings = {{0, Band::k2G4, -50.0}, {0, Band::k5G, std::nullopt}, {1, Band::k2G4, -70.0}};
  b.pose_in_map.position_m = Point2d(3, 4);
  b.readings = {{0, Band::k5G, -60.0}};
  const FingerprintDatabase raw = DatabaseFromScans({a, b}, 2);
  ASSERT_EQ(raw.location_count(), 2u);
  EXPECT_EQ(raw.locations_m()[1], Point2d(3, 4));
  EXPECT_EQ(raw.rssi_dbm(0, 0, Band::k2G4), -50.0);
  EXPECT_EQ(raw.provenance(0, 0, Band::k5G), Provenance::kLost);
  EXPECT_EQ(raw.Count(Provenance::kMeasured), 3u);
  const FingerprintDatabase weak = WithNotHeardAsWeak(raw, aps, -100.0);
  EXPECT_EQ(weak.rssi_dbm(0, 0, Band::k5G), -100.0);
  EXPECT_EQ(weak.provenance(1, 1, Band::k2G4), Provenance::kFilledWeak);
  EXPECT_EQ(weak.provenance(1, 1, Band::k5G), Provenance::kLost);  // S has no 5 GHz radio
  EXPECT_EQ(weak.Count(Provenance::kFilledWeak), 3u);
  EXPECT_EQ(weak.Count(Provenance::kMeasured), 3u);
}

TEST(Names, RoundTripEveryEnumerator) {
  for (int i = 0; i < kProvenanceCount; ++i) {
    const auto p = static_cast<Provenance>(i);
    EXPECT_EQ(ParseProvenance(ProvenanceName(p)), p);
  }
  for (SurveyMethod m : {SurveyMethod::kWithoutSojourn, SurveyMethod::kWithSojourn,
                         SurveyMethod::kResurvey, SurveyMethod::kUnspecified}) {
    EXPECT_EQ(ParseSurveyMethod(SurveyMethodName(m)), m);
  }
  EXPECT_FALSE(ParseProvenance("guessed"));
}

TEST(Geometry, WrapAngle) {
  EXPECT_NEAR(WrapAngleRad(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngleRad(-M_PI / 2 - 2 * M_PI), -M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngleRad(0.25), 0.25, 1e-15);
}

}  // namespace
}  // namespace auf
