#pragma once
/// \file
/// Ground truth of simulated readings, kept beside a survey for evaluation only: where each
/// reading was really taken, the noise-free signal, why it was lost and whether it was abnormal.

#include <cstdint>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/geometry.hpp"

namespace auf {

enum class LossCause : std::uint8_t {
  kReceived = 0,          ///< Heard and reported.
  kBelowSensitivity = 1,  ///< Too weak to detect.
  kRandomDrop = 2,        ///< Strong enough but missed (scan timing, obstruction).
};

struct ReadingTruth {
  int scan = 0;                        ///< Index of the scan in its survey.
  int ap = 0;
  Band band = Band::k2G4;
  Point2d position_m = Point2d::Zero();  ///< Where the channel was really sampled.
  double clean_dbm = 0.0;              ///< Noise-free signal (path loss, walls, shadowing, day drift).
  double measured_dbm = 0.0;           ///< What the receiver measured before loss (quantised).
  LossCause loss = LossCause::kReceived;
  double abnormal_offset_db = 0.0;     ///< Injected disturbance; 0 = normal.
  bool stale = false;                  ///< Reported value repeats the previous scan's (cache).
};

}  // namespace auf
