#include "auf/core/store/run_store.hpp"

#include <openssl/evp.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/version.hpp"
#include "io/text_table.hpp"

namespace auf {

namespace fs = std::filesystem;

namespace {

// Schema version 1. Bands are stored as text ('2.4', '5'); a lost reading has rssi_dbm NULL;
// database values carry their provenance name (ProvenanceName).
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE scenario(id INTEGER PRIMARY KEY CHECK (id = 1), name TEXT NOT NULL,
                      seed INTEGER NOT NULL, yaml TEXT NOT NULL);
CREATE TABLE floors(id INTEGER PRIMARY KEY, name TEXT UNIQUE NOT NULL, width_cells INTEGER,
                    height_cells INTEGER, resolution_m REAL, origin_x_m REAL, origin_y_m REAL,
                    origin_yaw_rad REAL, cells BLOB);
CREATE TABLE access_points(floor_id INTEGER NOT NULL REFERENCES floors(id), idx INTEGER NOT NULL,
                           name TEXT NOT NULL, ssid TEXT NOT NULL, bssid_24 TEXT, bssid_5 TEXT,
                           x_m REAL, y_m REAL, height_m REAL, PRIMARY KEY(floor_id, idx));
CREATE TABLE surveys(id INTEGER PRIMARY KEY, floor TEXT NOT NULL, day INTEGER NOT NULL,
                     method TEXT NOT NULL, duration_s REAL NOT NULL, energy_robot_wh REAL,
                     energy_laser_wh REAL, energy_laptop_wh REAL);
CREATE TABLE trajectory(survey_id INTEGER NOT NULL REFERENCES surveys(id), seq INTEGER NOT NULL,
                        t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL,
                        yaw_rad REAL NOT NULL, PRIMARY KEY(survey_id, seq));
CREATE TABLE scans(id INTEGER PRIMARY KEY, survey_id INTEGER NOT NULL REFERENCES surveys(id),
                   seq INTEGER NOT NULL, t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL,
                   yaw_rad REAL NOT NULL);
CREATE TABLE readings(scan_id INTEGER NOT NULL REFERENCES scans(id), ap_idx INTEGER NOT NULL,
                      band TEXT NOT NULL CHECK (band IN ('2.4', '5')), rssi_dbm REAL,
                      UNIQUE(scan_id, ap_idx, band));
CREATE TABLE databases(id INTEGER PRIMARY KEY, floor TEXT NOT NULL, name TEXT NOT NULL,
                       ap_count INTEGER NOT NULL, UNIQUE(floor, name));
CREATE TABLE db_locations(database_id INTEGER NOT NULL REFERENCES databases(id),
                          idx INTEGER NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL,
                          PRIMARY KEY(database_id, idx));
CREATE TABLE db_values(database_id INTEGER NOT NULL REFERENCES databases(id),
                       location_idx INTEGER NOT NULL, ap_idx INTEGER NOT NULL,
                       band TEXT NOT NULL, rssi_dbm REAL, provenance TEXT NOT NULL,
                       PRIMARY KEY(database_id, location_idx, ap_idx, band)) WITHOUT ROWID;
CREATE TABLE localization_errors(id INTEGER PRIMARY KEY, floor TEXT NOT NULL, database TEXT NOT NULL,
                                 algorithm TEXT NOT NULL, error_m REAL NOT NULL CHECK (error_m >= 0));
CREATE TABLE fingerprint_maps(id INTEGER PRIMARY KEY, floor TEXT NOT NULL, name TEXT NOT NULL,
                              ap_count INTEGER NOT NULL, UNIQUE(floor, name));
CREATE TABLE map_points(map_id INTEGER NOT NULL REFERENCES fingerprint_maps(id), idx INTEGER NOT NULL,
                        x_m REAL NOT NULL, y_m REAL NOT NULL, region INTEGER NOT NULL,
                        PRIMARY KEY(map_id, idx));
CREATE TABLE map_values(map_id INTEGER NOT NULL REFERENCES fingerprint_maps(id), point_idx INTEGER NOT NULL,
                        ap_idx INTEGER NOT NULL, band TEXT NOT NULL, mean_dbm REAL NOT NULL,
                        variance_db2 REAL NOT NULL,
                        PRIMARY KEY(map_id, point_idx, ap_idx, band)) WITHOUT ROWID;
CREATE TABLE metrics(key TEXT PRIMARY KEY, value REAL NOT NULL);
CREATE TABLE timings(stage TEXT PRIMARY KEY, seconds REAL NOT NULL);
)sql";

constexpr const char* kTables[] = {"scenario", "floors",       "access_points", "surveys",
                                   "trajectory", "scans",      "readings",      "databases",
                                   "db_locations", "db_values", "localization_errors", "metrics", "timings"};
// Tables added by schema version 2 (absent from version-1 runs, which read as having no maps).
constexpr const char* kTablesSince2[] = {"fingerprint_maps", "map_points", "map_values"};

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& label) : db_(db), label_(label) {
    if (sqlite3_prepare_v2(db, sql, -1, &statement_, nullptr) != SQLITE_OK) {
      throw IoError(label_ + ": SQL prepare failed: " + sqlite3_errmsg(db) + " in: " + sql);
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int index, std::int64_t value) {
    Check(sqlite3_bind_int64(statement_, index, value));
    return *this;
  }
  Statement& Bind(int index, int value) { return Bind(index, static_cast<std::int64_t>(value)); }
  Statement& Bind(int index, std::size_t value) {
    return Bind(index, static_cast<std::int64_t>(value));
  }
  Statement& Bind(int index, double value) {
    Check(sqlite3_bind_double(statement_, index, value));
    return *this;
  }
  Statement& Bind(int index, std::string_view value) {
    Check(sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  Statement& Bind(int index, const std::optional<double>& value) {
    if (value) return Bind(index, *value);
    Check(sqlite3_bind_null(statement_, index));
    return *this;
  }
  Statement& BindBlob(int index, const void* data, std::size_t size) {
    Check(sqlite3_bind_blob64(statement_, index, data, size, SQLITE_TRANSIENT));
    return *this;
  }
  Statement& BindNull(int index) {
    Check(sqlite3_bind_null(statement_, index));
    return *this;
  }
  /// Runs a statement that returns no rows, then resets it for reuse.
  void Run() {
    const int rc = sqlite3_step(statement_);
    if (rc != SQLITE_DONE) {
      throw IoError(label_ + ": SQL step failed: " + sqlite3_errmsg(db_));
    }
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  /// Makes a query reusable with new bindings.
  void Reset() {
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  /// Advances to the next row; false at the end.
  bool Step() {
    const int rc = sqlite3_step(statement_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw IoError(label_ + ": SQL query failed: " + sqlite3_errmsg(db_));
  }
  std::int64_t Int(int col) const { return sqlite3_column_int64(statement_, col); }
  double Real(int col) const { return sqlite3_column_double(statement_, col); }
  bool IsNull(int col) const { return sqlite3_column_type(statement_, col) == SQLITE_NULL; }
  std::optional<double> OptionalReal(int col) const {
    return IsNull(col) ? std::nullopt : std::optional<double>(Real(col));
  }
  std::string Text(int col) const {
    const unsigned char* text = sqlite3_column_text(statement_, col);
    return text ? reinterpret_cast<const char*>(text) : "";
  }
  const void* Blob(int col) const { return sqlite3_column_blob(statement_, col); }
  std::size_t BlobSize(int col) const {
    return static_cast<std::size_t>(sqlite3_column_bytes(statement_, col));
  }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) throw IoError(label_ + ": SQL bind failed: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
  const std::string& label_;
};

Band BandFromText(const std::string& text, const std::string& label) {
  const auto band = ParseBand(text);
  if (!band) throw InputError(label, 0, "band", "= '" + text + "': must be 2.4 or 5");
  return *band;
}

}  // namespace

// ---- RunDatabase ----------------------------------------------------------------------------

RunDatabase::RunDatabase(const fs::path& path, bool create) : label_(path.string()) {
  if (!create && !fs::exists(path)) throw IoError(label_ + ": file not found");
  const int flags = create ? (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(label_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string reason = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw IoError(label_ + ": cannot open SQLite database: " + reason);
  }
  try {
    Initialize(create);
  } catch (...) {
    // The destructor does not run for a throwing constructor.
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

void RunDatabase::Initialize(bool create) {
  if (create) {
    Execute("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;");
    Execute(kSchemaSql);
    Statement insert(db_, "INSERT INTO meta(key, value) VALUES (?, ?)", label_);
    insert.Bind(1, std::string_view("schema_version"))
        .Bind(2, std::string_view(std::to_string(kRunSchemaVersion)))
        .Run();
    insert.Bind(1, std::string_view("program_version")).Bind(2, std::string_view(kGitDescribe)).Run();
  } else {
    const int version = schema_version();
    if (version < 1 || version > kRunSchemaVersion) {
      throw InputError(label_, 0, "schema_version",
                       "= " + std::to_string(version) + ": this auf reads versions 1.." +
                           std::to_string(kRunSchemaVersion));
    }
  }
}

RunDatabase::~RunDatabase() { sqlite3_close(db_); }

void RunDatabase::Execute(const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string reason = error ? error : "unknown error";
    sqlite3_free(error);
    throw IoError(label_ + ": SQL failed: " + reason);
  }
}

void RunDatabase::Begin() { Execute("BEGIN"); }
void RunDatabase::Commit() { Execute("COMMIT"); }

int RunDatabase::schema_version() const {
  sqlite3_stmt* probe = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &probe,
                         nullptr) != SQLITE_OK) {
    sqlite3_finalize(probe);
    throw InputError(label_, 0, "", "not an auf run database (no meta table)");
  }
  int version = 0;
  if (sqlite3_step(probe) == SQLITE_ROW) {
    version = std::atoi(reinterpret_cast<const char*>(sqlite3_column_text(probe, 0)));
  }
  sqlite3_finalize(probe);
  return version;
}

void RunDatabase::WriteScenario(const std::string& name, std::uint64_t seed,
                                const std::string& yaml) {
  Statement(db_, "INSERT INTO scenario(id, name, seed, yaml) VALUES (1, ?, ?, ?)", label_)
      .Bind(1, std::string_view(name))
      .Bind(2, static_cast<std::int64_t>(seed))
      .Bind(3, std::string_view(yaml))
      .Run();
}

void RunDatabase::WriteFloor(const StoredFloor& floor) {
  Statement insert(db_,
                   "INSERT INTO floors(name, width_cells, height_cells, resolution_m, origin_x_m, "
                   "origin_y_m, origin_yaw_rad, cells) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                   label_);
  insert.Bind(1, std::string_view(floor.name));
  if (floor.map.empty()) {
    for (int i = 2; i <= 8; ++i) insert.BindNull(i);
  } else {
    insert.Bind(2, floor.map.width_cells())
        .Bind(3, floor.map.height_cells())
        .Bind(4, floor.map.resolution_m())
        .Bind(5, floor.map.origin().position_m.x())
        .Bind(6, floor.map.origin().position_m.y())
        .Bind(7, floor.map.origin().yaw_rad)
        .BindBlob(8, floor.map.cells().data(), floor.map.cells().size());
  }
  insert.Run();
  const std::int64_t floor_id = sqlite3_last_insert_rowid(db_);
  Statement ap(db_,
               "INSERT INTO access_points(floor_id, idx, name, ssid, bssid_24, bssid_5, x_m, y_m, "
               "height_m) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
               label_);
  for (std::size_t i = 0; i < floor.aps.size(); ++i) {
    const AccessPoint& a = floor.aps[i];
    ap.Bind(1, floor_id).Bind(2, i).Bind(3, std::string_view(a.name)).Bind(4, std::string_view(a.ssid));
    for (int b = 0; b < kBandCount; ++b) {
      if (a.bssid[b]) {
        ap.Bind(5 + b, std::string_view(a.bssid[b]->ToString()));
      } else {
        ap.BindNull(5 + b);
      }
    }
    ap.Bind(7, a.position_m ? std::optional<double>(a.position_m->x()) : std::nullopt)
        .Bind(8, a.position_m ? std::optional<double>(a.position_m->y()) : std::nullopt)
        .Bind(9, a.height_m)
        .Run();
  }
}

std::int64_t RunDatabase::WriteSurvey(const Survey& survey) {
  Statement insert(db_,
                   "INSERT INTO surveys(floor, day, method, duration_s, energy_robot_wh, "
                   "energy_laser_wh, energy_laptop_wh) VALUES (?, ?, ?, ?, ?, ?, ?)",
                   label_);
  insert.Bind(1, std::string_view(survey.floor))
      .Bind(2, survey.day)
      .Bind(3, SurveyMethodName(survey.method))
      .Bind(4, survey.duration_s);
  if (survey.energy) {
    insert.Bind(5, survey.energy->robot_wh).Bind(6, survey.energy->laser_wh).Bind(7, survey.energy->laptop_wh);
  } else {
    insert.BindNull(5).BindNull(6).BindNull(7);
  }
  insert.Run();
  const std::int64_t survey_id = sqlite3_last_insert_rowid(db_);
  Statement pose(db_,
                 "INSERT INTO trajectory(survey_id, seq, t_s, x_m, y_m, yaw_rad) "
                 "VALUES (?, ?, ?, ?, ?, ?)",
                 label_);
  for (std::size_t i = 0; i < survey.trajectory.size(); ++i) {
    const TimedPose& p = survey.trajectory[i];
    pose.Bind(1, survey_id).Bind(2, i).Bind(3, p.t_s).Bind(4, p.pose.position_m.x())
        .Bind(5, p.pose.position_m.y()).Bind(6, p.pose.yaw_rad).Run();
  }
  Statement scan_insert(db_,
                        "INSERT INTO scans(survey_id, seq, t_s, x_m, y_m, yaw_rad) "
                        "VALUES (?, ?, ?, ?, ?, ?)",
                        label_);
  Statement reading_insert(
      db_, "INSERT INTO readings(scan_id, ap_idx, band, rssi_dbm) VALUES (?, ?, ?, ?)", label_);
  for (std::size_t i = 0; i < survey.scans.size(); ++i) {
    const Scan& scan = survey.scans[i];
    scan_insert.Bind(1, survey_id).Bind(2, i).Bind(3, scan.t_s)
        .Bind(4, scan.pose_in_map.position_m.x()).Bind(5, scan.pose_in_map.position_m.y())
        .Bind(6, scan.pose_in_map.yaw_rad).Run();
    const std::int64_t scan_id = sqlite3_last_insert_rowid(db_);
    for (const Reading& r : scan.readings) {
      reading_insert.Bind(1, scan_id).Bind(2, r.ap).Bind(3, BandName(r.band)).Bind(4, r.rssi_dbm).Run();
    }
  }
  return survey_id;
}

void RunDatabase::WriteDatabase(const StoredDatabase& stored) {
  const FingerprintDatabase& db = stored.database;
  Statement(db_, "INSERT INTO databases(floor, name, ap_count) VALUES (?, ?, ?)", label_)
      .Bind(1, std::string_view(stored.floor))
      .Bind(2, std::string_view(stored.name))
      .Bind(3, db.ap_count())
      .Run();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  Statement location(db_, "INSERT INTO db_locations(database_id, idx, x_m, y_m) VALUES (?, ?, ?, ?)",
                     label_);
  Statement value(db_,
                  "INSERT INTO db_values(database_id, location_idx, ap_idx, band, rssi_dbm, "
                  "provenance) VALUES (?, ?, ?, ?, ?, ?)",
                  label_);
  for (std::size_t l = 0; l < db.location_count(); ++l) {
    location.Bind(1, id).Bind(2, l).Bind(3, db.locations_m()[l].x()).Bind(4, db.locations_m()[l].y()).Run();
    for (std::size_t a = 0; a < db.ap_count(); ++a) {
      for (Band band : kBands) {
        const double rssi = db.rssi_dbm(l, a, band);
        value.Bind(1, id).Bind(2, l).Bind(3, a).Bind(4, BandName(band))
            .Bind(5, std::isnan(rssi) ? std::nullopt : std::optional<double>(rssi))
            .Bind(6, ProvenanceName(db.provenance(l, a, band)))
            .Run();
      }
    }
  }
}

void RunDatabase::WriteFingerprintMap(const StoredFingerprintMap& stored) {
  const FingerprintMap& map = stored.map;
  AUF_CHECK(map.region.size() == map.points_m.size()) << map.region.size() << " regions for " << map.points_m.size() << " points";
  Statement(db_, "INSERT INTO fingerprint_maps(floor, name, ap_count) VALUES (?, ?, ?)", label_)
      .Bind(1, std::string_view(stored.floor))
      .Bind(2, std::string_view(stored.name))
      .Bind(3, map.ap_count)
      .Run();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  Statement point(db_, "INSERT INTO map_points(map_id, idx, x_m, y_m, region) VALUES (?, ?, ?, ?, ?)", label_);
  Statement value(db_,
                  "INSERT INTO map_values(map_id, point_idx, ap_idx, band, mean_dbm, variance_db2) "
                  "VALUES (?, ?, ?, ?, ?, ?)",
                  label_);
  for (std::size_t p = 0; p < map.points_m.size(); ++p) {
    point.Bind(1, id).Bind(2, p).Bind(3, map.points_m[p].x()).Bind(4, map.points_m[p].y()).Bind(5, map.region[p]).Run();
    for (std::size_t a = 0; a < map.ap_count; ++a) {
      for (Band band : kBands) {
        const double mean = map.mean(p, a, band);
        if (std::isnan(mean)) continue;  // no radio in this band
        value.Bind(1, id).Bind(2, p).Bind(3, a).Bind(4, BandName(band)).Bind(5, mean)
            .Bind(6, map.variance(p, a, band)).Run();
      }
    }
  }
}

std::vector<StoredFingerprintMap> RunDatabase::ReadFingerprintMaps() const {
  std::vector<StoredFingerprintMap> result;
  if (schema_version() < 2) return result;
  Statement query(db_, "SELECT id, floor, name, ap_count FROM fingerprint_maps ORDER BY id", label_);
  Statement points(db_, "SELECT x_m, y_m, region FROM map_points WHERE map_id = ? ORDER BY idx", label_);
  Statement values(db_, "SELECT point_idx, ap_idx, band, mean_dbm, variance_db2 FROM map_values WHERE map_id = ?", label_);
  while (query.Step()) {
    const std::int64_t id = query.Int(0);
    std::vector<Point2d> xy;
    std::vector<int> regions;
    points.Bind(1, id);
    while (points.Step()) {
      xy.emplace_back(points.Real(0), points.Real(1));
      regions.push_back(static_cast<int>(points.Int(2)));
    }
    points.Reset();
    StoredFingerprintMap stored{query.Text(1), query.Text(2),
                                FingerprintMap(std::move(xy), std::move(regions), static_cast<std::size_t>(query.Int(3)))};
    FingerprintMap& map = stored.map;
    values.Bind(1, id);
    while (values.Step()) {
      const auto p = static_cast<std::size_t>(values.Int(0));
      const auto a = static_cast<std::size_t>(values.Int(1));
      if (p >= map.points_m.size() || a >= map.ap_count) throw InputError(label_, 0, "map_values", "index out of range");
      const std::size_t at = map.Offset(p, a, BandFromText(values.Text(2), label_));
      map.mean_dbm[at] = values.Real(3);
      map.variance_db2[at] = values.Real(4);
    }
    values.Reset();
    result.push_back(std::move(stored));
  }
  return result;
}

void RunDatabase::WriteMetrics(const Metrics& metrics) {
  Statement insert(db_, "INSERT OR REPLACE INTO metrics(key, value) VALUES (?, ?)", label_);
  for (const auto& [key, v] : metrics.values()) insert.Bind(1, std::string_view(key)).Bind(2, v).Run();
}

void RunDatabase::WriteErrorSamples(const ErrorSamples& samples) {
  Statement insert(db_, "INSERT INTO localization_errors(floor, database, algorithm, error_m) VALUES (?, ?, ?, ?)", label_);
  for (double e : samples.errors_m) {
    AUF_CHECK(std::isfinite(e) && e >= 0.0) << "localization error " << e;
    insert.Bind(1, std::string_view(samples.floor)).Bind(2, std::string_view(samples.database))
        .Bind(3, std::string_view(samples.algorithm)).Bind(4, e).Run();
  }
}

std::vector<ErrorSamples> RunDatabase::ReadErrorSamples() const {
  std::vector<ErrorSamples> groups;
  Statement query(db_, "SELECT floor, database, algorithm, error_m FROM localization_errors ORDER BY id", label_);
  while (query.Step()) {
    const std::string floor = query.Text(0), database = query.Text(1), algorithm = query.Text(2);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const ErrorSamples& g) {
      return g.floor == floor && g.database == database && g.algorithm == algorithm;
    });
    if (it == groups.end()) {
      groups.push_back({floor, database, algorithm, {}});
      it = groups.end() - 1;
    }
    it->errors_m.push_back(query.Real(3));
  }
  return groups;
}

void RunDatabase::WriteTiming(const std::string& stage, double seconds) {
  Statement(db_, "INSERT OR REPLACE INTO timings(stage, seconds) VALUES (?, ?)", label_)
      .Bind(1, std::string_view(stage))
      .Bind(2, seconds)
      .Run();
}

std::vector<StoredFloor> RunDatabase::ReadFloors() const {
  std::vector<StoredFloor> floors;
  Statement query(db_,
                  "SELECT id, name, width_cells, height_cells, resolution_m, origin_x_m, "
                  "origin_y_m, origin_yaw_rad, cells FROM floors ORDER BY id",
                  label_);
  std::vector<std::int64_t> ids;
  while (query.Step()) {
    StoredFloor floor;
    ids.push_back(query.Int(0));
    floor.name = query.Text(1);
    if (!query.IsNull(2)) {
      Pose2d origin;
      origin.position_m = Point2d(query.Real(5), query.Real(6));
      origin.yaw_rad = query.Real(7);
      floor.map = OccupancyGrid(static_cast<int>(query.Int(2)), static_cast<int>(query.Int(3)),
                                query.Real(4), origin);
      if (query.BlobSize(8) != floor.map.cells().size()) {
        throw InputError(label_, 0, "floors.cells",
                         "of floor '" + floor.name + "' has the wrong size");
      }
      std::memcpy(floor.map.cells().data(), query.Blob(8), query.BlobSize(8));
    }
    floors.push_back(std::move(floor));
  }
  Statement ap_query(db_,
                     "SELECT name, ssid, bssid_24, bssid_5, x_m, y_m, height_m FROM access_points "
                     "WHERE floor_id = ? ORDER BY idx",
                     label_);
  for (std::size_t f = 0; f < floors.size(); ++f) {
    ap_query.Bind(1, ids[f]);
    while (ap_query.Step()) {
      AccessPoint ap;
      ap.name = ap_query.Text(0);
      ap.ssid = ap_query.Text(1);
      for (int b = 0; b < kBandCount; ++b) {
        if (!ap_query.IsNull(2 + b)) {
          const auto bssid = Bssid::Parse(ap_query.Text(2 + b));
          if (!bssid) throw InputError(label_, 0, "access_points.bssid", "malformed BSSID");
          ap.bssid[b] = bssid;
        }
      }
      if (!ap_query.IsNull(4)) ap.position_m = Point2d(ap_query.Real(4), ap_query.Real(5));
      ap.height_m = ap_query.OptionalReal(6);
      floors[f].aps.Add(std::move(ap));
    }
    ap_query.Reset();
  }
  return floors;
}

std::vector<Survey> RunDatabase::ReadSurveys() const {
  std::vector<Survey> surveys;
  std::vector<std::int64_t> ids;
  Statement query(db_,
                  "SELECT id, floor, day, method, duration_s, energy_robot_wh, energy_laser_wh, "
                  "energy_laptop_wh FROM surveys ORDER BY id",
                  label_);
  while (query.Step()) {
    Survey survey;
    ids.push_back(query.Int(0));
    survey.floor = query.Text(1);
    survey.day = static_cast<int>(query.Int(2));
    const auto method = ParseSurveyMethod(query.Text(3));
    if (!method) throw InputError(label_, 0, "surveys.method", "= '" + query.Text(3) + "': unknown");
    survey.method = *method;
    survey.duration_s = query.Real(4);
    if (!query.IsNull(5)) {
      survey.energy = EnergyBreakdown{query.Real(5), query.Real(6), query.Real(7)};
    }
    surveys.push_back(std::move(survey));
  }
  Statement poses(db_, "SELECT survey_id, t_s, x_m, y_m, yaw_rad FROM trajectory ORDER BY survey_id, seq",
                  label_);
  Statement scans(db_, "SELECT id, survey_id, t_s, x_m, y_m, yaw_rad FROM scans ORDER BY id", label_);
  Statement readings(db_,
                     "SELECT scan_id, ap_idx, band, rssi_dbm FROM readings ORDER BY scan_id, rowid",
                     label_);
  auto survey_index = [&](std::int64_t id) -> Survey& {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] == id) return surveys[i];
    }
    throw InputError(label_, 0, "survey_id", "= " + std::to_string(id) + ": no such survey");
  };
  while (poses.Step()) {
    survey_index(poses.Int(0)).trajectory.push_back(
        TimedPose{poses.Real(1), Pose2d{Point2d(poses.Real(2), poses.Real(3)), poses.Real(4)}});
  }
  // scan id -> (survey, position in its scans)
  std::map<std::int64_t, std::pair<Survey*, std::size_t>> scan_by_id;
  while (scans.Step()) {
    Survey& survey = survey_index(scans.Int(1));
    Scan scan;
    scan.t_s = scans.Real(2);
    scan.pose_in_map = Pose2d{Point2d(scans.Real(3), scans.Real(4)), scans.Real(5)};
    scan_by_id[scans.Int(0)] = {&survey, survey.scans.size()};
    survey.scans.push_back(std::move(scan));
  }
  while (readings.Step()) {
    const auto it = scan_by_id.find(readings.Int(0));
    if (it == scan_by_id.end()) throw InputError(label_, 0, "readings.scan_id", "dangling scan id");
    auto& [survey, position] = it->second;
    survey->scans[position].readings.push_back(Reading{static_cast<int>(readings.Int(1)),
                                           BandFromText(readings.Text(2), label_),
                                           readings.OptionalReal(3)});
  }
  return surveys;
}

std::vector<StoredDatabase> RunDatabase::ReadDatabases() const {
  std::vector<StoredDatabase> result;
  Statement query(db_, "SELECT id, floor, name, ap_count FROM databases ORDER BY id", label_);
  Statement locations(db_, "SELECT x_m, y_m FROM db_locations WHERE database_id = ? ORDER BY idx",
                      label_);
  Statement values(db_,
                   "SELECT location_idx, ap_idx, band, rssi_dbm, provenance FROM db_values "
                   "WHERE database_id = ?",
                   label_);
  while (query.Step()) {
    const std::int64_t id = query.Int(0);
    std::vector<Point2d> points;
    locations.Bind(1, id);
    while (locations.Step()) points.emplace_back(locations.Real(0), locations.Real(1));
    locations.Reset();
    const auto ap_count = static_cast<std::size_t>(query.Int(3));
    StoredDatabase stored{query.Text(1), query.Text(2), FingerprintDatabase(points, ap_count)};
    values.Bind(1, id);
    while (values.Step()) {
      const auto provenance = ParseProvenance(values.Text(4));
      if (!provenance) throw InputError(label_, 0, "db_values.provenance", "= '" + values.Text(4) + "': unknown");
      const auto l = static_cast<std::size_t>(values.Int(0));
      const auto a = static_cast<std::size_t>(values.Int(1));
      if (l >= points.size() || a >= ap_count) throw InputError(label_, 0, "db_values", "index out of range");
      stored.database.Set(l, a, BandFromText(values.Text(2), label_),
                          values.IsNull(3) ? std::nan("") : values.Real(3), *provenance);
    }
    values.Reset();
    result.push_back(std::move(stored));
  }
  return result;
}

Metrics RunDatabase::ReadMetrics() const {
  Metrics metrics;
  Statement query(db_, "SELECT key, value FROM metrics ORDER BY key", label_);
  while (query.Step()) metrics.Set(query.Text(0), query.Real(1));
  return metrics;
}

std::map<std::string, std::int64_t> RunDatabase::TableCounts() const {
  std::map<std::string, std::int64_t> counts;
  for (const char* table : kTables) {
    Statement query(db_, (std::string("SELECT COUNT(*) FROM ") + table).c_str(), label_);
    counts[table] = query.Step() ? query.Int(0) : 0;
  }
  if (schema_version() >= 2) {
    for (const char* table : kTablesSince2) {
      Statement query(db_, (std::string("SELECT COUNT(*) FROM ") + table).c_str(), label_);
      counts[table] = query.Step() ? query.Int(0) : 0;
    }
  }
  return counts;
}

// ---- RunWriter ----------------------------------------------------------------------------

RunWriter::RunWriter(const fs::path& final_dir)
    : staging_(final_dir),
      database_(std::make_unique<RunDatabase>(staging_.path() / "run.sqlite", true)) {
  database_->Begin();
}

RunWriter::~RunWriter() = default;

void RunWriter::RecordTiming(const std::string& stage, double seconds) {
  AUF_CHECK(!finalized_) << "RecordTiming after Finalize";
  timings_[stage] = seconds;
  database_->WriteTiming(stage, seconds);
}

void RunWriter::RecordInputFile(const fs::path& path) {
  manifest_["inputs"][path.string()] = {{"sha256", Sha256File(path)},
                                        {"bytes", fs::file_size(path)}};
}

void RunWriter::Finalize() {
  if (finalized_) return;
  database_->WriteMetrics(metrics_);
  database_->Commit();
  database_.reset();
  manifest_["program"] = {{"name", "auf"}, {"version", kVersion}, {"git", kGitDescribe}};
  manifest_["schema_version"] = kRunSchemaVersion;
  manifest_["run_folder"] = staging_.final_path().filename().string();
  manifest_["stage_timings_s"] = timings_;
  WriteFileAtomically(staging_.path() / "metrics.json", metrics_.ToJson());
  WriteFileAtomically(staging_.path() / "manifest.json", manifest_.dump(2) + "\n");
  finalized_ = true;
}

void RunWriter::Commit() {
  Finalize();
  staging_.Commit();
}

// ---- RunFolder --------------------------------------------------------------------------------

RunFolder::RunFolder(const fs::path& run_dir) : dir(run_dir) {
  if (!fs::is_directory(dir)) throw IoError(dir.string() + ": not a folder");
  const fs::path manifest_path = dir / "manifest.json";
  const fs::path metrics_path = dir / "metrics.json";
  if (!fs::exists(manifest_path) || !fs::exists(dir / "run.sqlite")) {
    throw IoError(dir.string() + ": not an auf run folder (manifest.json or run.sqlite missing)");
  }
  try {
    manifest = nlohmann::json::parse(io_detail::ReadFileText(manifest_path));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(manifest_path.string(), 0, "", std::string("invalid JSON: ") + e.what());
  }
  metrics = Metrics::FromJson(io_detail::ReadFileText(metrics_path), metrics_path.string());
  database = std::make_unique<RunDatabase>(dir / "run.sqlite", false);
}

// ---- Hashes ------------------------------------------------------------------------------------

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  AUF_CHECK(EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) == 1)
      << "SHA-256 failed";
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

std::string Sha256File(const fs::path& path) { return Sha256Hex(io_detail::ReadFileText(path)); }

}  // namespace auf
