#pragma once
/// \file
/// The run store. Every run writes one folder:
///
///   run.sqlite     SQLite, versioned schema (see kRunSchemaVersion and run_store.cpp):
///                  scenario, floors, access points, surveys, trajectories, scans, readings,
///                  fingerprint databases with provenance, GP fingerprint maps, localization
///                  errors, metrics, timings
///   manifest.json  effective parameters, seed, program version, input file hashes, timings
///   metrics.json   flat dotted keys (Metrics)
///   floors/        per floor: ROS map (yaml + pgm) and the AP table CSV
///
/// The folder is assembled under a staging name and renamed when complete (StagedDirectory), so a
/// failed or killed run leaves earlier runs untouched and no half-written folder under the name.

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "auf/core/io/atomic_file.hpp"
#include "auf/core/store/metrics.hpp"
#include "auf/core/types/access_point.hpp"
#include "auf/core/types/error_samples.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "auf/core/types/fingerprint_map.hpp"
#include "auf/core/types/occupancy_grid.hpp"
#include "auf/core/types/survey.hpp"

struct sqlite3;

namespace auf {

/// Schema version written to `run.sqlite` (table `meta`, key `schema_version`).
/// Version 2 added the GP fingerprint maps; version-1 runs still read (without maps).
inline constexpr int kRunSchemaVersion = 2;

/// A floor as stored in a run.
struct StoredFloor {
  std::string name;
  OccupancyGrid map;  ///< May be empty for imported runs without a map.
  ApTable aps;
};

/// A fingerprint database as stored in a run, with the floor and a name ("raw", "auf", ...).
struct StoredDatabase {
  std::string floor;
  std::string name;
  FingerprintDatabase database;
};

/// A GP fingerprint map as stored in a run: mean and variance per grid point, AP and band.
struct StoredFingerprintMap {
  std::string floor;
  std::string name;
  FingerprintMap map;
};

/// Thin owner of an open SQLite connection with auf's schema.
class RunDatabase {
 public:
  /// Opens (creating if `create`) the file. \throws IoError; InputError on a foreign or newer
  /// schema.
  RunDatabase(const std::filesystem::path& path, bool create);
  ~RunDatabase();
  RunDatabase(const RunDatabase&) = delete;
  RunDatabase& operator=(const RunDatabase&) = delete;

  void Begin();
  void Commit();

  void WriteScenario(const std::string& name, std::uint64_t seed, const std::string& yaml);
  void WriteFloor(const StoredFloor& floor);
  /// \returns the survey id.
  std::int64_t WriteSurvey(const Survey& survey);
  void WriteDatabase(const StoredDatabase& database);
  void WriteFingerprintMap(const StoredFingerprintMap& map);
  void WriteMetrics(const Metrics& metrics);
  /// \pre every error finite and >= 0.
  void WriteErrorSamples(const ErrorSamples& samples);
  void WriteTiming(const std::string& stage, double seconds);

  int schema_version() const;
  std::vector<StoredFloor> ReadFloors() const;
  std::vector<Survey> ReadSurveys() const;
  std::vector<StoredDatabase> ReadDatabases() const;
  std::vector<StoredFingerprintMap> ReadFingerprintMaps() const;
  Metrics ReadMetrics() const;
  /// Every error group, in the order written.
  std::vector<ErrorSamples> ReadErrorSamples() const;
  /// Row counts of every table, for `auf info`.
  std::map<std::string, std::int64_t> TableCounts() const;

 private:
  void Initialize(bool create);
  void Execute(const char* sql);
  sqlite3* db_ = nullptr;
  std::string label_;
};

/// Writes one run folder atomically.
class RunWriter {
 public:
  /// Starts a staging folder for `final_dir` and creates its run.sqlite. \throws IoError.
  explicit RunWriter(const std::filesystem::path& final_dir);
  ~RunWriter();

  /// The staging folder: write extra files (floors/, figures/) under it.
  const std::filesystem::path& staging_dir() const { return staging_.path(); }
  RunDatabase& database() { return *database_; }
  Metrics& metrics() { return metrics_; }
  /// Manifest fields; `program`, `schema_version` and `stage_timings_s` are filled on Commit.
  nlohmann::json& manifest() { return manifest_; }
  /// Records a stage's wall time (manifest and the timings table).
  void RecordTiming(const std::string& stage, double seconds);
  /// Records a SHA-256 of an input file in the manifest. \throws IoError.
  void RecordInputFile(const std::filesystem::path& path);

  /// Writes metrics.json and manifest.json and closes the database; the staging folder is then a
  /// complete run that RunFolder can open (e.g. to build its report) before Commit.
  /// \throws IoError.
  void Finalize();
  /// Finalizes if needed and renames the folder into place. \throws IoError.
  void Commit();

 private:
  StagedDirectory staging_;
  std::unique_ptr<RunDatabase> database_;
  Metrics metrics_;
  nlohmann::json manifest_ = nlohmann::json::object();
  nlohmann::json timings_ = nlohmann::json::object();
  bool finalized_ = false;
};

/// A finished run folder opened for reading. \throws IoError if it is not a run folder.
struct RunFolder {
  explicit RunFolder(const std::filesystem::path& dir);
  std::filesystem::path dir;
  nlohmann::json manifest;
  Metrics metrics;
  std::unique_ptr<RunDatabase> database;
};

/// Hex SHA-256 of a file's bytes. \throws IoError.
std::string Sha256File(const std::filesystem::path& path);
/// Hex SHA-256 of bytes.
std::string Sha256Hex(std::string_view bytes);

}  // namespace auf
