#include <fstream>
#include <map>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/core/io/fingerprint_export.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/gui/pipeline.hpp"
#include "import_command.hpp"
#include "io_util.hpp"
#include "run_commit.hpp"
#include "stopwatch.hpp"

namespace auf::gui {

namespace fs = std::filesystem;

namespace {

const ApTable& ApsOf(const std::vector<StoredFloor>& floors, const std::string& floor, const fs::path& run_dir) {
  for (const StoredFloor& f : floors) {
    if (f.name == floor) return f.aps;
  }
  throw InputError(run_dir.string(), 0, "floor", "= '" + floor + "': a database or map names a floor the run lacks");
}

// The index of a csv export: kind (aps, fingerprints, gpmap), floor, name, file.
constexpr const char* kIndexHeader = "kind,floor,name,file";

}  // namespace

std::vector<fs::path> ExportRun(const fs::path& run_dir, const std::string& format, const fs::path& out_dir) {
  if (format != "csv" && format != "json" && format != "geojson") {
    throw ConfigError("export --format '" + format + "': csv, json or geojson");
  }
  const RunFolder run(run_dir);
  const std::vector<StoredFloor> floors = run.database->ReadFloors();
  const std::vector<StoredDatabase> databases = run.database->ReadDatabases();
  const std::vector<StoredFingerprintMap> maps = run.database->ReadFingerprintMaps();
  if (databases.empty() && maps.empty()) {
    throw InputError(run_dir.string(), 0, "databases", "the run has no fingerprint database or map to export");
  }
  StagedDirectory staged(out_dir);
  std::vector<fs::path> files;
  auto write = [&](const std::string& name, const std::string& text) {
    WriteFileAtomically(staged.path() / name, text);
    files.push_back(out_dir / name);
  };
  if (format == "csv") {
    std::ostringstream index;
    index << kIndexHeader << '\n';
    for (const StoredFloor& floor : floors) {
      std::ostringstream aps;
      WriteApTableCsv(aps, floor.aps);
      write(floor.name + "_aps.csv", aps.str());
      index << "aps," << floor.name << ",," << floor.name << "_aps.csv\n";
    }
    for (const StoredDatabase& db : databases) {
      std::ostringstream text;
      WriteFingerprintCsv(text, db.database, ApsOf(floors, db.floor, run_dir));
      const std::string file = db.floor + "_fingerprints_" + db.name + ".csv";
      write(file, text.str());
      index << "fingerprints," << db.floor << ',' << db.name << ',' << file << '\n';
    }
    for (const StoredFingerprintMap& map : maps) {
      std::ostringstream text;
      WriteMapCsv(text, map.map, ApsOf(floors, map.floor, run_dir));
      const std::string file = map.floor + "_gpmap_" + map.name + ".csv";
      write(file, text.str());
      index << "gpmap," << map.floor << ',' << map.name << ',' << file << '\n';
    }
    write("index.csv", index.str());
  } else if (format == "json") {
    nlohmann::json doc = {{"run", fs::absolute(run_dir).lexically_normal().string()}, {"floors", nlohmann::json::array()}};
    for (const StoredFloor& floor : floors) {
      nlohmann::json aps = nlohmann::json::array();
      for (const AccessPoint& ap : floor.aps.aps()) {
        aps.push_back({{"name", ap.name},
                       {"ssid", ap.ssid},
                       {"bssid_24", ap.bssid[0] ? nlohmann::json(ap.bssid[0]->ToString()) : nlohmann::json()},
                       {"bssid_5", ap.bssid[1] ? nlohmann::json(ap.bssid[1]->ToString()) : nlohmann::json()}});
      }
      nlohmann::json entry = {{"name", floor.name}, {"aps", aps}, {"databases", nlohmann::json::object()}, {"maps", nlohmann::json::object()}};
      for (const StoredDatabase& db : databases) {
        if (db.floor == floor.name) entry["databases"][db.name] = FingerprintDatabaseJson(db.database, floor.aps);
      }
      for (const StoredFingerprintMap& map : maps) {
        if (map.floor == floor.name) entry["maps"][map.name] = FingerprintMapJson(map.map, floor.aps);
      }
      doc["floors"].push_back(std::move(entry));
    }
    write("export.json", doc.dump() + "\n");
  } else {
    for (const StoredDatabase& db : databases) {
      write(db.floor + "_locations_" + db.name + ".geojson",
            FingerprintDatabaseGeoJson(db.database, ApsOf(floors, db.floor, run_dir), db.floor + " " + db.name).dump() + "\n");
    }
    for (const StoredFingerprintMap& map : maps) {
      write(map.floor + "_grid_" + map.name + ".geojson",
            FingerprintMapGeoJson(map.map, ApsOf(floors, map.floor, run_dir), map.floor + " " + map.name).dump() + "\n");
    }
  }
  staged.Commit();
  return files;
}

fs::path ImportExport(const ImportRequest& request, const fs::path& out_dir) {
  if (request.scans.size() != 1) throw ConfigError("import auf-export: give the one folder `auf export --format csv` wrote");
  Stopwatch total;
  const fs::path dir = request.scans.front();
  const std::string index_label = (dir / "index.csv").string();
  std::istringstream index(ReadBinaryFile(dir / "index.csv"));
  std::string line;
  std::getline(index, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kIndexHeader) throw InputError(index_label, 1, "", std::string("header must be exactly: ") + kIndexHeader);
  RunWriter writer(out_dir);
  writer.manifest()["job"] = "import";
  writer.manifest()["import"] = {{"format", request.format}};
  std::map<std::string, ApTable> aps;
  std::size_t number = 1;
  while (std::getline(index, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) f.push_back(cell);
    if (f.size() != 4) throw InputError(index_label, number, "", "expected kind,floor,name,file");
    if (f[3].find('/') != std::string::npos || f[3].find("..") != std::string::npos) {
      throw InputError(index_label, number, "file", "= '" + f[3] + "': must name a file of the folder");
    }
    const fs::path file = dir / f[3];
    writer.RecordInputFile(file);
    if (f[0] == "aps") {
      aps[f[1]] = ReadApTableCsv(file);
      writer.database().WriteFloor(StoredFloor{f[1], OccupancyGrid(), aps[f[1]]});
      continue;
    }
    const auto floor = aps.find(f[1]);
    if (floor == aps.end()) throw InputError(index_label, number, "floor", "= '" + f[1] + "': its aps row must come first");
    if (f[0] == "fingerprints") {
      const FingerprintDatabase db = ParseFingerprintCsv(ReadBinaryFile(file), file.string(), floor->second);
      writer.database().WriteDatabase({f[1], f[2], db});
      writer.metrics().Set("import." + f[1] + "." + f[2] + ".locations", static_cast<double>(db.location_count()));
    } else if (f[0] == "gpmap") {
      const FingerprintMap map = ParseMapCsv(ReadBinaryFile(file), file.string(), floor->second);
      writer.database().WriteFingerprintMap({f[1], f[2], map});
      writer.metrics().Set("import." + f[1] + "." + f[2] + ".grid_points", static_cast<double>(map.points_m.size()));
    } else {
      throw InputError(index_label, number, "kind", "= '" + f[0] + "': aps, fingerprints or gpmap");
    }
  }
  writer.metrics().Set("compute.total_s", total.Seconds());
  writer.RecordTiming("total", total.Seconds());
  CommitWithReport(writer);
  return out_dir;
}

}  // namespace auf::gui
