#include "auf/core/io/peer_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/core/types/scan.hpp"
#include "io/text_table.hpp"

namespace auf {

bool PeerFloor::IsFree(const Point2d& p) const {
  if (!(p.x() >= 0 && p.x() < width_m && p.y() >= 0 && p.y() < height_m)) return false;
  for (const auto& o : obstacles) {
    if (p.x() >= o[0] && p.x() < o[2] && p.y() >= o[1] && p.y() < o[3]) return false;
  }
  return true;
}

int PeerFloor::RegionOf(const Point2d& p) const {
  const int ix = std::clamp(static_cast<int>(std::floor(p.x() / (width_m / regions_x))), 0, regions_x - 1);
  const int iy = std::clamp(static_cast<int>(std::floor(p.y() / (height_m / regions_y))), 0, regions_y - 1);
  return iy * regions_x + ix;
}

std::vector<Point2d> PeerFloor::GridPoints() const {
  std::vector<Point2d> points;
  const long nx = std::lround(width_m / grid_step_m), ny = std::lround(height_m / grid_step_m);
  for (long j = 0; j < ny; ++j) {
    for (long i = 0; i < nx; ++i) {
      const Point2d p(grid_step_m / 2 + static_cast<double>(i) * grid_step_m,
                      grid_step_m / 2 + static_cast<double>(j) * grid_step_m);
      if (IsFree(p)) points.push_back(p);
    }
  }
  return points;
}

PeerFloor ReadPeerFloor(const std::filesystem::path& path) {
  const std::string file = path.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(io_detail::ReadFileText(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, 0, "", std::string("is not valid JSON: ") + e.what());
  }
  auto number = [&](const nlohmann::json& parent, const char* key, const std::string& where) {
    if (!parent.contains(key) || !parent[key].is_number()) throw InputError(file, 0, where + key, "must be a number");
    const double v = parent[key].get<double>();
    if (!std::isfinite(v)) throw InputError(file, 0, where + key, "must be finite");
    return v;
  };
  PeerFloor floor;
  floor.width_m = number(j, "width", "");
  floor.height_m = number(j, "height", "");
  floor.grid_step_m = number(j, "grid_step", "");
  if (floor.width_m <= 0 || floor.height_m <= 0) throw InputError(file, 0, "width", "width and height must be > 0");
  if (floor.grid_step_m <= 0) throw InputError(file, 0, "grid_step", "must be > 0");
  if (!j.contains("regions") || !j["regions"].is_array() || j["regions"].size() != 2 || !j["regions"][0].is_number_integer() ||
      !j["regions"][1].is_number_integer() || j["regions"][0].get<int>() < 1 || j["regions"][1].get<int>() < 1) {
    throw InputError(file, 0, "regions", "must be [rx, ry], two integers >= 1");
  }
  floor.regions_x = j["regions"][0].get<int>();
  floor.regions_y = j["regions"][1].get<int>();
  if (j.contains("obstacles")) {
    if (!j["obstacles"].is_array()) throw InputError(file, 0, "obstacles", "must be a list of [x0, y0, x1, y1]");
    for (std::size_t k = 0; k < j["obstacles"].size(); ++k) {
      const auto& o = j["obstacles"][k];
      const std::string field = "obstacles[" + std::to_string(k) + "]";
      if (!o.is_array() || o.size() != 4) throw InputError(file, 0, field, "must be [x0, y0, x1, y1]");
      std::array<double, 4> box{};
      for (std::size_t c = 0; c < 4; ++c) {
        if (!o[c].is_number()) throw InputError(file, 0, field, "must hold four numbers");
        box[c] = o[c].get<double>();
      }
      if (!(box[2] > box[0] && box[3] > box[1])) throw InputError(file, 0, field, "needs x1 > x0 and y1 > y0");
      floor.obstacles.push_back(box);
    }
  }
  if (j.contains("aps")) {
    for (std::size_t k = 0; k < j["aps"].size(); ++k) {
      const std::string where = "aps[" + std::to_string(k) + "].";
      const auto& a = j["aps"][k];
      if (!a.contains("ap_id") || !a["ap_id"].is_number_integer()) throw InputError(file, 0, where + "ap_id", "must be an integer");
      floor.ap_positions.emplace_back(a["ap_id"].get<int>(), Point2d(number(a, "x", where), number(a, "y", where)));
    }
  }
  return floor;
}

PeerScans ReadPeerScans(const std::filesystem::path& path, bool weak_is_fill) {
  const std::string file = path.string();
  io_detail::LineCursor cursor(io_detail::ReadFileText(path), file);
  std::string_view line;
  if (!cursor.NextContent(&line)) throw InputError(file, 0, "", "is empty: expected the header scan_id,t,x,y,ap_id,rssi24,rssi5");
  const std::vector<std::string> header = io_detail::SplitCsvLine(line, file, cursor.line_number());
  const std::vector<std::string> expected{"scan_id", "t", "x", "y", "ap_id", "rssi24", "rssi5"};
  if (header != expected) {
    throw InputError(file, cursor.line_number(), "header", "must be scan_id,t,x,y,ap_id,rssi24,rssi5");
  }
  struct Row {
    int ap;
    std::optional<double> r24, r5;
  };
  struct ScanRows {
    double t, x, y;
    std::size_t line;
    std::vector<Row> rows;
  };
  std::map<long long, ScanRows> scans;
  int max_ap = -1;
  while (cursor.NextContent(&line)) {
    const std::size_t number = cursor.line_number();
    const std::vector<std::string> f = io_detail::SplitCsvLine(line, file, number);
    if (f.size() != 7) {
      throw InputError(file, number, "", "has " + std::to_string(f.size()) + " fields: expected 7");
    }
    const io_detail::FieldContext at{file, number};
    const long long id = io_detail::ParseInteger(at, "scan_id", f[0]);
    const double t = io_detail::ParseFiniteDouble(at, "t", f[1]);
    const double x = io_detail::ParseFiniteDouble(at, "x", f[2]);
    const double y = io_detail::ParseFiniteDouble(at, "y", f[3]);
    const long long ap = io_detail::ParseInteger(at, "ap_id", f[4]);
    if (id < 0) throw InputError(file, number, "scan_id", "= " + f[0] + ": must be >= 0");
    if (ap < 0 || ap > 100000) throw InputError(file, number, "ap_id", "= " + f[4] + ": must be in [0, 100000]");
    Row row{static_cast<int>(ap), std::nullopt, std::nullopt};
    if (!f[5].empty()) row.r24 = io_detail::ParseRssiDbm(at, "rssi24", f[5]);
    if (!f[6].empty()) row.r5 = io_detail::ParseRssiDbm(at, "rssi5", f[6]);
    auto [it, inserted] = scans.try_emplace(id, ScanRows{t, x, y, number, {}});
    if (!inserted && (it->second.x != x || it->second.y != y)) {
      throw InputError(file, number, "x", "scan " + f[0] + " moves between its rows (first at line " +
                                              std::to_string(it->second.line) + ")");
    }
    it->second.rows.push_back(row);
    max_ap = std::max(max_ap, row.ap);
  }
  if (scans.empty()) throw InputError(file, 0, "", "has no scans");
  PeerScans out;
  std::vector<Point2d> locations;
  for (const auto& [id, s] : scans) {
    out.scan_ids.push_back(static_cast<int>(id));
    out.t_s.push_back(s.t);
    locations.emplace_back(s.x, s.y);
  }
  const auto aps = static_cast<std::size_t>(max_ap + 1);
  out.database = FingerprintDatabase(std::move(locations), aps);
  std::size_t k = 0;
  for (const auto& [id, s] : scans) {
    std::vector<bool> seen(aps, false);
    for (const Row& row : s.rows) {
      if (seen[static_cast<std::size_t>(row.ap)]) {
        throw InputError(file, s.line, "ap_id", "scan " + std::to_string(id) + " lists AP " + std::to_string(row.ap) + " twice");
      }
      seen[static_cast<std::size_t>(row.ap)] = true;
      for (const Band band : kBands) {
        const std::optional<double>& v = band == Band::k2G4 ? row.r24 : row.r5;
        if (!v) continue;
        const bool weak = weak_is_fill && *v <= kLostSignalDbm;
        out.database.Set(k, static_cast<std::size_t>(row.ap), band, *v, weak ? Provenance::kFilledWeak : Provenance::kMeasured);
      }
    }
    if (std::count(seen.begin(), seen.end(), true) != static_cast<long>(aps)) {
      throw InputError(file, s.line, "ap_id", "scan " + std::to_string(id) + " does not list every AP 0.." + std::to_string(max_ap));
    }
    ++k;
  }
  return out;
}

ApTable PeerApTable(const PeerFloor& floor, std::size_t ap_count) {
  ApTable table;
  for (std::size_t a = 0; a < ap_count; ++a) {
    AccessPoint ap;
    ap.name = "AP" + std::to_string(a);
    ap.bssid[BandIndex(Band::k2G4)] = Bssid(0x020000000000ull | (static_cast<std::uint64_t>(a) << 8));
    ap.bssid[BandIndex(Band::k5G)] = Bssid(0x020000000000ull | (static_cast<std::uint64_t>(a) << 8) | 1);
    for (const auto& [id, position] : floor.ap_positions) {
      if (id == static_cast<int>(a)) ap.position_m = position;
    }
    table.Add(ap);
  }
  return table;
}

namespace {
std::string Fixed2(double v) {
  if (!std::isfinite(v)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}
}  // namespace

void WritePeerScans(const std::filesystem::path& path, const PeerScans& layout, const FingerprintDatabase& db) {
  AUF_CHECK(db.location_count() == layout.scan_ids.size()) << "database and layout differ";
  std::string out = "scan_id,t,x,y,ap_id,rssi24,rssi5\n";
  for (std::size_t i = 0; i < db.location_count(); ++i) {
    for (std::size_t a = 0; a < db.ap_count(); ++a) {
      out += std::to_string(layout.scan_ids[i]) + "," + io_detail::FormatDouble(layout.t_s[i]) + "," +
             io_detail::FormatDouble(db.locations_m()[i].x()) + "," + io_detail::FormatDouble(db.locations_m()[i].y()) + "," +
             std::to_string(a) + "," + Fixed2(db.rssi_dbm(i, a, Band::k2G4)) + "," + Fixed2(db.rssi_dbm(i, a, Band::k5G)) + "\n";
    }
  }
  WriteFileAtomically(path, out);
}

void WritePeerGpMap(const std::filesystem::path& path, const FingerprintMap& map) {
  std::string out = "x,y,region,ap_id,mean24,var24,mean5,var5\n";
  for (std::size_t g = 0; g < map.points_m.size(); ++g) {
    for (std::size_t a = 0; a < map.ap_count; ++a) {
      out += io_detail::FormatDouble(map.points_m[g].x()) + "," + io_detail::FormatDouble(map.points_m[g].y()) + "," +
             std::to_string(map.region[g]) + "," + std::to_string(a) + "," + Fixed2(map.mean(g, a, Band::k2G4)) + "," +
             Fixed2(map.variance(g, a, Band::k2G4)) + "," + Fixed2(map.mean(g, a, Band::k5G)) + "," +
             Fixed2(map.variance(g, a, Band::k5G)) + "\n";
    }
  }
  WriteFileAtomically(path, out);
}

}  // namespace auf

namespace auf {

namespace {
// Rows of a CSV file with the given header, each checked for its field count.
template <typename Fn>
void ForEachRow(const std::filesystem::path& path, const std::vector<std::string>& header, Fn&& fn) {
  const std::string file = path.string();
  io_detail::LineCursor cursor(io_detail::ReadFileText(path), file);
  std::string_view line;
  if (!cursor.NextContent(&line) || io_detail::SplitCsvLine(line, file, cursor.line_number()) != header) {
    std::string expected;
    for (const std::string& h : header) expected += (expected.empty() ? "" : ",") + h;
    throw InputError(file, cursor.line_number(), "header", "must be " + expected);
  }
  while (cursor.NextContent(&line)) {
    const std::vector<std::string> f = io_detail::SplitCsvLine(line, file, cursor.line_number());
    if (f.size() != header.size()) {
      throw InputError(file, cursor.line_number(), "", "has " + std::to_string(f.size()) + " fields: expected " +
                                                          std::to_string(header.size()));
    }
    fn(io_detail::FieldContext{file, cursor.line_number()}, f);
  }
}
}  // namespace

PeerTruth ReadPeerTruth(const std::filesystem::path& truth_csv, const std::filesystem::path& truth_grid_csv) {
  PeerTruth truth;
  ForEachRow(truth_csv,
             {"set", "scan_id", "ap_id", "x", "y", "clean24", "clean5", "meas24", "meas5", "lost24", "lost5", "outlier24",
              "outlier5"},
             [&](const io_detail::FieldContext& at, const std::vector<std::string>& f) {
               if (f[0] != "survey") return;
               PeerTruthCell cell;
               cell.clean_dbm[0] = io_detail::ParseFiniteDouble(at, "clean24", f[5]);
               cell.clean_dbm[1] = io_detail::ParseFiniteDouble(at, "clean5", f[6]);
               cell.lost[0] = static_cast<int>(io_detail::ParseInteger(at, "lost24", f[9]));
               cell.lost[1] = static_cast<int>(io_detail::ParseInteger(at, "lost5", f[10]));
               cell.outlier_db[0] = io_detail::ParseFiniteDouble(at, "outlier24", f[11]);
               cell.outlier_db[1] = io_detail::ParseFiniteDouble(at, "outlier5", f[12]);
               truth.survey[{static_cast<int>(io_detail::ParseInteger(at, "scan_id", f[1])),
                             static_cast<int>(io_detail::ParseInteger(at, "ap_id", f[2]))}] = cell;
             });
  ForEachRow(truth_grid_csv, {"x", "y", "region", "ap_id", "clean24", "clean5"},
             [&](const io_detail::FieldContext& at, const std::vector<std::string>& f) {
               PeerGridTruth g;
               g.point_m = Point2d(io_detail::ParseFiniteDouble(at, "x", f[0]), io_detail::ParseFiniteDouble(at, "y", f[1]));
               g.ap = static_cast<int>(io_detail::ParseInteger(at, "ap_id", f[3]));
               g.clean_dbm[0] = io_detail::ParseFiniteDouble(at, "clean24", f[4]);
               g.clean_dbm[1] = io_detail::ParseFiniteDouble(at, "clean5", f[5]);
               truth.grid.push_back(g);
             });
  return truth;
}

}  // namespace auf
