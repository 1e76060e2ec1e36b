#include "auf/core/io/dataset_formats.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>

#include "auf/core/error.hpp"
#include "io/text_table.hpp"

namespace auf {

using io_detail::FieldContext;
using io_detail::LineCursor;
using io_detail::SplitCsvLine;

namespace {


// Radios of one log, found by BSSID in O(1) (ApTable::Find is a scan of the table).
class RadioIndex {
 public:
  explicit RadioIndex(ApTable* aps) : aps_(aps) {
    for (std::size_t i = 0; i < aps->size(); ++i) {
      for (const Band band : kBands) {
        if (const auto& b = (*aps)[i].bssid[BandIndex(band)])
          index_[b->value()] = static_cast<int>(i);
      }
    }
  }
  // The AP of this radio, added as a single-band AP named `name` when new.
  int Get(const Bssid& bssid, Band band, const std::string& name, const std::string& ssid) {
    if (const auto it = index_.find(bssid.value()); it != index_.end()) return it->second;
    AccessPoint ap;
    ap.name = name;
    ap.ssid = ssid;
    ap.bssid[BandIndex(band)] = bssid;
    const int index = aps_->Add(std::move(ap));
    index_[bssid.value()] = index;
    return index;
  }
  std::optional<int> Find(const Bssid& bssid) const {
    const auto it = index_.find(bssid.value());
    return it == index_.end() ? std::nullopt : std::optional<int>(it->second);
  }

 private:
  ApTable* aps_;
  std::unordered_map<std::uint64_t, int> index_;
};

// Seconds since the unix epoch of a UTC civil time.
double UtcSeconds(const FieldContext& at, std::string_view field, std::string_view text, int year,
                  int month, int day, int hour, int minute, int second) {
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60) {
    throw InputError(at.file, at.line, std::string(field),
                     "= '" + std::string(text) + "': not a valid date and time");
  }
  std::tm tm{};
  tm.tm_year = year - 1900;
  tm.tm_mon = month - 1;
  tm.tm_mday = day;
  tm.tm_hour = hour;
  tm.tm_min = minute;
  tm.tm_sec = second;
  return static_cast<double>(timegm(&tm));
}

int Digits(std::string_view text, std::size_t from, std::size_t count) {
  int value = 0;
  for (std::size_t i = from; i < from + count; ++i) value = value * 10 + (text[i] - '0');
  return value;
}

// yyyyMMddHHmmssSSS -> unix seconds (UTC).
double ParseCompactTimestamp(const FieldContext& at, std::string_view field,
                             std::string_view text) {
  if (text.size() != 17 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw InputError(at.file, at.line, std::string(field),
                     "= '" + std::string(text) + "': must be yyyyMMddHHmmssSSS (17 digits)");
  }
  return UtcSeconds(at, field, text, Digits(text, 0, 4), Digits(text, 4, 2), Digits(text, 6, 2),
                    Digits(text, 8, 2), Digits(text, 10, 2), Digits(text, 12, 2)) +
         Digits(text, 14, 3) / 1000.0;
}

// "YYYY-MM-DD HH:MM:SS" -> unix seconds (UTC).
double ParseIsoDateTime(const FieldContext& at, std::string_view field, std::string_view text) {
  static constexpr std::string_view kShape = "dddd-dd-dd dd:dd:dd";
  bool ok = text.size() == kShape.size();
  for (std::size_t i = 0; ok && i < kShape.size(); ++i) {
    ok = kShape[i] == 'd' ? (text[i] >= '0' && text[i] <= '9')
                          : (text[i] == kShape[i] || (i == 10 && text[i] == 'T'));
  }
  if (!ok)
    throw InputError(at.file, at.line, std::string(field),
                     "= '" + std::string(text) + "': must be YYYY-MM-DD HH:MM:SS");
  return UtcSeconds(at, field, text, Digits(text, 0, 4), Digits(text, 5, 2), Digits(text, 8, 2),
                    Digits(text, 11, 2), Digits(text, 14, 2), Digits(text, 17, 2));
}

std::optional<Band> BandFromChannel(long long channel) {
  if (channel >= 1 && channel <= 14) return Band::k2G4;
  if (channel >= 32 && channel <= 177) return Band::k5G;
  return std::nullopt;
}

// A header's column by any of its names (case-insensitive).
std::optional<std::size_t> ColumnOf(const std::vector<std::string>& header,
                                    std::initializer_list<const char*> names) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string lower = io_detail::AsciiLower(header[i]);
    for (const char* name : names) {
      if (lower == io_detail::AsciiLower(name)) return i;
    }
  }
  return std::nullopt;
}

std::size_t RequiredColumn(const std::vector<std::string>& header,
                           std::initializer_list<const char*> names, const std::string& label,
                           std::size_t line) {
  if (const auto column = ColumnOf(header, names)) return *column;
  std::string list;
  for (const char* name : names) list += (list.empty() ? "" : " or ") + std::string(name);
  throw InputError(label, line, *names.begin(), "required column is missing (" + list + ")");
}

std::string FloorName(const std::optional<double>& building, double floor) {
  auto integer = [](double v) {
    // Integral ids print as integers; anything else (or beyond a long long) as read.
    return v == std::round(v) && std::abs(v) < 1e15 ? std::to_string(static_cast<long long>(v))
                                                    : io_detail::FormatDouble(v);
  };
  // Floor names key metrics and file names: no dots ("F2.5" -> "F2_5").
  std::string name = (building ? "B" + integer(*building) : std::string()) + "F" + integer(floor);
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
}

// Splits "a:b,c:d,..." into (id, value) text pairs.
std::vector<std::pair<std::string, std::string>> SplitIdList(const FieldContext& at,
                                                             std::string_view field,
                                                             std::string_view line) {
  std::vector<std::pair<std::string, std::string>> items;
  std::size_t begin = 0;
  while (begin <= line.size()) {
    std::size_t end = line.find(',', begin);
    if (end == std::string_view::npos) end = line.size();
    const std::string_view item = line.substr(begin, end - begin);
    if (!item.empty()) {
      const std::size_t colon = item.find(':');
      if (colon == std::string_view::npos || colon == 0 || colon + 1 == item.size()) {
        throw InputError(at.file, at.line, std::string(field),
                         "= '" + std::string(item) + "': must be id:value");
      }
      items.emplace_back(std::string(item.substr(0, colon)), std::string(item.substr(colon + 1)));
    }
    begin = end + 1;
  }
  return items;
}

// All non-comment lines of a file.
std::vector<std::pair<std::size_t, std::string>> ContentLines(std::string text,
                                                              const std::string& label) {
  LineCursor cursor(std::move(text), label);
  std::vector<std::pair<std::size_t, std::string>> lines;
  std::string_view line;
  while (cursor.NextContent(&line)) lines.emplace_back(cursor.line_number(), std::string(line));
  return lines;
}

// The same id gets the same stand-in BSSID in every collection, so that surveys and test sets of
// different days share radios: the 8-digit id itself (< 2^27), bit 31 for an id's 5 GHz radio;
// a non-numeric id by its FNV-1a hash.
Bssid UmDsiStandIn(const std::string& id, Band band) {
  std::uint32_t value = 0;
  const bool numeric = !id.empty() && id.size() <= 9 &&
                       std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (numeric) {
    value = static_cast<std::uint32_t>(std::stoul(id));
  } else {
    value = 2166136261u;
    for (const char c : id) value = (value ^ static_cast<unsigned char>(c)) * 16777619u;
    value &= 0x7fffffffu;
  }
  return StandInBssid(band == Band::k5G ? (value | 0x80000000u) : value);
}

}  // namespace

Point2d ProjectToLocalM(const GeoOrigin& origin, double lat_deg, double lon_deg) {
  constexpr double kEarthRadiusM = 6371008.8;  // mean radius (IUGG)
  constexpr double kRad = std::numbers::pi / 180.0;
  return Point2d(
      kEarthRadiusM * std::cos(origin.lat_deg * kRad) * (lon_deg - origin.lon_deg) * kRad,
      kEarthRadiusM * (lat_deg - origin.lat_deg) * kRad);
}

// ---- WiGLE ------------------------------------------------------------------------------------

ScanLog ReadWigleCsv(const std::filesystem::path& path, std::optional<GeoOrigin>* origin,
                     const ImportPolicy& policy) {
  return ParseWigleCsv(io_detail::ReadFileText(path), path.string(), origin, policy);
}

ScanLog ParseWigleCsv(std::string text, const std::string& label, std::optional<GeoOrigin>* origin,
                      const ImportPolicy& policy) {
  AUF_CHECK(origin != nullptr) << "ParseWigleCsv needs an origin slot";
  LineCursor cursor(std::move(text), label);
  std::string_view line;
  if (!cursor.Next(&line) || line.rfind("WigleWifi-", 0) != 0) {
    throw InputError(label, cursor.line_number(), "",
                     "not a WiGLE CSV: the first line must start with 'WigleWifi-'");
  }
  if (!cursor.NextContent(&line))
    throw InputError(label, cursor.line_number(), "", "no header line after the pre-header");
  const std::vector<std::string> header = SplitCsvLine(line, label, cursor.line_number());
  const std::size_t header_line = cursor.line_number();
  const std::size_t mac = RequiredColumn(header, {"MAC"}, label, header_line);
  const std::size_t first_seen = RequiredColumn(header, {"FirstSeen"}, label, header_line);
  const std::size_t rssi_col = RequiredColumn(header, {"RSSI"}, label, header_line);
  const std::size_t lat = RequiredColumn(header, {"CurrentLatitude"}, label, header_line);
  const std::size_t lon = RequiredColumn(header, {"CurrentLongitude"}, label, header_line);
  const std::size_t channel_col = RequiredColumn(header, {"Channel"}, label, header_line);
  const auto type_col = ColumnOf(header, {"Type"});
  const auto ssid_col = ColumnOf(header, {"SSID"});
  const auto freq_col = ColumnOf(header, {"Frequency"});

  ScanLog log;
  RadioIndex radios(&log.aps);
  std::map<std::tuple<double, double, double>, std::size_t> scan_of;  // (t, lat, lon) -> scan
  std::set<std::pair<std::size_t, int>> seen;                         // (scan, ap)
  while (cursor.NextContent(&line)) {
    policy.Row([&] {
      const FieldContext at{label, cursor.line_number()};
      const std::vector<std::string> f = SplitCsvLine(line, label, at.line);
      if (f.size() < header.size()) {
        throw InputError(label, at.line, "",
                         "has " + std::to_string(f.size()) + " columns, the header has " +
                             std::to_string(header.size()));
      }
      if (type_col && io_detail::AsciiLower(f[*type_col]) != "wifi") {
        policy.Exclude("wigle_not_wifi.rows");
        return;
      }
      const auto bssid = Bssid::Parse(f[mac]);
      if (!bssid)
        throw InputError(label, at.line, "MAC", "= '" + f[mac] + "': must be a MAC address");
      std::optional<Band> band;
      if (freq_col && !f[*freq_col].empty()) {
        band = BandFromFrequencyMhz(io_detail::ParseFiniteDouble(at, "Frequency", f[*freq_col]));
      } else {
        band = BandFromChannel(io_detail::ParseInteger(at, "Channel", f[channel_col]));
      }
      if (!band) {
        policy.Exclude("wigle_other_band.rows");
        return;
      }
      const double t_s = ParseIsoDateTime(at, "FirstSeen", f[first_seen]);
      const double lat_deg = io_detail::ParseFiniteDouble(at, "CurrentLatitude", f[lat]);
      const double lon_deg = io_detail::ParseFiniteDouble(at, "CurrentLongitude", f[lon]);
      if (std::abs(lat_deg) > 90 || std::abs(lon_deg) > 180) {
        throw InputError(label, at.line, "CurrentLatitude",
                         "= (" + f[lat] + ", " + f[lon] + "): not a latitude/longitude");
      }
      const double rssi = io_detail::ParseRssiDbm(at, "RSSI", f[rssi_col]);
      if (!origin->has_value()) *origin = GeoOrigin{lat_deg, lon_deg};
      const auto key = std::make_tuple(t_s, lat_deg, lon_deg);
      auto it = scan_of.find(key);
      if (it == scan_of.end()) {
        Scan scan;
        scan.t_s = t_s;
        scan.pose_in_map.position_m = ProjectToLocalM(**origin, lat_deg, lon_deg);
        it = scan_of.emplace(key, log.scans.size()).first;
        log.scans.push_back(std::move(scan));
      }
      const int ap =
          radios.Get(*bssid, *band, bssid->ToString(), ssid_col ? f[*ssid_col] : std::string());
      if (log.aps[static_cast<std::size_t>(ap)].bssid[BandIndex(*band)] != *bssid) {
        throw InputError(label, at.line, "Channel",
                         "BSSID " + bssid->ToString() + " appears on both bands");
      }
      if (!seen.emplace(it->second, ap).second) {
        policy.Exclude("duplicate_reading");
        return;
      }
      log.scans[it->second].readings.push_back(Reading{ap, *band, rssi});
    });
  }
  if (log.scans.empty()) throw InputError(label, header_line, "", "no WiFi rows");
  SortScanLog(&log);
  return log;
}

// ---- Wide fingerprint CSV (UJIIndoorLoc, DSI, SODIndoorLoc) ----------------------------------

WideRssiLayout DetectWideRssiLayout(const std::vector<std::string>& header,
                                    const std::string& label, std::size_t header_line) {
  WideRssiLayout layout;
  auto all_match = [&](auto&& predicate) {
    std::vector<std::size_t> columns;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (predicate(io_detail::AsciiLower(header[i]))) columns.push_back(i);
    }
    return columns;
  };
  auto prefixed_number = [](const std::string& name, std::string_view prefix) {
    return name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
           std::all_of(name.begin() + static_cast<long>(prefix.size()), name.end(),
                       [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  };
  if (auto wap = all_match([&](const std::string& n) { return prefixed_number(n, "wap"); });
      !wap.empty()) {
    layout.name = "UJIIndoorLoc";
    layout.rssi_columns = std::move(wap);
  } else if (auto mac = all_match([&](const std::string& n) { return prefixed_number(n, "mac"); });
             !mac.empty()) {
    layout.name = "SODIndoorLoc";
    layout.rssi_columns = std::move(mac);
  } else if (auto digits =
                 all_match([&](const std::string& n) { return prefixed_number("#" + n, "#"); });
             !digits.empty()) {
    layout.name = "DSI";
    layout.rssi_columns = std::move(digits);
  } else {
    throw InputError(label, header_line, "",
                     "no radio columns: expected WAP001..., MAC1... or 0, 1, ...");
  }
  layout.x_column = RequiredColumn(header, {"LONGITUDE", "ECoord"}, label, header_line);
  layout.y_column = RequiredColumn(header, {"LATITUDE", "NCoord"}, label, header_line);
  layout.floor_column = ColumnOf(header, {"FLOOR", "FloorID"});
  layout.building_column = ColumnOf(header, {"BUILDINGID", "BuildingID"});
  layout.time_column = ColumnOf(header, {"TIMESTAMP"});
  return layout;
}

ScanLog ReadWideRssiCsv(const std::filesystem::path& path, const ImportPolicy& policy) {
  return ParseWideRssiCsv(io_detail::ReadFileText(path), path.string(), policy);
}

ScanLog ParseWideRssiCsv(std::string text, const std::string& label, const ImportPolicy& policy) {
  LineCursor cursor(std::move(text), label);
  std::string_view line;
  if (!cursor.NextContent(&line))
    throw InputError(label, 0, "", "file is empty: expected a header line");
  const std::vector<std::string> header = SplitCsvLine(line, label, cursor.line_number());
  const WideRssiLayout layout = DetectWideRssiLayout(header, label, cursor.line_number());
  ScanLog log;
  log.real_bssids = false;
  log.bands_known = false;
  for (std::size_t r = 0; r < layout.rssi_columns.size(); ++r) {
    AccessPoint ap;
    ap.name = header[layout.rssi_columns[r]];
    ap.bssid[BandIndex(Band::k2G4)] = StandInBssid(static_cast<std::uint32_t>(r));
    try {
      log.aps.Add(std::move(ap));
    } catch (const ConfigError& e) {
      throw InputError(label, cursor.line_number(), header[layout.rssi_columns[r]], e.what());
    }
  }
  std::size_t row = 0;
  while (cursor.NextContent(&line)) {
    ++row;
    policy.Row([&] {
      const FieldContext at{label, cursor.line_number()};
      const std::vector<std::string> f = io_detail::SplitCsvRow(line, at, header.size());
      Scan scan;
      scan.t_s = layout.time_column ? io_detail::ParseFiniteDouble(at, header[*layout.time_column],
                                                                   f[*layout.time_column])
                                    : static_cast<double>(row);
      scan.pose_in_map.position_m =
          Point2d(io_detail::ParseFiniteDouble(at, header[layout.x_column], f[layout.x_column]),
                  io_detail::ParseFiniteDouble(at, header[layout.y_column], f[layout.y_column]));
      for (std::size_t r = 0; r < layout.rssi_columns.size(); ++r) {
        const std::size_t column = layout.rssi_columns[r];
        const double value = io_detail::ParseFiniteDouble(at, header[column], f[column]);
        if (value == layout.not_heard_value) continue;
        scan.readings.push_back(Reading{static_cast<int>(r), Band::k2G4,
                                        io_detail::ParseRssiDbm(at, header[column], f[column])});
      }
      std::optional<double> building;
      if (layout.building_column)
        building = io_detail::ParseFiniteDouble(at, header[*layout.building_column],
                                                f[*layout.building_column]);
      const double floor = layout.floor_column
                               ? io_detail::ParseFiniteDouble(at, header[*layout.floor_column],
                                                              f[*layout.floor_column])
                               : 0.0;
      log.floor_of_scan.push_back(FloorName(building, floor));
      log.scans.push_back(std::move(scan));
    });
  }
  if (log.scans.empty()) throw InputError(label, cursor.line_number(), "", "no fingerprint rows");
  SortScanLog(&log);
  return log;
}

// ---- UJI long-term library --------------------------------------------------------------------

ScanLog ReadUjiLongTermSet(const std::filesystem::path& month_dir, const std::string& set,
                           const ImportPolicy& policy) {
  const auto file = [&](const char* kind) { return month_dir / (set + kind + ".csv"); };
  const auto rss = ContentLines(io_detail::ReadFileText(file("rss")), file("rss").string());
  const auto crd = ContentLines(io_detail::ReadFileText(file("crd")), file("crd").string());
  const auto tms = ContentLines(io_detail::ReadFileText(file("tms")), file("tms").string());
  const auto ids = ContentLines(io_detail::ReadFileText(file("ids")), file("ids").string());
  if (rss.empty()) throw InputError(file("rss").string(), 0, "", "file is empty");
  std::size_t rows = rss.size();
  for (const auto* other : {&crd, &tms, &ids}) rows = std::min(rows, other->size());
  for (const auto& [lines, kind] :
       {std::pair{&rss, "rss"}, {&crd, "crd"}, {&tms, "tms"}, {&ids, "ids"}}) {
    if (lines->size() != rows) {
      policy.Row([&, lines = lines, kind = kind] {
        throw InputError(file(kind).string(), (*lines)[rows].first, "",
                         "has " + std::to_string(lines->size()) + " rows, the set's other files " +
                             std::to_string(rows) + ": the extra rows are not used");
      });
    }
  }
  const std::size_t radios = SplitCsvLine(rss[0].second, file("rss").string(), rss[0].first).size();
  ScanLog log;
  log.real_bssids = false;
  log.bands_known = false;
  for (std::size_t r = 0; r < radios; ++r) {
    AccessPoint ap;
    char name[32];
    std::snprintf(name, sizeof(name), "WAP%03zu", r + 1);
    ap.name = name;
    ap.bssid[BandIndex(Band::k2G4)] = StandInBssid(static_cast<std::uint32_t>(r));
    log.aps.Add(std::move(ap));
  }
  const std::string rss_label = file("rss").string(), crd_label = file("crd").string(),
                    tms_label = file("tms").string(), ids_label = file("ids").string();
  for (std::size_t i = 0; i < rows; ++i) {
    policy.Row([&] {
      const FieldContext at_rss{rss_label, rss[i].first}, at_crd{crd_label, crd[i].first},
          at_tms{tms_label, tms[i].first}, at_ids{ids_label, ids[i].first};
      const auto values = SplitCsvLine(rss[i].second, rss_label, at_rss.line);
      if (values.size() != radios) {
        throw InputError(rss_label, at_rss.line, "",
                         "has " + std::to_string(values.size()) + " columns, the first row " +
                             std::to_string(radios));
      }
      const auto coords = SplitCsvLine(crd[i].second, crd_label, at_crd.line);
      if (coords.size() < 3) throw InputError(crd_label, at_crd.line, "", "expected x, y, floor");
      io_detail::ParseInteger(at_ids, "id", ids[i].second);
      Scan scan;
      scan.t_s = ParseCompactTimestamp(at_tms, "timestamp", tms[i].second);
      scan.pose_in_map.position_m = Point2d(io_detail::ParseFiniteDouble(at_crd, "x", coords[0]),
                                            io_detail::ParseFiniteDouble(at_crd, "y", coords[1]));
      const double floor = io_detail::ParseFiniteDouble(at_crd, "floor", coords[2]);
      for (std::size_t r = 0; r < radios; ++r) {
        const std::string field = "WAP" + std::to_string(r + 1);
        if (io_detail::ParseFiniteDouble(at_rss, field, values[r]) == 100.0) continue;
        scan.readings.push_back(Reading{static_cast<int>(r), Band::k2G4,
                                        io_detail::ParseRssiDbm(at_rss, field, values[r])});
      }
      log.floor_of_scan.push_back(FloorName(std::nullopt, floor));
      log.scans.push_back(std::move(scan));
    });
  }
  if (log.scans.empty()) throw InputError(rss_label, 0, "", "no readable fingerprint rows");
  SortScanLog(&log);
  return log;
}

// ---- UM DSI long-term -------------------------------------------------------------------------

ScanLog ReadUmDsiCollection(const std::filesystem::path& dir, const ImportPolicy& policy) {
  const auto path = [&](const char* name) { return dir / name; };
  const auto tms = ContentLines(io_detail::ReadFileText(path("timestamps.csv")),
                                path("timestamps.csv").string());
  const auto crd = ContentLines(io_detail::ReadFileText(path("coordinates.csv")),
                                path("coordinates.csv").string());
  const auto rss =
      ContentLines(io_detail::ReadFileText(path("rssis.csv")), path("rssis.csv").string());
  const auto chn =
      ContentLines(io_detail::ReadFileText(path("channels.csv")), path("channels.csv").string());
  std::size_t rows = std::min({tms.size(), crd.size(), rss.size(), chn.size()});
  for (const auto& [lines, name] : {std::pair{&tms, "timestamps.csv"},
                                    {&crd, "coordinates.csv"},
                                    {&rss, "rssis.csv"},
                                    {&chn, "channels.csv"}}) {
    if (lines->size() != rows) {
      policy.Row([&, lines = lines, name = name] {
        throw InputError(path(name).string(), (*lines)[rows].first, "",
                         "has " + std::to_string(lines->size()) +
                             " rows, the collection's other files " + std::to_string(rows) +
                             ": the extra rows are not used");
      });
    }
  }
  ScanLog log;
  log.real_bssids = false;
  std::map<std::pair<std::string, int>, int> radio_of;  // (id, band) -> AP
  const std::string rss_label = path("rssis.csv").string(),
                    chn_label = path("channels.csv").string();
  for (std::size_t i = 0; i < rows; ++i) {
    policy.Row([&] {
      const FieldContext at_tms{path("timestamps.csv").string(), tms[i].first},
          at_crd{path("coordinates.csv").string(), crd[i].first}, at_rss{rss_label, rss[i].first},
          at_chn{chn_label, chn[i].first};
      Scan scan;
      scan.t_s = ParseCompactTimestamp(at_tms, "timestamp", tms[i].second);
      const auto coords = SplitCsvLine(crd[i].second, at_crd.file, at_crd.line);
      if (coords.size() < 2) throw InputError(at_crd.file, at_crd.line, "", "expected x, y, z");
      scan.pose_in_map.position_m = Point2d(io_detail::ParseFiniteDouble(at_crd, "x", coords[0]),
                                            io_detail::ParseFiniteDouble(at_crd, "y", coords[1]));
      std::map<std::string, Band> band_of;
      for (const auto& [id, channel] : SplitIdList(at_chn, "channel", chn[i].second)) {
        const auto band =
            BandFromChannel(io_detail::ParseInteger(at_chn, "channel of " + id, channel));
        if (!band)
          throw InputError(chn_label, at_chn.line, "channel of " + id,
                           "= '" + channel + "': not a 2.4 or 5 GHz channel");
        band_of[id] = *band;
      }
      std::set<int> seen;
      for (const auto& [id, value] : SplitIdList(at_rss, "rssi", rss[i].second)) {
        const auto band = band_of.find(id);
        if (band == band_of.end())
          throw InputError(chn_label, at_chn.line, id,
                           "AP of rssis.csv has no channel in this row");
        const double rssi = io_detail::ParseRssiDbm(at_rss, "rssi of " + id, value);
        auto [it, added] = radio_of.emplace(std::pair{id, BandIndex(band->second)}, 0);
        if (added) {
          AccessPoint ap;
          ap.name = radio_of.count({id, 1 - BandIndex(band->second)})
                        ? id + "@" + std::string(BandName(band->second))
                        : id;
          ap.bssid[BandIndex(band->second)] = UmDsiStandIn(id, band->second);
          it->second = log.aps.Add(std::move(ap));
        }
        if (!seen.insert(it->second).second)
          throw InputError(rss_label, at_rss.line, id, "appears twice in one scan");
        scan.readings.push_back(Reading{it->second, band->second, rssi});
      }
      log.scans.push_back(std::move(scan));
    });
  }
  if (log.scans.empty()) throw InputError(rss_label, 0, "", "no readable scans");
  SortScanLog(&log);
  return log;
}

// ---- Microsoft indoor-location path files ----------------------------------------------------

ScanLog ReadMsftPathFile(const std::filesystem::path& path, const MsftPathOptions& options,
                         const ImportPolicy& policy) {
  return ParseMsftPathFile(io_detail::ReadFileText(path), path.string(), options, policy);
}

ScanLog ParseMsftPathFile(std::string text, const std::string& label,
                          const MsftPathOptions& options, const ImportPolicy& policy) {
  LineCursor cursor(std::move(text), label);
  std::string_view line;
  ScanLog log;
  RadioIndex radios(&log.aps);
  std::vector<TimedPose> waypoints;
  std::map<long long, std::size_t> scan_of;  // unix_ms -> scan
  std::set<std::pair<std::size_t, int>> seen;
  while (cursor.NextContent(&line)) {
    policy.Row([&] {
      const FieldContext at{label, cursor.line_number()};
      const auto f = SplitCsvLine(line, label, at.line, '\t');
      if (f.size() < 2)
        throw InputError(label, at.line, "", "expected tab-separated 'unix_ms TYPE_...'");
      if (f[1] == "TYPE_WAYPOINT") {
        if (f.size() < 4) throw InputError(label, at.line, "", "TYPE_WAYPOINT needs unix_ms, x, y");
        TimedPose waypoint;
        waypoint.t_s = static_cast<double>(io_detail::ParseInteger(at, "unix_ms", f[0])) / 1000.0;
        waypoint.pose.position_m = Point2d(io_detail::ParseFiniteDouble(at, "x", f[2]),
                                           io_detail::ParseFiniteDouble(at, "y", f[3]));
        waypoints.push_back(waypoint);
        return;
      }
      if (f[1] != "TYPE_WIFI") return;  // sensors, iBeacons: not auf's
      if (f.size() < 7)
        throw InputError(label, at.line, "",
                         "TYPE_WIFI needs unix_ms, ssid, bssid, rssi, frequency, last_seen");
      const long long t_ms = io_detail::ParseInteger(at, "unix_ms", f[0]);
      const auto bssid = Bssid::Parse(f[3]);
      if (!bssid)
        throw InputError(label, at.line, "bssid", "= '" + f[3] + "': must be a MAC address");
      const double rssi = io_detail::ParseRssiDbm(at, "rssi", f[4]);
      const double freq = io_detail::ParseFiniteDouble(at, "frequency", f[5]);
      const long long last_seen_ms = io_detail::ParseInteger(at, "last_seen", f[6]);
      const auto band = BandFromFrequencyMhz(freq);
      if (!band) {
        policy.Exclude("other_band.readings");
        return;
      }
      if (static_cast<double>(t_ms - last_seen_ms) > options.max_reading_age_s * 1000.0) {
        policy.Exclude("cached_reading.readings");
        return;
      }
      const int ap = radios.Get(*bssid, *band, bssid->ToString(), f[2]);
      if (log.aps[static_cast<std::size_t>(ap)].bssid[BandIndex(*band)] != *bssid) {
        throw InputError(label, at.line, "frequency",
                         "BSSID " + bssid->ToString() + " appears on both bands");
      }
      auto it = scan_of.find(t_ms);
      if (it == scan_of.end()) {
        Scan scan;
        scan.t_s = static_cast<double>(t_ms) / 1000.0;
        it = scan_of.emplace(t_ms, log.scans.size()).first;
        log.scans.push_back(std::move(scan));
      }
      if (!seen.emplace(it->second, ap).second) {
        policy.Exclude("duplicate_reading");
        return;
      }
      log.scans[it->second].readings.push_back(Reading{ap, *band, rssi});
    });
  }
  std::stable_sort(waypoints.begin(), waypoints.end(),
                   [](const TimedPose& a, const TimedPose& b) { return a.t_s < b.t_s; });
  if (waypoints.empty())
    throw InputError(label, 0, "TYPE_WAYPOINT", "no waypoints: the scans have no positions");
  SortScanLog(&log);
  JoinPoses(&log, waypoints, 0.0, policy);
  if (log.scans.empty())
    throw InputError(label, 0, "TYPE_WIFI", "no WiFi scan within the waypoints' time span");
  return log;
}

// ---- Trajectories -----------------------------------------------------------------------------

std::vector<TimedPose> ReadTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                                      const ImportPolicy& policy) {
  return ParseTrajectory(io_detail::ReadFileText(path), path.string(), format, policy);
}

std::vector<TimedPose> ParseTrajectory(std::string text, const std::string& label,
                                       TrajectoryFormat format, const ImportPolicy& policy) {
  LineCursor cursor(std::move(text), label);
  std::string_view line;
  std::vector<TimedPose> poses;
  std::array<std::size_t, 4> column{0, 1, 2, 3};  // t, x, y, yaw (CSV)
  if (format == TrajectoryFormat::kCsv) {
    if (!cursor.NextContent(&line))
      throw InputError(label, 0, "", "file is empty: expected a header t,x,y,yaw");
    const auto header = SplitCsvLine(line, label, cursor.line_number());
    column = {RequiredColumn(header, {"t", "t_s", "timestamp"}, label, cursor.line_number()),
              RequiredColumn(header, {"x", "x_m"}, label, cursor.line_number()),
              RequiredColumn(header, {"y", "y_m"}, label, cursor.line_number()),
              RequiredColumn(header, {"yaw", "yaw_rad"}, label, cursor.line_number())};
  }
  while (cursor.NextContent(&line)) {
    policy.Row([&] {
      const FieldContext at{label, cursor.line_number()};
      TimedPose pose;
      if (format == TrajectoryFormat::kTum) {
        std::vector<std::string> f;
        std::size_t begin = line.find_first_not_of(" \t");
        while (begin != std::string_view::npos) {
          const std::size_t end = line.find_first_of(" \t", begin);
          f.emplace_back(line.substr(
              begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
          begin = end == std::string_view::npos ? end : line.find_first_not_of(" \t", end);
        }
        if (f.size() != 8)
          throw InputError(
              label, at.line, "",
              "has " + std::to_string(f.size()) + " fields, TUM needs 8: t x y z qx qy qz qw");
        double v[8];
        static constexpr const char* kNames[8] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
        for (int i = 0; i < 8; ++i)
          v[i] = io_detail::ParseFiniteDouble(at, kNames[i], f[static_cast<std::size_t>(i)]);
        const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
        if (norm < 1e-9) throw InputError(label, at.line, "qw", "the quaternion is zero");
        pose.t_s = v[0];
        pose.pose.position_m = Point2d(v[1], v[2]);
        // Yaw of the rotation (z-y-x convention).
        pose.pose.yaw_rad = std::atan2(2.0 * (v[7] * v[6] + v[4] * v[5]),
                                       1.0 - 2.0 * (v[5] * v[5] + v[6] * v[6]) / (norm * norm));
      } else {
        const auto f = SplitCsvLine(line, label, at.line);
        const std::size_t needed = *std::max_element(column.begin(), column.end()) + 1;
        if (f.size() < needed)
          throw InputError(label, at.line, "",
                           "has " + std::to_string(f.size()) + " columns, expected t,x,y,yaw");
        pose.t_s = io_detail::ParseFiniteDouble(at, "t", f[column[0]]);
        pose.pose.position_m = Point2d(io_detail::ParseFiniteDouble(at, "x", f[column[1]]),
                                       io_detail::ParseFiniteDouble(at, "y", f[column[2]]));
        pose.pose.yaw_rad = io_detail::ParseFiniteDouble(at, "yaw", f[column[3]]);
      }
      poses.push_back(pose);
    });
  }
  if (poses.empty()) throw InputError(label, 0, "", "no poses");
  std::stable_sort(poses.begin(), poses.end(),
                   [](const TimedPose& a, const TimedPose& b) { return a.t_s < b.t_s; });
  return poses;
}

std::vector<TimedPose> OwnTrajectory(const std::vector<Scan>& scans) {
  std::vector<TimedPose> trajectory;
  for (const Scan& scan : scans) {
    if (trajectory.empty() || scan.t_s > trajectory.back().t_s) trajectory.push_back({scan.t_s, scan.pose_in_map});
  }
  return trajectory;
}

std::optional<Pose2d> InterpolatePose(const std::vector<TimedPose>& trajectory, double t_s) {
  if (trajectory.empty() || t_s < trajectory.front().t_s || t_s > trajectory.back().t_s)
    return std::nullopt;
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                                      [](const TimedPose& p, double t) { return p.t_s < t; });
  if (after->t_s == t_s || after == trajectory.begin()) return after->pose;
  const TimedPose& a = *(after - 1);
  const TimedPose& b = *after;
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  Pose2d pose;
  pose.position_m = a.pose.position_m + w * (b.pose.position_m - a.pose.position_m);
  const double turn = std::remainder(b.pose.yaw_rad - a.pose.yaw_rad, 2.0 * std::numbers::pi);
  pose.yaw_rad = std::remainder(a.pose.yaw_rad + w * turn, 2.0 * std::numbers::pi);
  return pose;
}

void JoinPoses(ScanLog* log, const std::vector<TimedPose>& trajectory, double latency_s,
               const ImportPolicy& policy) {
  std::vector<Scan> kept;
  std::vector<std::string> floors;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < log->scans.size(); ++i) {
    const auto pose = InterpolatePose(trajectory, log->scans[i].t_s - latency_s);
    if (!pose) {
      ++outside;
      continue;
    }
    log->scans[i].pose_in_map = *pose;
    kept.push_back(std::move(log->scans[i]));
    if (!log->floor_of_scan.empty()) floors.push_back(std::move(log->floor_of_scan[i]));
  }
  policy.Exclude("outside_trajectory.scans", outside);
  log->scans = std::move(kept);
  log->floor_of_scan = std::move(floors);
}

// ---- Combining logs ---------------------------------------------------------------------------

void AppendScanLog(ScanLog* into, ScanLog from) {
  if (into->scans.empty() && into->aps.empty()) {
    *into = std::move(from);
    return;
  }
  AUF_CHECK(into->floor_of_scan.empty() == from.floor_of_scan.empty() || into->scans.empty())
      << "appending logs with and without floors";
  RadioIndex radios(&into->aps);
  std::vector<int> remap(from.aps.size());
  for (std::size_t a = 0; a < from.aps.size(); ++a) {
    const AccessPoint& ap = from.aps[a];
    std::optional<int> found;
    for (const Band band : kBands) {
      if (const auto& b = ap.bssid[BandIndex(band)]; b && !found) found = radios.Find(*b);
    }
    if (found) {
      remap[a] = *found;
    } else {
      const Band band = ap.HasBand(Band::k2G4) ? Band::k2G4 : Band::k5G;
      std::string name = ap.name;
      for (int k = 2; into->aps.aps().end() !=
                      std::find_if(into->aps.aps().begin(), into->aps.aps().end(),
                                   [&](const AccessPoint& e) { return e.name == name; });
           ++k) {
        name = ap.name + "#" + std::to_string(k);
      }
      remap[a] = radios.Get(*ap.bssid[BandIndex(band)], band, name, ap.ssid);
    }
  }
  for (Scan& scan : from.scans) {
    for (Reading& r : scan.readings) r.ap = remap[static_cast<std::size_t>(r.ap)];
    into->scans.push_back(std::move(scan));
  }
  for (std::string& floor : from.floor_of_scan) into->floor_of_scan.push_back(std::move(floor));
  into->readings_lost += from.readings_lost;
  into->real_bssids = into->real_bssids && from.real_bssids;
  into->bands_known = into->bands_known && from.bands_known;
  SortScanLog(into);
}

void RemapToApTable(ScanLog* log, const ApTable& reference, const ImportPolicy& policy) {
  std::unordered_map<std::uint64_t, std::pair<int, Band>> index;
  for (std::size_t a = 0; a < reference.size(); ++a) {
    for (const Band band : kBands) {
      if (const auto& b = reference[a].bssid[BandIndex(band)])
        index[b->value()] = {static_cast<int>(a), band};
    }
  }
  std::size_t dropped = 0;
  for (Scan& scan : log->scans) {
    std::vector<Reading> kept;
    kept.reserve(scan.readings.size());
    for (const Reading& r : scan.readings) {
      const auto& radio = log->aps[static_cast<std::size_t>(r.ap)].bssid[BandIndex(r.band)];
      const auto it = radio ? index.find(radio->value()) : index.end();
      if (it == index.end()) {
        ++dropped;
        continue;
      }
      kept.push_back(Reading{it->second.first, it->second.second, r.rssi_dbm});
    }
    scan.readings = std::move(kept);
  }
  policy.Exclude("radio_not_in_survey.readings", dropped);
  log->aps = reference;
}

}  // namespace auf
