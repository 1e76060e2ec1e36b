#pragma once
/// \file
/// Readers for the scan formats users bring besides auf's own (scan_logs.hpp): WiGLE exports,
/// UJIIndoorLoc-style wide CSVs (UJIIndoorLoc, DSI, SODIndoorLoc), the UJI long-term library
/// sets, the UM DSI long-term collections and the Microsoft indoor-location path files; and pose
/// files (TUM, CSV) joined to scans by time.
///
/// Every reader returns radios as single-band APs; `bssid_pairing.hpp` then groups the 2.4 and
/// 5 GHz radios of one physical AP. Datasets that name radios by an anonymous id get stand-in
/// BSSIDs (StandInBssid) and `real_bssids = false`; datasets without bands get
/// `bands_known = false`. Malformed rows follow the ImportPolicy (thrown under `strict`, else
/// skipped and counted), and what a format rule drops on purpose is counted by reason.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "auf/core/io/import_diagnostics.hpp"
#include "auf/core/io/scan_logs.hpp"
#include "auf/core/types/geometry.hpp"

namespace auf {

/// The geographic point that becomes (0, 0) of a local metric frame (x east, y north).
struct GeoOrigin {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};
/// Equirectangular projection about `origin`: metres east and north (error < 0.1 % within a few km).
Point2d ProjectToLocalM(const GeoOrigin& origin, double lat_deg, double lon_deg);

/// **WiGLE CSV** (WigleWifi-1.4 to 1.6): a pre-header line `WigleWifi-1.x,...`, then a header
/// naming MAC, SSID, FirstSeen (`YYYY-MM-DD HH:MM:SS`, UTC), Channel, optionally Frequency (MHz),
/// RSSI, CurrentLatitude, CurrentLongitude and Type. Rows of Type WIFI with the same FirstSeen and
/// position form one scan; rows of other types are excluded ("wigle_not_wifi"). The band comes
/// from Frequency if given, else from Channel (1-14: 2.4 GHz, 32-177: 5 GHz); a 6 GHz or unknown
/// channel is excluded ("wigle_other_band"). Positions are metres from `*origin`, which is set
/// to the first WiFi row's position when empty.
ScanLog ParseWigleCsv(std::string text, const std::string& label, std::optional<GeoOrigin>* origin,
                      const ImportPolicy& policy = {});
ScanLog ReadWigleCsv(const std::filesystem::path& path, std::optional<GeoOrigin>* origin,
                     const ImportPolicy& policy = {});

/// Columns of a wide fingerprint CSV (one row per fingerprint, one column per radio).
struct WideRssiLayout {
  std::string name;                        ///< "UJIIndoorLoc", "DSI" or "SODIndoorLoc".
  std::vector<std::size_t> rssi_columns;   ///< One per radio, named by its header.
  std::size_t x_column = 0, y_column = 0;  ///< Metres (UJIIndoorLoc: projected, large values).
  std::optional<std::size_t> floor_column, building_column, time_column;
  double not_heard_value = 100.0;          ///< The value meaning "not detected".
};
/// Finds the layout from the header: radio columns named `WAP001`... (UJIIndoorLoc), `MAC1`...
/// (SODIndoorLoc) or plain integers `0`... (DSI); coordinates LONGITUDE / LATITUDE or ECoord /
/// NCoord; floor FLOOR or FloorID; building BUILDINGID or BuildingID; time TIMESTAMP (unix s).
/// Names are matched case-insensitively. \throws InputError naming the missing column.
WideRssiLayout DetectWideRssiLayout(const std::vector<std::string>& header, const std::string& label,
                                    std::size_t header_line);
/// Reads a wide fingerprint CSV. Radios are named after their columns, with stand-in BSSIDs by
/// column index and unknown bands. Each scan's floor is "B<building>F<floor>" (or "F<floor>").
/// A row without time gets its row number as t_s.
ScanLog ParseWideRssiCsv(std::string text, const std::string& label, const ImportPolicy& policy = {});
ScanLog ReadWideRssiCsv(const std::filesystem::path& path, const ImportPolicy& policy = {});

/// **UJI long-term library set**: in a month folder (`db/01`), the four files of one set
/// (`trn01` or `tst01`): `<set>rss.csv` (620 radios, 100 = not heard), `<set>crd.csv` (x, y in m,
/// floor), `<set>tms.csv` (yyyyMMddHHmmssSSS, taken as UTC), `<set>ids.csv` (checked to be
/// integers). Radios are WAP001...WAP620 as in UJIIndoorLoc; floors "F3" and "F5".
ScanLog ReadUjiLongTermSet(const std::filesystem::path& month_dir, const std::string& set,
                           const ImportPolicy& policy = {});

/// **UM DSI long-term collection** folder: `timestamps.csv` (yyyyMMddHHmmssSSS), `coordinates.csv`
/// (x, y, z in m), `rssis.csv` and `channels.csv` (per scan, a list of `apid:value`). The band comes
/// from the channel (1-14: 2.4 GHz, 32-177: 5 GHz); an id heard on both bands becomes two radios
/// ("id" and "id@5"). The ids are anonymous: stand-in BSSIDs made from the id (the same in every
/// collection, so surveys and test sets of different days share radios).
ScanLog ReadUmDsiCollection(const std::filesystem::path& dir, const ImportPolicy& policy = {});

/// Options of the Microsoft indoor-location path files.
struct MsftPathOptions {
  /// Android returns cached entries: a reading whose last-seen time is older than this before the
  /// scan is excluded ("cached_reading").
  double max_reading_age_s = 2.0;
};
/// **Microsoft indoor-location path file** (tab-separated): `unix_ms TYPE_WAYPOINT x y` (ground
/// truth, m) and `unix_ms TYPE_WIFI ssid bssid rssi_dbm freq_mhz last_seen_ms`; other line types
/// and `#` headers are ignored. Lines with the same unix_ms form one scan; its position is
/// interpolated between the waypoints in time, and scans outside them are excluded
/// ("outside_waypoints").
ScanLog ParseMsftPathFile(std::string text, const std::string& label, const MsftPathOptions& options = {},
                          const ImportPolicy& policy = {});
ScanLog ReadMsftPathFile(const std::filesystem::path& path, const MsftPathOptions& options = {},
                         const ImportPolicy& policy = {});

/// Pose-file formats.
enum class TrajectoryFormat {
  kTum,  ///< `t x y z qx qy qz qw`, space separated, `#` comments (TUM RGB-D benchmark).
  kCsv,  ///< Header `t,x,y,yaw` (or t_s, x_m, y_m, yaw_rad), yaw in radians.
};
/// Reads a trajectory, sorted by time. \throws InputError (file:line: field).
std::vector<TimedPose> ParseTrajectory(std::string text, const std::string& label, TrajectoryFormat format,
                                       const ImportPolicy& policy = {});
std::vector<TimedPose> ReadTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                                      const ImportPolicy& policy = {});
/// A log's own poses as a trajectory: the first pose at each distinct time, in time order.
/// \pre `scans` sorted by time.
std::vector<TimedPose> OwnTrajectory(const std::vector<Scan>& scans);
/// The pose at `t_s`: linear in position, shortest arc in yaw; nullopt outside the trajectory's
/// time span. \pre `trajectory` sorted by time.
std::optional<Pose2d> InterpolatePose(const std::vector<TimedPose>& trajectory, double t_s);
/// Sets every scan's pose to the trajectory's at (t_s - latency_s): a positive latency means the
/// scan's time stamp lags the moment the radio measured. Scans outside the trajectory are dropped
/// and counted ("outside_trajectory").
void JoinPoses(ScanLog* log, const std::vector<TimedPose>& trajectory, double latency_s,
               const ImportPolicy& policy = {});

/// Appends `from`'s scans to `into`, radios matched by BSSID (new ones appended to the table).
void AppendScanLog(ScanLog* into, ScanLog from);
/// Re-indexes `log`'s readings onto `reference`'s APs by BSSID and band (a test set onto its
/// survey's table). Readings of radios the reference lacks are dropped and counted
/// ("radio_not_in_survey.readings").
void RemapToApTable(ScanLog* log, const ApTable& reference, const ImportPolicy& policy = {});

}  // namespace auf
