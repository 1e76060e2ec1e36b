#pragma once
/// \file
/// Test walks for localization (AuF §VI-D): people walking through the surveyed area with a phone
/// that scans every scan_period_s. Each walk visits `visits` destinations drawn from a pool (the
/// survey grid points, so corridors and the open squares), in a nearest-neighbour order joined by
/// A* on the walkers' free space, at about speed_mps, pausing pause_s at each destination; the
/// phone is another model than the survey's (phone_gain_db). The truth of a scan is where the
/// phone was when the scan completed.

#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/scan.hpp"
#include "auf/robot/inflation/inflation.hpp"
#include "auf/robot/radio/radio_world.hpp"

namespace auf::robot {

struct TestWalkParams {
  int walks = 4;
  int visits = 8;                ///< Destinations per walk.
  double speed_mps = 1.2;
  double pause_s = 4.0;          ///< Standing at a destination (a room visit, a look around).
  double scan_period_s = 2.5;    ///< Phones scan every 2-3 s.
  double phone_gain_db = -3.0;   ///< The test phone's receiver offset against the survey phone's.
  void Validate() const;         ///< Throws ConfigError naming the field.
};

struct TestWalk {
  std::vector<Scan> scans;       ///< pose_in_map holds the truth (the localizer never reads it).
  double duration_s = 0;
  double length_m = 0;
};

/// \throws ConfigError on bad params or an empty pool.
std::vector<TestWalk> GenerateTestWalks(const InflatedMap& free, const std::vector<Point2d>& pool_m, const RadioWorld& world,
                                        int day, const TestWalkParams& params, Rng rng);

}  // namespace auf::robot
