#include "auf/core/intake/bssid_pairing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/statistics.hpp"
#include "io/text_table.hpp"

namespace auf {

namespace {

constexpr std::uint8_t kLocalAdminBit = 0x02;

// One single-band radio with its readings, by scan.
struct Radio {
  int ap = -1;
  Band band = Band::k2G4;
  Bssid bssid;
  std::string ssid;
  std::vector<std::pair<std::size_t, double>> heard;  // (scan, rssi), scan ascending
};

std::vector<Radio> SingleBandRadios(const ScanLog& log) {
  std::vector<Radio> radios;
  std::vector<int> radio_of(log.aps.size(), -1);
  for (std::size_t a = 0; a < log.aps.size(); ++a) {
    const AccessPoint& ap = log.aps[a];
    if (ap.IsDualBand()) continue;
    const Band band = ap.HasBand(Band::k2G4) ? Band::k2G4 : Band::k5G;
    radio_of[a] = static_cast<int>(radios.size());
    radios.push_back({static_cast<int>(a), band, *ap.bssid[BandIndex(band)], ap.ssid, {}});
  }
  for (std::size_t s = 0; s < log.scans.size(); ++s) {
    for (const Reading& r : log.scans[s].readings) {
      const int radio = radio_of[static_cast<std::size_t>(r.ap)];
      if (radio >= 0 && r.rssi_dbm)
        radios[static_cast<std::size_t>(radio)].heard.emplace_back(s, *r.rssi_dbm);
    }
  }
  return radios;
}

// Scan evidence between two radios.
void Weigh(const Radio& a, const Radio& b, BssidPair* pair) {
  std::vector<std::pair<double, double>> both;
  std::size_t i = 0, j = 0;
  while (i < a.heard.size() && j < b.heard.size()) {
    if (a.heard[i].first < b.heard[j].first) {
      ++i;
    } else if (b.heard[j].first < a.heard[i].first) {
      ++j;
    } else {
      both.emplace_back(a.heard[i].second, b.heard[j].second);
      ++i;
      ++j;
    }
  }
  pair->scans_2g4 = a.heard.size();
  pair->scans_5g = b.heard.size();
  pair->co_heard_scans = both.size();
  const std::size_t rarer = std::min(a.heard.size(), b.heard.size());
  if (rarer > 0)
    pair->co_visibility = static_cast<double>(both.size()) / static_cast<double>(rarer);
  if (both.size() >= 3) {
    std::vector<double> x, y;
    for (const auto& [u, v] : both) {
      x.push_back(u);
      y.push_back(v);
    }
    // Constant readings on one side carry no spatial evidence either way: 0.
    const double r = PearsonR(x, y);
    pair->correlation = std::isnan(r) ? 0.0 : r;
  }
}

std::string Hex(int value) {
  char text[16];
  std::snprintf(text, sizeof(text), "%s0x%02x", value < 0 ? "-" : "+", std::abs(value));
  return text;
}

// The MAC rule relating a 2.4 GHz and a 5 GHz BSSID, or empty.
std::string MacRule(const Bssid& a, const Bssid& b, const PairingParams& params) {
  std::string first;
  if (a.octet(0) != b.octet(0)) {
    const bool both_local = (a.octet(0) & kLocalAdminBit) && (b.octet(0) & kLocalAdminBit) &&
                            !(a.octet(0) & 1) && !(b.octet(0) & 1);
    if (!params.local_admin_first_octet || !both_local) return {};
    first = " + first octet";
  }
  bool middle_equal = true;
  for (int i = 1; i <= 4; ++i) middle_equal = middle_equal && a.octet(i) == b.octet(i);
  if (middle_equal) {
    const int delta = static_cast<int>(b.octet(5)) - static_cast<int>(a.octet(5));
    if (delta == 0) return first.empty() ? std::string() : "first octet";
    for (const int offset : params.last_octet_offsets) {
      if (delta == offset || delta == offset + (offset < 0 ? 256 : -256))
        return "last octet " + Hex(offset) + first;
    }
  }
  if (params.flipped_bit_rule && a.octet(5) == b.octet(5) && a.octet(1) == b.octet(1) &&
      a.octet(4) == b.octet(4)) {
    for (const int octet : {2, 3}) {
      const int x = a.octet(octet) ^ b.octet(octet);
      const int other = octet == 2 ? 3 : 2;
      if (a.octet(other) == b.octet(other) && x != 0 && (x & (x - 1)) == 0) {
        int bit = 0;
        while ((1 << bit) != x) ++bit;
        return "bit " + std::to_string(bit) + " of octet " + std::to_string(octet + 1) + first;
      }
    }
  }
  return {};
}

// Vendor family of a radio: its OUI, the first octet masked when locally administered.
std::uint32_t Family(const Bssid& b) {
  const std::uint32_t first = (b.octet(0) & kLocalAdminBit) ? 0x100u : b.octet(0);
  return (first << 16) | (static_cast<std::uint32_t>(b.octet(1)) << 8) | b.octet(2);
}

// An SSID without a band suffix ("cafe_5G", "cafe-2.4" -> "cafe"), lower case: vendors name the
// two radios' networks so.
std::string SsidStem(const std::string& ssid) {
  std::string s = io_detail::AsciiLower(ssid);
  for (const char* suffix : {"2.4ghz", "2.4g", "2.4", "2g", "5ghz", "5g", "5"}) {
    const std::string_view tail(suffix);
    if (s.size() > tail.size() + 1 && s.compare(s.size() - tail.size(), tail.size(), tail) == 0) {
      const char separator = s[s.size() - tail.size() - 1];
      if (separator == '_' || separator == '-' || separator == ' ' || tail.back() == 'g' || tail.back() == 'z') {
        s.resize(s.size() - tail.size());
        while (!s.empty() && (s.back() == '_' || s.back() == '-' || s.back() == ' ')) s.pop_back();
        break;
      }
    }
  }
  return s;
}

std::string BaseRule(const std::string& rule) { return rule.substr(0, rule.find(" + ")); }

}  // namespace

std::vector<PairTableEntry> ReadPairTableCsv(const std::filesystem::path& path) {
  return ParsePairTableCsv(io_detail::ReadFileText(path), path.string());
}

std::vector<PairTableEntry> ParsePairTableCsv(std::string text, const std::string& label) {
  io_detail::LineCursor cursor(std::move(text), label);
  std::string_view line;
  if (!cursor.NextContent(&line))
    throw InputError(label, 0, "", "file is empty: expected a header");
  const auto header = io_detail::SplitCsvLine(line, label, cursor.line_number());
  auto find = [&](std::initializer_list<const char*> names) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i) {
      const std::string lower = io_detail::AsciiLower(header[i]);
      for (const char* name : names) {
        if (lower == name) return i;
      }
    }
    return std::nullopt;
  };
  const auto c24 = find({"bssid_24", "bssid_2g4", "attribute_2.4"});
  const auto c5 = find({"bssid_5", "bssid_5g", "attribute_5"});
  if (!c24 || !c5) {
    throw InputError(label, cursor.line_number(), c24 ? "bssid_5" : "bssid_24",
                     "column missing: a pair table needs bssid_24 (or bssid_2g4, Attribute_2.4) "
                     "and bssid_5 (or bssid_5g, Attribute_5)");
  }
  std::vector<PairTableEntry> entries;
  while (cursor.NextContent(&line)) {
    const auto f = io_detail::SplitCsvLine(line, label, cursor.line_number());
    if (f.size() <= std::max(*c24, *c5)) {
      throw InputError(label, cursor.line_number(), "",
                       "has " + std::to_string(f.size()) + " columns, the header " +
                           std::to_string(header.size()));
    }
    if (f[*c24].empty() || f[*c5].empty()) continue;  // a single-band AP of an AP table
    entries.push_back({f[*c24], f[*c5]});
  }
  return entries;
}

PairingResult FindBssidPairs(const ScanLog& log, const std::vector<PairTableEntry>& table,
                             const PairingParams& params) {
  const std::vector<Radio> radios = SingleBandRadios(log);
  PairingResult result;
  for (const Radio& r : radios) (r.band == Band::k2G4 ? result.radios_2g4 : result.radios_5g) += 1;
  std::vector<bool> used(radios.size(), false);
  auto radio_named = [&](const std::string& key) -> int {
    const auto bssid = Bssid::Parse(key);
    for (std::size_t i = 0; i < radios.size(); ++i) {
      if (bssid ? radios[i].bssid == *bssid
                : log.aps[static_cast<std::size_t>(radios[i].ap)].name == key)
        return static_cast<int>(i);
    }
    return -1;
  };
  auto make_pair = [&](const Radio& a, const Radio& b) {
    BssidPair pair;
    pair.ap_2g4 = a.ap;
    pair.ap_5g = b.ap;
    pair.bssid_2g4 = a.bssid;
    pair.bssid_5g = b.bssid;
    Weigh(a, b, &pair);
    return pair;
  };
  for (const PairTableEntry& entry : table) {
    const int a = radio_named(entry.radio_2g4), b = radio_named(entry.radio_5g);
    if (a < 0 || b < 0 || used[static_cast<std::size_t>(a)] || used[static_cast<std::size_t>(b)] ||
        a == b) {
      result.table_entries_not_found.push_back(entry.radio_2g4 + " / " + entry.radio_5g);
      continue;
    }
    // A table may name radios whose band the data did not give: the table decides.
    BssidPair pair =
        make_pair(radios[static_cast<std::size_t>(a)], radios[static_cast<std::size_t>(b)]);
    pair.source = PairSource::kTable;
    pair.rule = "table";
    pair.confidence = 1.0;
    used[static_cast<std::size_t>(a)] = used[static_cast<std::size_t>(b)] = true;
    result.pairs.push_back(pair);
  }
  if (!log.real_bssids || !log.bands_known) return result;

  std::vector<BssidPair> candidates;
  for (std::size_t i = 0; i < radios.size(); ++i) {
    if (radios[i].band != Band::k2G4 || used[i]) continue;
    for (std::size_t j = 0; j < radios.size(); ++j) {
      if (radios[j].band != Band::k5G || used[j]) continue;
      std::string rule = MacRule(radios[i].bssid, radios[j].bssid, params);
      if (rule.empty()) continue;
      BssidPair pair = make_pair(radios[i], radios[j]);
      pair.rule = std::move(rule);
      pair.ap_2g4 = static_cast<int>(i);  // radio indices until matched
      pair.ap_5g = static_cast<int>(j);
      candidates.push_back(std::move(pair));
    }
  }
  result.candidates = candidates.size();
  std::map<std::uint32_t, std::map<std::string, std::size_t>> rule_votes;
  std::map<std::uint32_t, std::size_t> family_candidates;
  for (const BssidPair& c : candidates) {
    ++rule_votes[Family(c.bssid_2g4)][BaseRule(c.rule)];
    ++family_candidates[Family(c.bssid_2g4)];
  }
  std::vector<BssidPair> scored;
  for (BssidPair& c : candidates) {
    const Radio& a = radios[static_cast<std::size_t>(c.ap_2g4)];
    const Radio& b = radios[static_cast<std::size_t>(c.ap_5g)];
    // A pair across first octets (per-SSID addresses) is weaker evidence than one within them.
    const bool across_first_octets = c.bssid_2g4.octet(0) != c.bssid_5g.octet(0);
    double confidence = params.rule_prior - (across_first_octets ? 0.1 : 0.0);
    if (!a.ssid.empty() && !b.ssid.empty()) confidence += SsidStem(a.ssid) == SsidStem(b.ssid) ? 0.15 : -0.25;
    const bool contradicted =
        (c.co_heard_scans >= params.min_co_heard_scans && c.correlation < params.min_correlation) ||
        (c.scans_2g4 >= params.min_scans_for_co_visibility &&
         c.scans_5g >= params.min_scans_for_co_visibility &&
         c.co_visibility < params.min_co_visibility);
    if (contradicted) {
      ++result.rejected_by_scans;
      continue;
    }
    if (c.co_heard_scans >= params.min_co_heard_scans) {
      confidence += (1.0 - confidence) * std::max(0.0, c.correlation) *
                    std::min(1.0, static_cast<double>(c.co_heard_scans) / 30.0);
    }
    const double share = static_cast<double>(rule_votes[Family(c.bssid_2g4)][BaseRule(c.rule)]) /
                         static_cast<double>(family_candidates[Family(c.bssid_2g4)]);
    c.confidence = std::clamp(confidence * (0.5 + 0.5 * share), 0.0, 1.0);
    if (c.confidence >= params.min_confidence) scored.push_back(std::move(c));
  }
  // One to one, best first; ties by BSSID for determinism.
  std::stable_sort(scored.begin(), scored.end(), [](const BssidPair& x, const BssidPair& y) {
    if (x.confidence != y.confidence) return x.confidence > y.confidence;
    return std::tie(x.bssid_2g4, x.bssid_5g) < std::tie(y.bssid_2g4, y.bssid_5g);
  });
  for (BssidPair& c : scored) {
    const auto i = static_cast<std::size_t>(c.ap_2g4), j = static_cast<std::size_t>(c.ap_5g);
    if (used[i] || used[j]) continue;
    used[i] = used[j] = true;
    c.ap_2g4 = radios[i].ap;
    c.ap_5g = radios[j].ap;
    result.pairs.push_back(std::move(c));
  }
  std::stable_sort(result.pairs.begin(), result.pairs.end(),
                   [](const BssidPair& x, const BssidPair& y) {
                     return std::tie(x.source, x.ap_2g4) < std::tie(y.source, y.ap_2g4);
                   });
  return result;
}

ScanLog ApplyBssidPairs(const ScanLog& log, const PairingResult& pairing) {
  std::vector<int> partner(log.aps.size(), -1);
  std::vector<bool> is_5g_side(log.aps.size(), false);
  for (const BssidPair& p : pairing.pairs) {
    partner[static_cast<std::size_t>(p.ap_2g4)] = p.ap_5g;
    partner[static_cast<std::size_t>(p.ap_5g)] = p.ap_2g4;
    is_5g_side[static_cast<std::size_t>(p.ap_5g)] = true;
  }
  ScanLog out;
  out.readings_lost = log.readings_lost;
  out.floor_of_scan = log.floor_of_scan;
  out.real_bssids = log.real_bssids;
  out.bands_known = log.bands_known || !pairing.pairs.empty();
  std::vector<int> new_index(log.aps.size(), -1);
  std::vector<Band> new_band(log.aps.size(), Band::k2G4);
  for (std::size_t a = 0; a < log.aps.size(); ++a) {
    if (is_5g_side[a]) continue;
    AccessPoint ap = log.aps[a];
    if (partner[a] >= 0) {
      const AccessPoint& other = log.aps[static_cast<std::size_t>(partner[a])];
      const auto& b24 = ap.bssid[BandIndex(Band::k2G4)] ? ap.bssid[BandIndex(Band::k2G4)]
                                                        : ap.bssid[BandIndex(Band::k5G)];
      const auto& b5 = other.bssid[BandIndex(Band::k5G)] ? other.bssid[BandIndex(Band::k5G)]
                                                         : other.bssid[BandIndex(Band::k2G4)];
      ap.bssid = {b24, b5};
      if (ap.ssid.empty()) ap.ssid = other.ssid;
      if (!ap.position_m) ap.position_m = other.position_m;
      new_band[a] = Band::k2G4;
      new_band[static_cast<std::size_t>(partner[a])] = Band::k5G;
    } else {
      new_band[a] = ap.HasBand(Band::k2G4) ? Band::k2G4 : Band::k5G;
    }
    new_index[a] = out.aps.Add(std::move(ap));
    if (partner[a] >= 0) new_index[static_cast<std::size_t>(partner[a])] = new_index[a];
  }
  out.scans = log.scans;
  for (Scan& scan : out.scans) {
    for (Reading& r : scan.readings) {
      const auto old = static_cast<std::size_t>(r.ap);
      // A dual-band AP of the input keeps its bands; a paired radio takes its side's band.
      if (!log.aps[old].IsDualBand()) r.band = new_band[old];
      r.ap = new_index[old];
    }
  }
  return out;
}

ScanLog SplitIntoRadios(const ScanLog& log) {
  ScanLog out;
  out.readings_lost = log.readings_lost;
  out.floor_of_scan = log.floor_of_scan;
  out.real_bssids = log.real_bssids;
  out.bands_known = log.bands_known;
  std::vector<std::array<int, kBandCount>> index(log.aps.size(), {-1, -1});
  for (std::size_t a = 0; a < log.aps.size(); ++a) {
    const AccessPoint& ap = log.aps[a];
    for (const Band band : kBands) {
      if (!ap.HasBand(band)) continue;
      AccessPoint radio;
      radio.name = ap.IsDualBand() ? ap.bssid[BandIndex(band)]->ToString() : ap.name;
      radio.ssid = ap.ssid;
      radio.position_m = ap.position_m;
      radio.bssid[BandIndex(band)] = ap.bssid[BandIndex(band)];
      index[a][static_cast<std::size_t>(BandIndex(band))] = out.aps.Add(std::move(radio));
    }
  }
  out.scans = log.scans;
  for (Scan& scan : out.scans) {
    for (Reading& r : scan.readings)
      r.ap = index[static_cast<std::size_t>(r.ap)][static_cast<std::size_t>(BandIndex(r.band))];
  }
  return out;
}

std::string FormatPairTable(const ScanLog& log, const PairingResult& pairing) {
  std::ostringstream out;
  out << "bssid_2g4,bssid_5g,name_2g4,name_5g,ssid_2g4,ssid_5g,rule,scans_2g4,scans_5g,co_heard,"
         "co_visibility,correlation,confidence\n";
  auto number = [](double v) {
    if (std::isnan(v)) return std::string();
    char text[32];
    std::snprintf(text, sizeof(text), "%.3f", v);
    return std::string(text);
  };
  for (const BssidPair& p : pairing.pairs) {
    AUF_CHECK(p.ap_2g4 >= 0 && p.ap_5g >= 0 && static_cast<std::size_t>(std::max(p.ap_2g4, p.ap_5g)) < log.aps.size())
        << "pair (" << p.ap_2g4 << ", " << p.ap_5g << ") of a log with " << log.aps.size() << " APs";
    const AccessPoint& a = log.aps[static_cast<std::size_t>(p.ap_2g4)];
    const AccessPoint& b = log.aps[static_cast<std::size_t>(p.ap_5g)];
    out << p.bssid_2g4.ToString() << ',' << p.bssid_5g.ToString() << ','
        << io_detail::CsvField(a.name) << ',' << io_detail::CsvField(b.name) << ','
        << io_detail::CsvField(a.ssid) << ',' << io_detail::CsvField(b.ssid) << ','
        << io_detail::CsvField(p.rule) << ',' << p.scans_2g4 << ',' << p.scans_5g << ','
        << p.co_heard_scans << ',' << number(p.co_visibility) << ',' << number(p.correlation) << ','
        << number(p.confidence) << '\n';
  }
  out << "# " << pairing.pairs.size() << " pairs from " << pairing.radios_2g4
      << " radios at 2.4 GHz and " << pairing.radios_5g << " at 5 GHz; " << pairing.candidates
      << " MAC-rule candidates, " << pairing.rejected_by_scans << " rejected by the scans";
  if (!log.real_bssids)
    out << "; the radios have anonymous ids, so only a pair table can pair them";
  out << '\n';
  for (const std::string& entry : pairing.table_entries_not_found)
    out << "# table entry not found: " << entry << '\n';
  return out.str();
}

}  // namespace auf
