#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "support/test_support.hpp"

namespace auf {
namespace {

using test::TempDir;
using test::ThrowsInputError;
using test::WriteText;

std::vector<Bssid> FourBssids() {
  return {Bssid(0xa0), Bssid(0xc0), Bssid(0xb0), Bssid(0xd0)};  // AP0 = a0/b0, AP1 = c0/d0
}

TEST(AufWideCsv, ColumnsMapToApsAndBandsAndMinus100IsLost) {
  const std::string text =
      "1562906797.000000,37.1,75.1,-31.000000,-100.000000,-40.5,-100\n"
      "1562906802.000000,37.0,75.0,-100,-59,-100,-77\n";
  const ScanLog log = ParseAufWideCsv(text, "survey0.csv", FourBssids());
  ASSERT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(log.aps.size(), 2u);
  EXPECT_EQ(log.aps[0].bssid[0], Bssid(0xa0));
  EXPECT_EQ(log.aps[0].bssid[1], Bssid(0xb0));
  const Scan& s0 = log.scans[0];
  EXPECT_EQ(s0.Find(0, Band::k2G4)->rssi_dbm, -31.0);
  EXPECT_FALSE(s0.Find(1, Band::k2G4)->rssi_dbm);
  EXPECT_EQ(s0.Find(0, Band::k5G)->rssi_dbm, -40.5);
  EXPECT_FALSE(s0.Find(1, Band::k5G)->rssi_dbm);
  EXPECT_EQ(log.readings_lost, 4u);
  EXPECT_DOUBLE_EQ(s0.pose_in_map.position_m.y(), 75.1);
}

TEST(AufWideCsv, ApListAcceptsQuotesAndTrailingCommas) {
  TempDir dir;
  WriteText(dir / "AP.txt", "\"d4:94:e8:21:0b:60\",\n\"d4:94:e8:21:0b:70\",\n\n");
  const auto bssids = ReadAufApList(dir / "AP.txt");
  ASSERT_EQ(bssids.size(), 2u);
  EXPECT_EQ(bssids[1].ToString(), "d4:94:e8:21:0b:70");
}

TEST(AufWideCsvBadInput, Problems) {
  EXPECT_TRUE(ThrowsInputError(
      [] { ParseAufWideCsv("1,2,3,-40,-50,-60\n", "s.csv", FourBssids()); }, 1, "",
      {"s.csv:1", "has 6 columns, expected 7"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { ParseAufWideCsv("1,2,3,-40,nan,-60,-70\n", "s.csv", FourBssids()); }, 1,
      "rssi[AP01,2.4] (column 5)", {"finite"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { ParseAufWideCsv("1,2,3,-40,-50,12,-70\n", "s.csv", FourBssids()); }, 1,
      "rssi[AP00,5] (column 6)", {"[-127, 0]"}));
  EXPECT_TRUE(ThrowsInputError([] { ParseAufWideCsv("", "s.csv", FourBssids()); }, 0, "",
                               {"empty"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { ParseAufWideCsv("1,2,3,-40,-50,-60,-70\n1,2", "s.csv", FourBssids()); }, 2, "",
      {"has 2 columns"}));  // truncated last line
  TempDir dir;
  WriteText(dir / "AP.txt", "aa:bb:cc:dd:ee:01\naa:bb:cc:dd:ee:02\naa:bb:cc:dd:ee:03\n");
  EXPECT_TRUE(ThrowsInputError([&] { ReadAufApList(dir / "AP.txt"); }, -1, "", {"must be 2N"}));
  WriteText(dir / "AP.txt", "aa:bb:cc:dd:ee:01\nnot-a-mac\n");
  EXPECT_TRUE(ThrowsInputError([&] { ReadAufApList(dir / "AP.txt"); }, 2, "bssid", {"MAC"}));
  WriteText(dir / "AP.txt", "");
  EXPECT_TRUE(ThrowsInputError([&] { ReadAufApList(dir / "AP.txt"); }, 0, "", {"empty"}));
  EXPECT_THROW(ReadAufApList(dir / "missing.txt"), IoError);
}

// The AuF authors' own robot survey (../shared/data, not redistributed): 86 scans and 19
// dual-band APs, paired as in ap_bssid_pairs.csv.
TEST(AufWideCsvRealData, SquareSurvey0LoadsWithItsPairs) {
  AUF_SKIP_WITHOUT_SHARED_DATA(shared);
  const auto site = shared / "wifi" / "auf_sldai_robot";
  if (!std::filesystem::exists(site / "AP.txt")) GTEST_SKIP() << "auf_sldai_robot is absent";
  const ScanLog log =
      ReadAufWideCsv(site / "3F_square" / "resurveyed" / "survey0.csv", site / "AP.txt");
  EXPECT_EQ(log.scans.size(), 86u);
  ASSERT_EQ(log.aps.size(), 19u);
  for (const AccessPoint& ap : log.aps.aps()) EXPECT_TRUE(ap.IsDualBand()) << ap.name;
  for (const Scan& scan : log.scans) EXPECT_EQ(scan.readings.size(), 38u);

  std::ifstream pairs(site / "ap_bssid_pairs.csv");
  std::string line;
  std::getline(pairs, line);  // header
  int rows = 0;
  while (std::getline(pairs, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 4u) << line;
    const auto index = static_cast<std::size_t>(std::stoi(f[0]));
    ASSERT_LT(index, log.aps.size());
    EXPECT_EQ(log.aps[index].bssid[0]->ToString(), f[1]);
    EXPECT_EQ(log.aps[index].bssid[1]->ToString(), f[3]);
    ++rows;
  }
  EXPECT_EQ(rows, 19);
}

}  // namespace
}  // namespace auf
