#pragma once
/// \file
/// epsilon-SVR with an RBF kernel on 2-D locations, trained by libsvm (Chang and Lin 2011); the
/// trained decision function f(x) = sum_i c_i exp(-gamma |x - s_i|^2) - rho is kept as plain
/// arrays, so a model owns its data and predicts without libsvm's node lists.

#include <cstdint>
#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf::recovery {

struct SvrSettings {
  double c = 10.0;               ///< Box constraint C.
  double gamma_per_m2 = 0.05;    ///< RBF width on raw metre inputs.
  double epsilon_db = 0.5;       ///< Insensitive tube half-width.
  /// libsvm's stopping tolerance on the dual's optimality gap, in the target's unit. libsvm's
  /// (and scikit-learn's) default is 1e-3; the band differences it fits scatter by 4-6 dB, and
  /// stopping at 0.05 dB leaves the predictions the same to a few hundredths of a dB (peer
  /// data, 1000 scans: lost RMSE 2.549 dB both, the SVR stage 25 % faster).
  double tolerance_db = 0.05;
  /// Up to this many samples libsvm is handed the kernel matrix (its PRECOMPUTED kernel),
  /// computed with a vectorised exp; libsvm's own RBF kernel takes a scalar exp per entry, a
  /// fifth of the SVR stage on the peer's data at 1000 scans. Beyond it (0: always) libsvm
  /// computes the kernel itself: the matrix costs 16 bytes an entry (23 MB at 1200). Both give
  /// the same model to rounding.
  int max_precomputed_samples = 1200;
  void Validate() const;         ///< Throws ConfigError naming the field.
};

class SvrModel {
 public:
  /// Trains on (x_i, y_i). \throws InputError for sizes that differ, no data or a non-finite value.
  static SvrModel Train(const std::vector<Point2d>& x_m, const std::vector<double>& y, const SvrSettings& settings);
  double Predict(const Point2d& x) const;
  std::size_t support_vectors() const { return coefficient_.size(); }
  const SvrSettings& settings() const { return settings_; }

 private:
  SvrSettings settings_;
  std::vector<double> support_x_, support_y_;  // the support vectors' coordinates
  std::vector<double> coefficient_;
  double rho_ = 0;
};

/// k-fold cross-validation RMSE of `settings` on (x, y): folds by a seeded shuffle.
double CrossValidationRmse(const std::vector<Point2d>& x_m, const std::vector<double>& y, const SvrSettings& settings,
                           int folds, std::uint64_t seed);

}  // namespace auf::recovery
