#pragma once
/// \file
/// The GP fingerprint map (AuF §V-C): at every map grid point, per AP and band, the predicted mean
/// RSSI and the variance of a reading there (the GP's latent variance plus its noise), which the
/// Bayes localizer uses as the likelihood's spread.

#include <cmath>
#include <limits>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/geometry.hpp"

namespace auf {

struct FingerprintMap {
  std::vector<Point2d> points_m;
  std::vector<int> region;          ///< Per point.
  std::size_t ap_count = 0;
  std::vector<double> mean_dbm;     ///< NaN where the AP has no radio in the band.
  std::vector<double> variance_db2;

  FingerprintMap() = default;
  FingerprintMap(std::vector<Point2d> points, std::vector<int> regions, std::size_t aps)
      : points_m(std::move(points)), region(std::move(regions)), ap_count(aps),
        mean_dbm(points_m.size() * aps * kBandCount, std::numeric_limits<double>::quiet_NaN()),
        variance_db2(mean_dbm.size(), std::numeric_limits<double>::quiet_NaN()) {}
  std::size_t Offset(std::size_t point, std::size_t ap, Band band) const {
    return (point * ap_count + ap) * kBandCount + static_cast<std::size_t>(BandIndex(band));
  }
  double mean(std::size_t point, std::size_t ap, Band band) const { return mean_dbm[Offset(point, ap, band)]; }
  double variance(std::size_t point, std::size_t ap, Band band) const { return variance_db2[Offset(point, ap, band)]; }
};

}  // namespace auf
