#pragma once
/// \file
/// A WiFi scan: when and where it was taken and what was (not) heard per AP and band.
/// A lost reading is explicit: rssi_dbm == nullopt. Never a magic number.

#include <optional>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/geometry.hpp"

namespace auf {

/// Valid RSSI range accepted from any input, dBm.
inline constexpr double kMinRssiDbm = -127.0;
inline constexpr double kMaxRssiDbm = 0.0;

/// The paper's fill value for a reading lost on both bands (AuF §IV-C). Used only by the named
/// fill step; a loaded "-100" in the AuF wide CSV means "not heard" and becomes nullopt.
inline constexpr double kLostSignalDbm = -100.0;

/// One reading of one AP radio within a scan.
struct Reading {
  int ap = 0;                       ///< Index into the site's ApTable.
  Band band = Band::k2G4;
  std::optional<double> rssi_dbm;   ///< nullopt = lost / not heard in this scan.
  bool operator==(const Reading&) const = default;
};

struct Scan {
  double t_s = 0.0;       ///< Time the scan completed, seconds.
  Pose2d pose_in_map;     ///< Pose the robot (or phone) logged for this scan.
  std::vector<Reading> readings;

  /// The reading for (ap, band), or nullptr if the scan has no entry for it.
  const Reading* Find(int ap, Band band) const;
  bool operator==(const Scan&) const = default;
};

}  // namespace auf
