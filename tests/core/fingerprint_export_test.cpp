#include "auf/core/io/fingerprint_export.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "support/test_support.hpp"

namespace auf {
namespace {

using test::ThrowsInputError;

ApTable TwoAps() {
  ApTable aps;
  AccessPoint dual;
  dual.name = "AP,1";  // a name that needs CSV quoting
  dual.bssid = {Bssid(0xaabbcc000010), Bssid(0xaabbcc000020)};
  aps.Add(dual);
  AccessPoint single;
  single.name = "solo";
  single.bssid[BandIndex(Band::k5G)] = Bssid(0xaabbcc000030);
  aps.Add(single);
  return aps;
}

TEST(FingerprintExport, DatabaseCsvRoundTripsBitForBit) {
  const ApTable aps = TwoAps();
  FingerprintDatabase db({Point2d(0.1, 1.0 / 3.0), Point2d(2, 2)}, aps.size());
  db.Set(0, 0, Band::k2G4, -50.123456789012345, Provenance::kMeasured);
  db.Set(0, 0, Band::k5G, -61.7, Provenance::kRecoveredDualBand);
  db.Set(0, 1, Band::k5G, -100, Provenance::kFilledWeak);
  db.Set(1, 0, Band::k2G4, -55, Provenance::kPredictedByGp);
  std::ostringstream out;
  WriteFingerprintCsv(out, db, aps);
  const FingerprintDatabase back = ParseFingerprintCsv(out.str(), "f.csv", aps);
  EXPECT_TRUE(back == db);
  std::ostringstream again;
  WriteFingerprintCsv(again, back, aps);
  EXPECT_EQ(again.str(), out.str());
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 2 * 3);  // header + 2 locations x 3 radios
}

TEST(FingerprintExport, MapCsvRoundTripsAndRejectsForeignRadios) {
  const ApTable aps = TwoAps();
  FingerprintMap map({Point2d(0, 0), Point2d(0.8, 0)}, {0, 3}, aps.size());
  for (std::size_t p = 0; p < 2; ++p) {
    map.mean_dbm[map.Offset(p, 0, Band::k2G4)] = -40.0 - 0.1 * static_cast<double>(p);
    map.variance_db2[map.Offset(p, 0, Band::k2G4)] = 4.0 / 3.0;
    map.mean_dbm[map.Offset(p, 1, Band::k5G)] = -70.25;
    map.variance_db2[map.Offset(p, 1, Band::k5G)] = 9;
  }
  std::ostringstream out;
  WriteMapCsv(out, map, aps);
  const FingerprintMap back = ParseMapCsv(out.str(), "m.csv", aps);
  std::ostringstream again;
  WriteMapCsv(again, back, aps);
  EXPECT_EQ(again.str(), out.str());
  EXPECT_EQ(back.region, map.region);
  const std::string header = "point,x_m,y_m,region,ap,bssid,band,mean_dbm,variance_db2\n";
  EXPECT_TRUE(ThrowsInputError([&] { ParseMapCsv(header + "0,0,0,0,solo,aa:bb:cc:00:00:30,2.4,-50,1\n", "m.csv", aps); }, 2, "band"));
  EXPECT_TRUE(ThrowsInputError([&] { ParseMapCsv(header + "0,0,0,0,solo,aa:bb:cc:00:00:31,5,-50,1\n", "m.csv", aps); }, 2, "bssid"));
  EXPECT_TRUE(ThrowsInputError([&] { ParseMapCsv(header + "1,0,0,0,solo,aa:bb:cc:00:00:30,5,-50,1\n", "m.csv", aps); }, 2, "point"));
  EXPECT_TRUE(ThrowsInputError([&] { ParseMapCsv(header + "0,0,0,0,solo,aa:bb:cc:00:00:30,5,-50,-1\n", "m.csv", aps); }, 2, "variance_db2"));
}

TEST(FingerprintExport, GeoJsonHasOnePointPerGridPoint) {
  const ApTable aps = TwoAps();
  FingerprintMap map({Point2d(1, 2)}, {0}, aps.size());
  map.mean_dbm[map.Offset(0, 1, Band::k5G)] = -70;
  map.variance_db2[map.Offset(0, 1, Band::k5G)] = 9;
  const nlohmann::json geo = FingerprintMapGeoJson(map, aps, "F1 auf");
  ASSERT_EQ(geo["features"].size(), 1u);
  EXPECT_EQ(geo["features"][0]["geometry"]["coordinates"], nlohmann::json({1.0, 2.0}));
  EXPECT_EQ(geo["features"][0]["properties"]["solo@5"], -70.0);
  EXPECT_FALSE(geo["features"][0]["properties"].contains("AP,1@2.4"));
}

}  // namespace
}  // namespace auf
