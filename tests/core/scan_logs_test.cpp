#include <gtest/gtest.h>

#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "support/test_support.hpp"

namespace auf {
namespace {

using test::ThrowsInputError;

constexpr const char* kHeader = "t_s,x_m,y_m,bssid,band,rssi_dbm\n";

ApTable TwoDualBandAps() {
  ApTable aps;
  for (int i = 0; i < 2; ++i) {
    AccessPoint ap;
    ap.name = "AP" + std::to_string(i);
    ap.ssid = i == 0 ? "dept, \"guest\"" : "dept";
    ap.bssid[0] = Bssid(0xd494e8000000ull + 0x20 * static_cast<unsigned>(i));
    ap.bssid[1] = Bssid(0xd494e8000010ull + 0x20 * static_cast<unsigned>(i));
    ap.position_m = Point2d(1.5 * i, -2.0);
    aps.Add(ap);
  }
  return aps;
}

TEST(ScanLogCsv, GroupsConsecutiveRowsIntoScansAndKeepsLostExplicit) {
  const std::string text = std::string("# comment\n") + kHeader +
                           "0,1.0,2.0,aa:bb:cc:dd:ee:01,2.4,-40\n"
                           "0,1.0,2.0,aa:bb:cc:dd:ee:02,5,\n"
                           "3,1.5,2.0,aa:bb:cc:dd:ee:01,2.4,-42.5\n";
  const ScanLog log = ParseScanLogCsv(text, "log.csv");
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.aps.size(), 2u);  // unknown BSSIDs become single-band APs
  EXPECT_EQ(log.scans[0].readings.size(), 2u);
  EXPECT_EQ(log.scans[0].readings[0].rssi_dbm, -40.0);
  EXPECT_FALSE(log.scans[0].readings[1].rssi_dbm.has_value());
  EXPECT_EQ(log.scans[0].readings[1].band, Band::k5G);
  EXPECT_EQ(log.scans[1].readings[0].rssi_dbm, -42.5);
  EXPECT_EQ(log.readings_lost, 1u);
}

TEST(ScanLogCsv, FrequencyColumnAndScanIdColumnAndAnyColumnOrder) {
  const std::string text =
      "rssi_dbm,freq_mhz,bssid,scan_id,y_m,x_m,t_s,yaw_rad\n"
      "-50,2437,aa:bb:cc:dd:ee:01,7,0,0,10,0.5\n"
      "-61,5180,aa:bb:cc:dd:ee:02,7,0,0,10,0.5\n"
      "-52,2437,aa:bb:cc:dd:ee:01,8,0,0,10,0.5\n";
  const ScanLog log = ParseScanLogCsv(text, "log.csv");
  ASSERT_EQ(log.scans.size(), 2u);  // scan_id separates scans with equal time and place
  EXPECT_EQ(log.scans[0].readings[1].band, Band::k5G);
  EXPECT_DOUBLE_EQ(log.scans[0].pose_in_map.yaw_rad, 0.5);
}

TEST(ScanLogCsv, KnownApsPairBandsIntoOnePhysicalAp) {
  ScanLogReadOptions options;
  options.known_aps = TwoDualBandAps();
  const std::string text = std::string(kHeader) + "0,0,0,d4:94:e8:00:00:00,2.4,-40\n"
                                                  "0,0,0,d4:94:e8:00:00:10,5,-49\n";
  const ScanLog log = ParseScanLogCsv(text, "log.csv", options);
  EXPECT_EQ(log.aps.size(), 2u);
  EXPECT_EQ(log.scans[0].readings[0].ap, 0);
  EXPECT_EQ(log.scans[0].readings[1].ap, 0);
}

TEST(ScanLogCsv, WriteThenReadRoundTrips) {
  const ApTable aps = TwoDualBandAps();
  std::vector<Scan> scans(3);
  for (int s = 0; s < 3; ++s) {
    scans[s].t_s = 3.0 * s + 0.125;
    scans[s].pose_in_map.position_m = Point2d(0.1 * s, 1.0 / 3.0);
    scans[s].pose_in_map.yaw_rad = -0.7 * s;
    for (int ap = 0; ap < 2; ++ap) {
      for (Band band : kBands) {
        std::optional<double> rssi;
        if ((s + ap) % 3 != 0) rssi = -40.0 - s - 7 * ap - (band == Band::k5G ? 8 : 0);
        scans[s].readings.push_back(Reading{ap, band, rssi});
      }
    }
  }
  std::ostringstream out;
  WriteScanLogCsv(out, scans, aps);
  ScanLogReadOptions options;
  options.known_aps = aps;
  const ScanLog log = ParseScanLogCsv(out.str(), "roundtrip.csv", options);
  EXPECT_EQ(log.scans, scans);
  EXPECT_EQ(log.aps, aps);
}

TEST(ScanLogCsvBadInput, EveryProblemNamesFileLineAndField) {
  struct Case {
    std::string body;
    int line;
    const char* field;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4,nan\n", 2, "rssi_dbm", "must be finite"},
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4,inf\n", 2, "rssi_dbm", "must be finite"},
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4,3\n", 2, "rssi_dbm", "[-127, 0]"},
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4,-130\n", 2, "rssi_dbm", "[-127, 0]"},
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4,-4x\n", 2, "rssi_dbm", "must be a number"},
      {"0,nan,2,aa:bb:cc:dd:ee:01,2.4,-40\n", 2, "x_m", "finite"},
      {"abc,1,2,aa:bb:cc:dd:ee:01,2.4,-40\n", 2, "t_s", "number"},
      {"0,1,2,aa:bb:cc:dd:ee,2.4,-40\n", 2, "bssid", "MAC address"},
      {"0,1,2,aa:bb:cc:dd:ee:01,6,-40\n", 2, "band", "2.4 or 5"},
      {"0,1,2,aa:bb:cc:dd:ee:01,,-40\n", 2, "band", "is empty"},
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4,-40\n0,1,2,aa:bb:cc:dd:ee:01,2.4,-41\n", 3, "bssid",
       "twice in one scan"},
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4\n", 2, "", "has 5 columns, the header has 6"},
      {"0,1,2,aa:bb:cc:dd:ee:01,2.4,-40,9\n", 2, "", "has 7 columns"},
      {"0,1,2,\"aa:bb:cc:dd:ee:01,2.4,-40\n", 2, "", "unterminated"},
  };
  for (const Case& c : cases) {
    EXPECT_TRUE(ThrowsInputError([&] { ParseScanLogCsv(kHeader + c.body, "log.csv"); }, c.line,
                                 c.field, {"log.csv:", c.fragment}))
        << c.body;
  }
}

TEST(ScanLogCsvBadInput, HeaderProblems) {
  EXPECT_TRUE(ThrowsInputError([] { ParseScanLogCsv("", "log.csv"); }, 0, "", {"empty"}));
  EXPECT_TRUE(ThrowsInputError([] { ParseScanLogCsv("# only a comment\n", "log.csv"); }, 0, "",
                               {"empty"}));
  EXPECT_TRUE(ThrowsInputError([] { ParseScanLogCsv(kHeader, "log.csv"); }, 1, "", {"no readings"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { ParseScanLogCsv("t_s,x_m,y_m,bssid,band,rssi_dbm,colour\n", "log.csv"); }, 1, "colour",
      {"unknown column"}));
  EXPECT_TRUE(ThrowsInputError([] { ParseScanLogCsv("t_s,x_m,bssid,band,rssi_dbm\n", "log.csv"); },
                               1, "y_m", {"required column"}));
  EXPECT_TRUE(ThrowsInputError([] { ParseScanLogCsv("t_s,x_m,y_m,bssid,rssi_dbm\n", "log.csv"); },
                               1, "band", {"freq_mhz"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { ParseScanLogCsv("t_s,x_m,y_m,bssid,band,band,rssi_dbm\n", "log.csv"); }, 1, "band",
      {"twice"}));
}

TEST(ScanLogCsvBadInput, FrequencyAndScanIdRules) {
  const std::string header = "t_s,x_m,y_m,bssid,band,freq_mhz,rssi_dbm,scan_id\n";
  EXPECT_TRUE(ThrowsInputError(
      [&] { ParseScanLogCsv(header + "0,0,0,aa:bb:cc:dd:ee:01,,5955,-40,1\n", "log.csv"); }, 2,
      "freq_mhz", {"not a 2.4 GHz"}));
  EXPECT_TRUE(ThrowsInputError(
      [&] { ParseScanLogCsv(header + "0,0,0,aa:bb:cc:dd:ee:01,5,2412,-40,1\n", "log.csv"); }, 2,
      "freq_mhz", {"contradicts"}));
  EXPECT_TRUE(ThrowsInputError(
      [&] {
        ParseScanLogCsv(header + "0,0,0,aa:bb:cc:dd:ee:01,2.4,,-40,1\n"
                                 "1,0,0,aa:bb:cc:dd:ee:01,2.4,,-40,2\n"
                                 "2,0,0,aa:bb:cc:dd:ee:02,2.4,,-40,1\n",
                        "log.csv");
      },
      4, "scan_id", {"consecutive"}));
  EXPECT_TRUE(ThrowsInputError(
      [&] {
        ParseScanLogCsv(header + "0,0,0,aa:bb:cc:dd:ee:01,2.4,,-40,1\n"
                                 "1,0,0,aa:bb:cc:dd:ee:02,2.4,,-40,1\n",
                        "log.csv");
      },
      3, "t_s", {"differs within scan_id"}));
}

TEST(ScanLogCsvBadInput, KnownBssidOnTheWrongBand) {
  ScanLogReadOptions options;
  options.known_aps = TwoDualBandAps();
  EXPECT_TRUE(ThrowsInputError(
      [&] {
        ParseScanLogCsv(std::string(kHeader) + "0,0,0,d4:94:e8:00:00:10,2.4,-40\n", "log.csv",
                        options);
      },
      2, "band", {"5 GHz radio of AP 'AP0'"}));
}

TEST(ApTableCsv, RoundTripsIncludingQuotedSsid) {
  const ApTable aps = TwoDualBandAps();
  std::ostringstream out;
  WriteApTableCsv(out, aps);
  EXPECT_EQ(ParseApTableCsv(out.str(), "aps.csv"), aps);
}

TEST(ApTableCsvBadInput, Problems) {
  const std::string header = "name,ssid,bssid_24,bssid_5,x_m,y_m\n";
  EXPECT_TRUE(ThrowsInputError([] { ParseApTableCsv("name,bssid\n", "aps.csv"); }, 1, "",
                               {"header must be"}));
  EXPECT_TRUE(ThrowsInputError(
      [&] { ParseApTableCsv(header + "A,,aa:bb:cc:dd:ee:zz,,,\n", "aps.csv"); }, 2, "bssid_24",
      {"MAC"}));
  EXPECT_TRUE(ThrowsInputError(
      [&] { ParseApTableCsv(header + "A,,aa:bb:cc:dd:ee:01,,1,\n", "aps.csv"); }, 2, "y_m",
      {"both"}));
  EXPECT_TRUE(ThrowsInputError(
      [&] {
        ParseApTableCsv(header + "A,,aa:bb:cc:dd:ee:01,,,\nB,,aa:bb:cc:dd:ee:01,,,\n", "aps.csv");
      },
      3, "", {"another access point"}));
  EXPECT_TRUE(ThrowsInputError([&] { ParseApTableCsv(header + "A,,,,,\n", "aps.csv"); }, 2, "",
                               {"no BSSID"}));
  EXPECT_TRUE(ThrowsInputError([&] { ParseApTableCsv(header + ",,aa:bb:cc:dd:ee:01,,,\n", "aps.csv"); },
                               2, "name", {"empty"}));
}

}  // namespace
}  // namespace auf
