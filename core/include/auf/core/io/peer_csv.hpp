#pragma once
/// \file
/// The scikit-learn peer's file formats (../shared/peers/sklearn_ref/README.md), one more input
/// format of auf, so that the same files run through both:
///  - scans.csv / prev_scans.csv / test_scans.csv: `scan_id,t,x,y,ap_id,rssi24,rssi5`, one row per
///    scan and AP, an empty RSSI = lost (in a previous, cleaned database -100 = the weak fill);
///  - floor.json: `width`, `height`, `obstacles` [[x0, y0, x1, y1], ...] (half-open boxes),
///    `regions` [rx, ry] (an equal split), `grid_step`, `aps` [{ap_id, x, y}];
///  - the outputs recovered_db.csv (scans schema) and gp_map.csv
///    (`x,y,region,ap_id,mean24,var24,mean5,var5`).

#include <array>
#include <filesystem>
#include <map>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "auf/core/types/fingerprint_map.hpp"

namespace auf {

struct PeerFloor {
  double width_m = 0, height_m = 0;
  std::vector<std::array<double, 4>> obstacles;  ///< x0, y0, x1, y1: not free space.
  int regions_x = 1, regions_y = 1;
  double grid_step_m = 0.8;
  std::vector<std::pair<int, Point2d>> ap_positions;  ///< ap_id, position.

  bool IsFree(const Point2d& p) const;
  /// region = iy * rx + ix, ix = floor(x / (width / rx)) clamped (the peer's rule).
  int RegionOf(const Point2d& p) const;
  /// Points at step/2 + i step in x and y, kept when free (row-major in y, then x).
  std::vector<Point2d> GridPoints() const;
};

/// \throws IoError if unreadable, InputError naming the file and field.
PeerFloor ReadPeerFloor(const std::filesystem::path& path);

struct PeerScans {
  FingerprintDatabase database;   ///< One location per scan, in scan_id order.
  std::vector<int> scan_ids;
  std::vector<double> t_s;
};

/// Reads a scans file. Every scan must list every AP (ap_id 0..A-1) once; an empty RSSI is lost
/// (kLost); with `weak_is_fill`, -100 reads as the weak fill (kFilledWeak) rather than a
/// measurement. \throws IoError, InputError naming file, line and field.
PeerScans ReadPeerScans(const std::filesystem::path& path, bool weak_is_fill);

/// Dual-band APs named AP<id> with locally administered BSSIDs 02:00:00:00:<id>:00 / :01, and the
/// floor's positions.
ApTable PeerApTable(const PeerFloor& floor, std::size_t ap_count);

/// Writes a database in the scans schema (2 decimals, NaN as empty), atomically.
void WritePeerScans(const std::filesystem::path& path, const PeerScans& layout, const FingerprintDatabase& db);
/// Writes a map as gp_map.csv, atomically.
void WritePeerGpMap(const std::filesystem::path& path, const FingerprintMap& map);

}  // namespace auf

namespace auf {

/// The generator's ground truth (truth.csv, truth_grid.csv), for scoring only.
struct PeerTruthCell {
  double clean_dbm[kBandCount] = {0, 0};    ///< Noise-free signal.
  int lost[kBandCount] = {0, 0};            ///< 0 received, 1 random drop, 2 below sensitivity.
  double outlier_db[kBandCount] = {0, 0};   ///< Injected offset, 0 = none.
};
struct PeerGridTruth {
  Point2d point_m;
  int ap = 0;
  double clean_dbm[kBandCount] = {0, 0};
};
struct PeerTruth {
  std::map<std::pair<int, int>, PeerTruthCell> survey;  ///< (scan_id, ap_id) of the survey set.
  std::vector<PeerGridTruth> grid;
};
/// \throws IoError, InputError naming file, line and field.
PeerTruth ReadPeerTruth(const std::filesystem::path& truth_csv, const std::filesystem::path& truth_grid_csv);

}  // namespace auf
