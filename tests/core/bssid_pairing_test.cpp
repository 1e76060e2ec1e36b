#include "auf/core/intake/bssid_pairing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "auf/core/intake/scan_cleaning.hpp"
#include "auf/core/io/dataset_formats.hpp"
#include "support/test_support.hpp"

namespace auf {
namespace {

// A walk past a set of radios: each radio's RSSI falls with distance from its AP; `radios` gives
// (BSSID, band, AP x position). Radios at the same position are the same physical AP.
ScanLog Walk(const std::vector<std::tuple<std::string, std::string, double>>& radios, int scans = 40) {
  std::ostringstream csv;
  csv << "t_s,x_m,y_m,bssid,band,rssi_dbm,ssid\n";
  for (int s = 0; s < scans; ++s) {
    const double x = s * 1.5;
    for (const auto& [bssid, band, at] : radios) {
      const double d = std::hypot(x - at, 3.0);
      const double rssi = std::round(-35 - 25 * std::log10(d) - (band == "5" ? 6 : 0) + 2 * std::sin(1.7 * s + at));
      if (rssi < -90) continue;
      csv << s * 2 << ',' << x << ",0," << bssid << ',' << band << ',' << rssi << ",net\n";
    }
  }
  return ParseScanLogCsv(csv.str(), "walk.csv");
}

std::vector<std::pair<std::string, std::string>> Pairs(const PairingResult& r) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const BssidPair& p : r.pairs) out.emplace_back(p.bssid_2g4.ToString(), p.bssid_5g.ToString());
  return out;
}

TEST(BssidPairing, VendorRulesWithTheFamilysRuleWinningAnAmbiguity) {
  // Three Huawei-like APs (+0x10); 21:0b:60 could also pair with 21:0b:50 by -0x10.
  const ScanLog log = Walk({{"d4:94:e8:21:0b:40", "2.4", 5}, {"d4:94:e8:21:0b:50", "5", 5},
                            {"d4:94:e8:21:0b:60", "2.4", 30}, {"d4:94:e8:21:0b:70", "5", 30},
                            {"d4:94:e8:19:a6:a0", "2.4", 50}, {"d4:94:e8:19:a6:b0", "5", 50}});
  const PairingResult r = FindBssidPairs(log);
  EXPECT_EQ(Pairs(r), (std::vector<std::pair<std::string, std::string>>{{"d4:94:e8:21:0b:40", "d4:94:e8:21:0b:50"},
                                                                        {"d4:94:e8:21:0b:60", "d4:94:e8:21:0b:70"},
                                                                        {"d4:94:e8:19:a6:a0", "d4:94:e8:19:a6:b0"}}));
  for (const BssidPair& p : r.pairs) {
    EXPECT_EQ(p.rule, "last octet +0x10");
    EXPECT_GT(p.correlation, 0.8);
    EXPECT_GT(p.confidence, 0.7);
  }
  const ScanLog paired = ApplyBssidPairs(log, r);
  EXPECT_EQ(paired.aps.size(), 3u);
  for (const AccessPoint& ap : paired.aps.aps()) EXPECT_TRUE(ap.IsDualBand());
  std::size_t readings = 0;
  for (const Scan& s : paired.scans) readings += s.readings.size();
  std::size_t before = 0;
  for (const Scan& s : log.scans) before += s.readings.size();
  EXPECT_EQ(readings, before);
}

TEST(BssidPairing, FlippedBitAndPerSsidFirstOctet) {
  const ScanLog log = Walk({{"02:8d:db:93:de:a9", "2.4", 10}, {"02:8d:cb:93:de:a9", "5", 10},
                            {"1a:74:9c:2b:19:c6", "2.4", 40}, {"1e:74:9c:2b:19:c7", "5", 40}});
  const PairingResult r = FindBssidPairs(log);
  ASSERT_EQ(r.pairs.size(), 2u);
  EXPECT_EQ(r.pairs[0].rule, "bit 4 of octet 3");
  EXPECT_EQ(r.pairs[1].rule, "last octet +0x01 + first octet");
}

TEST(BssidPairing, TheScansRejectARuleTheyContradict) {
  // Same MAC rule, but the 5 GHz radio is far from the 2.4 GHz one: never heard together.
  const ScanLog log = Walk({{"aa:bb:cc:00:00:10", "2.4", 0}, {"aa:bb:cc:00:00:11", "5", 58}}, 60);
  const PairingResult r = FindBssidPairs(log);
  EXPECT_TRUE(r.pairs.empty());
  EXPECT_EQ(r.rejected_by_scans, 1u);
}

TEST(BssidPairing, PairTableByNameSetsTheBandsOfAnonymousRadios) {
  const ScanLog log = ParseWideRssiCsv("MAC1,MAC2,MAC3,ECoord,NCoord,FloorID\n-44,-48,-70,1,2,1\n-50,-57,100,2,2,1\n", "sod.csv");
  const PairingResult r = FindBssidPairs(log, ParsePairTableCsv("ID,Attribute_2.4,Attribute_5\n1,MAC1,MAC2\n2,MAC9,MAC10\n", "t.csv"));
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_EQ(r.table_entries_not_found, std::vector<std::string>{"MAC9 / MAC10"});
  const ScanLog paired = ApplyBssidPairs(log, r);
  ASSERT_EQ(paired.aps.size(), 2u);
  EXPECT_TRUE(paired.aps[0].IsDualBand());
  EXPECT_EQ(paired.scans[0].Find(0, Band::k5G)->rssi_dbm, -48.0);
  EXPECT_FALSE(paired.aps[1].IsDualBand());
}

TEST(BssidPairing, ReproducesTheAuthorsPairsFromTheBssidsAlone) {
  AUF_SKIP_WITHOUT_SHARED_DATA(shared);
  const auto root = shared / "wifi" / "auf_sldai_robot";
  for (const char* site : {"3F_square", "3F_corridor"}) {
    const ScanLog radios = SplitIntoRadios(ReadAufWideCsv(root / site / "resurveyed" / "survey0.csv", root / "AP.txt"));
    const PairingResult r = FindBssidPairs(radios);
    std::ostringstream ours;
    for (const BssidPair& p : r.pairs) ours << p.bssid_2g4.ToString() << ',' << p.bssid_5g.ToString() << '\n';
    std::ostringstream theirs;
    std::istringstream file(test::ReadText(root / "ap_bssid_pairs.csv"));
    std::string line;
    std::getline(file, line);  // header
    while (std::getline(file, line)) {
      std::istringstream cells(line);
      std::string index, b24, c24, b5;
      std::getline(cells, index, ',');
      std::getline(cells, b24, ',');
      std::getline(cells, c24, ',');
      std::getline(cells, b5, ',');
      theirs << b24 << ',' << b5 << '\n';
    }
    EXPECT_EQ(ours.str(), theirs.str()) << site;
  }
}

TEST(ScanCleaning, DuplicatesLocalMacsAndStaleValues) {
  std::ostringstream csv;
  csv << "t_s,x_m,y_m,bssid,band,rssi_dbm\n";
  for (int s = 0; s < 6; ++s) {
    csv << s << ',' << s * 2 << ",0,aa:bb:cc:00:00:10,2.4," << (s < 5 ? -60 : -61) << '\n';  // cached 5 times
    csv << s << ',' << s * 2 << ",0,aa:bb:cc:00:00:20,2.4," << -50 - s << '\n';
    csv << s << ',' << s * 2 << ",0,06:11:22:33:44:55,2.4,-40\n";                         // a phone hotspot
    csv << s << ',' << s * 2 << ",0,0a:74:9c:2b:4d:1a,2.4," << -70 - s << '\n';            // multi-SSID AP ...
    csv << s << ',' << s * 2 << ",0,0e:74:9c:2b:4d:1a,2.4," << -71 - s << '\n';            // ... its sibling
  }
  csv << "0,0,0,aa:bb:cc:00:00:20,2.4,-20\n";   // the first scan written again, later
  csv << "5,11,0,aa:bb:cc:00:00:20,2.4,-20\n";  // the last one's time stamp elsewhere: another device
  ScanLog log = ParseScanLogCsv(csv.str(), "c.csv");
  ASSERT_EQ(log.scans.size(), 8u);
  ImportDiagnostics diagnostics;
  CleanScanLog(&log, {}, &diagnostics);
  EXPECT_EQ(log.scans.size(), 7u);
  EXPECT_EQ(diagnostics.excluded.at("duplicate_timestamp.scans"), 1u);
  EXPECT_EQ(diagnostics.excluded.at("locally_administered_bssid.radios"), 1u);
  EXPECT_EQ(diagnostics.excluded.at("locally_administered_bssid.readings"), 6u);
  EXPECT_EQ(diagnostics.excluded.at("stale_reading.readings"), 4u);
  for (const Scan& s : log.scans) {
    if (s.pose_in_map.position_m.x() == 11) continue;  // the other device's scan
    EXPECT_EQ(s.readings.size(), s.t_s == 0 || s.t_s == 5 ? 4u : 3u) << s.t_s;
  }
}

}  // namespace
}  // namespace auf
