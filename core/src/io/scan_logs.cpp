#include "auf/core/io/scan_logs.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <ostream>
#include <set>

#include "auf/core/error.hpp"
#include "io/text_table.hpp"

namespace auf {

using io_detail::FieldContext;
using io_detail::LineCursor;
using io_detail::SplitCsvLine;

namespace {

Bssid ParseBssidField(const FieldContext& at, std::string_view field, std::string_view text) {
  const auto bssid = Bssid::Parse(text);
  if (!bssid) {
    throw InputError(at.file, at.line, std::string(field),
                     "= '" + std::string(text) + "': must be a MAC address aa:bb:cc:dd:ee:ff");
  }
  return *bssid;
}

}  // namespace

Bssid StandInBssid(std::uint32_t index) { return Bssid(0x02af00000000ull | index); }

void SortScanLog(ScanLog* log) {
  AUF_CHECK(log->floor_of_scan.empty() || log->floor_of_scan.size() == log->scans.size())
      << log->floor_of_scan.size() << " floors for " << log->scans.size() << " scans";
  if (std::is_sorted(log->scans.begin(), log->scans.end(),
                     [](const Scan& a, const Scan& b) { return a.t_s < b.t_s; })) {
    return;
  }
  std::vector<std::size_t> order(log->scans.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return log->scans[a].t_s < log->scans[b].t_s;
  });
  std::vector<Scan> scans;
  std::vector<std::string> floors;
  scans.reserve(order.size());
  for (const std::size_t i : order) {
    scans.push_back(std::move(log->scans[i]));
    if (!log->floor_of_scan.empty()) floors.push_back(std::move(log->floor_of_scan[i]));
  }
  log->scans = std::move(scans);
  log->floor_of_scan = std::move(floors);
}

// ---- Long scan-log CSV ---------------------------------------------------------------------

ScanLog ReadScanLogCsv(const std::filesystem::path& path, const ScanLogReadOptions& options) {
  return ParseScanLogCsv(io_detail::ReadFileText(path), path.string(), options);
}

ScanLog ParseScanLogCsv(std::string text, const std::string& label,
                        const ScanLogReadOptions& options) {
  LineCursor cursor(std::move(text), label);
  std::string_view line;
  const std::vector<std::string> header = cursor.NextContent(&line)
                                              ? SplitCsvLine(line, label, cursor.line_number())
                                              : std::vector<std::string>();
  if (header.empty()) throw InputError(label, 0, "", "file is empty: expected a header line");
  const std::size_t header_line = cursor.line_number();

  std::map<std::string, std::size_t> column;
  static const std::set<std::string> kKnown = {"t_s",  "x_m",      "y_m",      "yaw_rad", "bssid",
                                               "band", "freq_mhz", "rssi_dbm", "scan_id", "ssid"};
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (!kKnown.count(header[i])) {
      throw InputError(label, header_line, header[i],
                       "unknown column (known: t_s, x_m, y_m, yaw_rad, bssid, band, freq_mhz, "
                       "rssi_dbm, scan_id, ssid)");
    }
    if (!column.emplace(header[i], i).second) {
      throw InputError(label, header_line, header[i], "column appears twice");
    }
  }
  for (const char* required : {"t_s", "x_m", "y_m", "bssid", "rssi_dbm"}) {
    if (!column.count(required)) {
      throw InputError(label, header_line, required, "required column is missing");
    }
  }
  if (!column.count("band") && !column.count("freq_mhz")) {
    throw InputError(label, header_line, "band", "either 'band' or 'freq_mhz' is required");
  }
  auto index_of = [&](const char* name) -> std::optional<std::size_t> {
    const auto it = column.find(name);
    return it == column.end() ? std::nullopt : std::optional<std::size_t>(it->second);
  };
  const auto yaw_col = index_of("yaw_rad"), band_col = index_of("band"),
             freq_col = index_of("freq_mhz"), scan_col = index_of("scan_id"),
             ssid_col = index_of("ssid");

  ScanLog log;
  log.aps = options.known_aps;
  std::vector<Scan> scans;
  std::optional<long long> current_scan_id;
  std::set<long long> finished_scan_ids;
  std::set<std::pair<int, int>> seen_in_scan;

  while (cursor.NextContent(&line)) {
    options.policy.Row([&] {
      const FieldContext at{label, cursor.line_number()};
      const std::vector<std::string> fields = io_detail::SplitCsvRow(line, at, header.size());
      const double t_s = io_detail::ParseFiniteDouble(at, "t_s", fields[column["t_s"]]);
      const double x_m = io_detail::ParseFiniteDouble(at, "x_m", fields[column["x_m"]]);
      const double y_m = io_detail::ParseFiniteDouble(at, "y_m", fields[column["y_m"]]);
      const double yaw_rad =
          yaw_col ? io_detail::ParseFiniteDouble(at, "yaw_rad", fields[*yaw_col]) : 0.0;
      const Bssid bssid = ParseBssidField(at, "bssid", fields[column["bssid"]]);

      std::optional<Band> band;
      if (band_col && !fields[*band_col].empty()) {
        band = ParseBand(fields[*band_col]);
        if (!band) {
          throw InputError(label, at.line, "band",
                           "= '" + fields[*band_col] + "': must be 2.4 or 5");
        }
      }
      if (freq_col && !fields[*freq_col].empty()) {
        const double freq_mhz = io_detail::ParseFiniteDouble(at, "freq_mhz", fields[*freq_col]);
        const auto from_freq = BandFromFrequencyMhz(freq_mhz);
        if (!from_freq) {
          throw InputError(label, at.line, "freq_mhz",
                           "= '" + fields[*freq_col] +
                               "': not a 2.4 GHz (2400-2500) or 5 GHz (4900-5900) channel");
        }
        if (band && *band != *from_freq) {
          throw InputError(
              label, at.line, "freq_mhz",
              "= '" + fields[*freq_col] + "': contradicts band " + std::string(BandName(*band)));
        }
        band = from_freq;
      }
      if (!band) throw InputError(label, at.line, "band", "is empty: give band or freq_mhz");

      std::optional<double> rssi;
      if (!fields[column["rssi_dbm"]].empty()) {
        rssi = io_detail::ParseRssiDbm(at, "rssi_dbm", fields[column["rssi_dbm"]]);
      }

      // Which scan does this row belong to?
      bool new_scan = scans.empty();
      if (scan_col) {
        const long long id = io_detail::ParseInteger(at, "scan_id", fields[*scan_col]);
        if (!current_scan_id || id != *current_scan_id) {
          if (finished_scan_ids.count(id)) {
            throw InputError(label, at.line, "scan_id",
                             "= '" + fields[*scan_col] + "': rows of one scan must be consecutive");
          }
          if (current_scan_id) finished_scan_ids.insert(*current_scan_id);
          current_scan_id = id;
          new_scan = true;
        }
      } else if (!scans.empty()) {
        const Scan& last = scans.back();
        new_scan = last.t_s != t_s || last.pose_in_map.position_m.x() != x_m ||
                   last.pose_in_map.position_m.y() != y_m;
      }
      if (new_scan) {
        Scan scan;
        scan.t_s = t_s;
        scan.pose_in_map.position_m = Point2d(x_m, y_m);
        scan.pose_in_map.yaw_rad = yaw_rad;
        scans.push_back(std::move(scan));
        seen_in_scan.clear();
      } else if (scan_col && scans.back().t_s != t_s) {
        throw InputError(
            label, at.line, "t_s",
            "= '" + fields[column["t_s"]] + "': differs within scan_id " + fields[*scan_col]);
      }

      // Which AP radio?
      int ap_index = -1;
      if (const auto found = log.aps.Find(bssid)) {
        if (found->second != *band) {
          throw InputError(label, at.line, "band",
                           "BSSID " + bssid.ToString() + " is the " +
                               std::string(BandName(found->second)) + " GHz radio of AP '" +
                               log.aps[static_cast<std::size_t>(found->first)].name +
                               "', row says " + std::string(BandName(*band)) + " GHz");
        }
        ap_index = found->first;
      } else {
        AccessPoint ap;
        ap.name = bssid.ToString();
        if (ssid_col) ap.ssid = fields[*ssid_col];
        ap.bssid[BandIndex(*band)] = bssid;
        ap_index = log.aps.Add(std::move(ap));
      }
      if (!seen_in_scan.emplace(ap_index, BandIndex(*band)).second) {
        throw InputError(label, at.line, "bssid",
                         "= '" + bssid.ToString() + "': appears twice in one scan");
      }
      scans.back().readings.push_back(Reading{ap_index, *band, rssi});
      if (!rssi) ++log.readings_lost;
    });
  }
  // A row that failed after opening its scan leaves the scan empty.
  std::erase_if(scans, [](const Scan& scan) { return scan.readings.empty(); });
  if (scans.empty()) throw InputError(label, header_line, "", "header only: no readings");
  log.scans = std::move(scans);
  SortScanLog(&log);
  return log;
}

void WriteScanLogCsv(std::ostream& out, const std::vector<Scan>& scans, const ApTable& aps) {
  using io_detail::CsvField;
  using io_detail::FormatDouble;
  out << "scan_id,t_s,x_m,y_m,yaw_rad,bssid,band,rssi_dbm,ssid\n";
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const Scan& scan = scans[s];
    for (const Reading& reading : scan.readings) {
      AUF_CHECK(reading.ap >= 0 && static_cast<std::size_t>(reading.ap) < aps.size())
          << "reading of AP " << reading.ap << " with " << aps.size() << " APs";
      const AccessPoint& ap = aps[static_cast<std::size_t>(reading.ap)];
      const auto& bssid = ap.bssid[BandIndex(reading.band)];
      AUF_CHECK(bssid.has_value())
          << "AP '" << ap.name << "' has no " << BandName(reading.band) << " GHz BSSID";
      out << s << ',' << FormatDouble(scan.t_s) << ','
          << FormatDouble(scan.pose_in_map.position_m.x()) << ','
          << FormatDouble(scan.pose_in_map.position_m.y()) << ','
          << FormatDouble(scan.pose_in_map.yaw_rad) << ',' << bssid->ToString() << ','
          << BandName(reading.band) << ','
          << (reading.rssi_dbm ? FormatDouble(*reading.rssi_dbm) : std::string()) << ','
          << CsvField(ap.ssid) << '\n';
    }
  }
}

// ---- AuF wide CSV --------------------------------------------------------------------------

std::vector<Bssid> ReadAufApList(const std::filesystem::path& path) {
  const std::string label = path.string();
  LineCursor cursor(io_detail::ReadFileText(path), label);
  std::string_view line;
  std::vector<Bssid> bssids;
  while (cursor.Next(&line)) {
    std::string text(line);
    text.erase(std::remove_if(text.begin(), text.end(),
                              [](char c) { return c == '"' || c == ',' || c == ' ' || c == '\t'; }),
               text.end());
    if (text.empty()) continue;
    const FieldContext at{label, cursor.line_number()};
    bssids.push_back(ParseBssidField(at, "bssid", text));
  }
  if (bssids.empty()) throw InputError(label, 0, "", "file is empty: expected 2N BSSIDs");
  if (bssids.size() % 2 != 0) {
    throw InputError(label, cursor.line_number(), "",
                     "has " + std::to_string(bssids.size()) +
                         " BSSIDs: must be 2N (N at 2.4 GHz, then N at 5 GHz)");
  }
  return bssids;
}

ScanLog ReadAufWideCsv(const std::filesystem::path& csv_path,
                       const std::filesystem::path& ap_list_path, const ImportPolicy& policy) {
  const std::vector<Bssid> bssids = ReadAufApList(ap_list_path);
  return ParseAufWideCsv(io_detail::ReadFileText(csv_path), csv_path.string(), bssids, policy);
}

ScanLog ParseAufWideCsv(std::string text, const std::string& label,
                        const std::vector<Bssid>& bssids_in_column_order,
                        const ImportPolicy& policy) {
  AUF_CHECK(!bssids_in_column_order.empty() && bssids_in_column_order.size() % 2 == 0)
      << "need 2N BSSIDs, got " << bssids_in_column_order.size();
  const std::size_t n = bssids_in_column_order.size() / 2;
  ScanLog log;
  for (std::size_t i = 0; i < n; ++i) {
    AccessPoint ap;
    ap.name = (i < 10 ? "AP0" : "AP") + std::to_string(i);
    ap.bssid[BandIndex(Band::k2G4)] = bssids_in_column_order[i];
    ap.bssid[BandIndex(Band::k5G)] = bssids_in_column_order[n + i];
    log.aps.Add(std::move(ap));
  }
  const std::size_t expected_columns = 3 + 2 * n;
  LineCursor cursor(std::move(text), label);
  std::string_view line;
  while (cursor.NextContent(&line)) {
    policy.Row([&] {
      const FieldContext at{label, cursor.line_number()};
      const std::vector<std::string> fields = SplitCsvLine(line, label, at.line);
      if (fields.size() != expected_columns) {
        throw InputError(label, at.line, "",
                         "has " + std::to_string(fields.size()) + " columns, expected " +
                             std::to_string(expected_columns) + " (t, x, y, " + std::to_string(n) +
                             " x 2.4 GHz, " + std::to_string(n) + " x 5 GHz)");
      }
      Scan scan;
      scan.t_s = io_detail::ParseFiniteDouble(at, "t", fields[0]);
      scan.pose_in_map.position_m = Point2d(io_detail::ParseFiniteDouble(at, "x", fields[1]),
                                            io_detail::ParseFiniteDouble(at, "y", fields[2]));
      scan.readings.reserve(2 * n);
      for (std::size_t i = 0; i < n; ++i) {
        for (Band band : kBands) {
          const std::size_t col = 3 + i + (band == Band::k5G ? n : 0);
          const std::string field_name = "rssi[" + log.aps[i].name + "," +
                                         std::string(BandName(band)) + "] (column " +
                                         std::to_string(col + 1) + ")";
          const double value = io_detail::ParseFiniteDouble(at, field_name, fields[col]);
          std::optional<double> rssi;
          if (value != kLostSignalDbm) rssi = io_detail::ParseRssiDbm(at, field_name, fields[col]);
          scan.readings.push_back(Reading{static_cast<int>(i), band, rssi});
        }
      }
      std::size_t lost = 0;
      for (const Reading& r : scan.readings) lost += r.rssi_dbm ? 0 : 1;
      log.readings_lost += lost;
      log.scans.push_back(std::move(scan));
    });
  }
  if (log.scans.empty()) throw InputError(label, 0, "", "file is empty: expected scan rows");
  SortScanLog(&log);
  return log;
}

// ---- AP table CSV --------------------------------------------------------------------------

ApTable ReadApTableCsv(const std::filesystem::path& path) {
  return ParseApTableCsv(io_detail::ReadFileText(path), path.string());
}

ApTable ParseApTableCsv(std::string text, const std::string& label) {
  LineCursor cursor(std::move(text), label);
  std::string_view line;
  const std::vector<std::string> header = cursor.NextContent(&line)
                                              ? SplitCsvLine(line, label, cursor.line_number())
                                              : std::vector<std::string>();
  const std::vector<std::string> expected = {"name", "ssid", "bssid_24", "bssid_5", "x_m", "y_m"};
  if (header != expected) {
    throw InputError(label, cursor.line_number(), "",
                     "header must be exactly: name,ssid,bssid_24,bssid_5,x_m,y_m");
  }
  ApTable table;
  while (cursor.NextContent(&line)) {
    const FieldContext at{label, cursor.line_number()};
    const auto fields = io_detail::SplitCsvRow(line, at, expected.size(), "expected");
    AccessPoint ap;
    ap.name = fields[0];
    if (ap.name.empty()) throw InputError(label, at.line, "name", "must not be empty");
    ap.ssid = fields[1];
    if (!fields[2].empty()) ap.bssid[0] = ParseBssidField(at, "bssid_24", fields[2]);
    if (!fields[3].empty()) ap.bssid[1] = ParseBssidField(at, "bssid_5", fields[3]);
    if (fields[4].empty() != fields[5].empty()) {
      throw InputError(label, at.line, fields[4].empty() ? "x_m" : "y_m",
                       "is empty: give both x_m and y_m or neither");
    }
    if (!fields[4].empty()) {
      ap.position_m = Point2d(io_detail::ParseFiniteDouble(at, "x_m", fields[4]),
                              io_detail::ParseFiniteDouble(at, "y_m", fields[5]));
    }
    try {
      table.Add(std::move(ap));
    } catch (const ConfigError& e) {
      throw InputError(label, at.line, "", e.what());
    }
  }
  return table;
}

void WriteApTableCsv(std::ostream& out, const ApTable& aps) {
  using io_detail::CsvField;
  using io_detail::FormatDouble;
  out << "name,ssid,bssid_24,bssid_5,x_m,y_m\n";
  for (const AccessPoint& ap : aps.aps()) {
    out << CsvField(ap.name) << ',' << CsvField(ap.ssid) << ','
        << (ap.bssid[0] ? ap.bssid[0]->ToString() : "") << ','
        << (ap.bssid[1] ? ap.bssid[1]->ToString() : "") << ','
        << (ap.position_m ? FormatDouble(ap.position_m->x()) : "") << ','
        << (ap.position_m ? FormatDouble(ap.position_m->y()) : "") << '\n';
  }
}

}  // namespace auf
