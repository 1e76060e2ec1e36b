#pragma once
/// \file
/// Gaussian-process regression of RSSI over the floor (Rasmussen and Williams, Gaussian Processes
/// for Machine Learning, 2006, ch. 2 and 5): a squared-exponential kernel
///   k(x, x') = sigma_f^2 exp(-|x - x'|^2 / (2 l^2)),  plus noise sigma_n^2 on the diagonal,
/// over a mean function fitted first by least squares (a constant; a + b log10(distance to the
/// AP) for a log-distance path loss; or that plus c per wall crossed, the multi-wall model), with
/// the hyperparameters chosen by maximising the log marginal likelihood (ML-II) with its analytic
/// gradient, by L-BFGS-B (LBFGSpp) over the log parameters within bounds, from a few
/// deterministic starting points.
///
/// The paper's abnormal-signal test, fingerprint map and Bayes localization all use this model.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "auf/core/gp/wall_crossings.hpp"
#include "auf/core/types/geometry.hpp"

namespace auf::gp {

/// The kernel's three hyperparameters, in natural units.
struct Hyperparameters {
  double signal_sigma_db = 5.0;   ///< sigma_f: how far the signal strays from the mean.
  double length_scale_m = 3.0;    ///< l: how far apart two readings stop being alike.
  double noise_sigma_db = 2.0;    ///< sigma_n: reading noise (fading, quantisation).
};

enum class MeanFunction {
  kConstant,     ///< The readings' mean.
  kLogDistance,  ///< a + b log10(max(d, 1 m)), d the distance to FitParams::ap_position_m.
  /// a + b log10(max(d, 1 m)) + c w, w the walls between the AP and the point
  /// (FitParams::walls): the multi-wall model, c the loss per wall (<= 0; fitted per task, as
  /// walls differ in material from building to building). Where every reading sees the same
  /// number of walls, or c would come out positive, the wall term is left out (c = 0).
  kMultiWall,
};

/// How the composite likelihood deals the readings into blocks.
enum class CompositeBlocks {
  kSpatial,      ///< Compact blocks (recursive median splits): each keeps the full reading density.
  kInterleaved,  ///< Reading i into block i mod B: each spans the area at 1/B of the density.
};

struct FitParams {
  MeanFunction mean = MeanFunction::kConstant;
  std::optional<Point2d> ap_position_m;            ///< Required by kLogDistance and kMultiWall.
  std::shared_ptr<const WallCrossings> walls;      ///< Required by kMultiWall.
  /// Hyperparameter bounds (the optimiser works on their logs). The noise floor keeps the kernel
  /// matrix well conditioned: 0.3 dB is below the 1 dB RSSI quantisation of WiFi chips.
  double signal_sigma_min_db = 0.5, signal_sigma_max_db = 40.0;
  double length_scale_min_m = 0.5, length_scale_max_m = 50.0;
  double noise_sigma_min_db = 0.3, noise_sigma_max_db = 15.0;
  /// Start here instead of the data-driven start (a warm start from an earlier fit).
  std::optional<Hyperparameters> initial;
  /// From `initial`, the first line search's trial step in log units (of l and sigma_n /
  /// sigma_f; from the data-driven start it is LBFGSpp's 1). A warm start's optimum is
  /// near: on the peer's data at 1000 scans the map fits' optima lay 0.19 (log l) and 0.11 (log
  /// noise ratio) from their starts (sd), and a unit step overshot into a longer line search:
  /// 5.0 evaluations per fit at 1, 4.2 at 0.2 (4.4 at 0.3, 4.1 at 0.1), maps equal to 0.001 dB.
  double warm_start_step = 0.2;
  /// Extra starts beyond the data-driven one (length scale 1/3 and 3 times, noise 1/2 and 2
  /// times the first start's, in turn); the best likelihood wins.
  int restarts = 2;
  /// Run the extra starts only when the first one ended on a bound or did not converge (on the
  /// peer's data at 1000 scans the extra starts never changed a flag or a map value).
  bool restarts_only_if_doubtful = false;
  /// ML-II's likelihood on blocks of at most this many readings (0 = one block of all). With
  /// composite_likelihood the readings are dealt into blocks (composite_blocks) and the blocks'
  /// log likelihoods are summed: every reading counts, and an evaluation costs B m^3 instead of
  /// n^3. Without it, ML-II sees an evenly strided subsample of m readings. The posterior always
  /// uses every reading.
  int max_fit_points = 0;
  bool composite_likelihood = true;
  CompositeBlocks composite_blocks = CompositeBlocks::kSpatial;
  /// Optimise the profile likelihood over (l, sigma_n / sigma_f), sigma_f at its closed-form
  /// optimum (a common factor of the kernel), instead of all three: signal and noise trade off
  /// along a ridge of the full likelihood, on which L-BFGS zigzags. Same optimum; peer data,
  /// 1000 scans: 7.8 instead of 10.4 evaluations per fit. When sigma_f or sigma_n so found is
  /// outside its bounds, the three-parameter search goes on from the bounded point.
  bool profile_signal = true;
  int max_iterations = 100;                         ///< L-BFGS-B iterations per start.
  double gradient_tolerance = 1e-5;                 ///< Stop when the projected gradient's norm is below this.
  /// Also stop when an iteration improves the log likelihood by less than this share of it. A
  /// task's likelihood is some -700 nats at 250 readings, so 1e-4 stops within 0.07 nat of the
  /// optimum, inside its statistical resolution (hyperparameters one standard error apart differ
  /// by about half a nat). Peer data, 1000 scans: 13.8 evaluations per fit at 1e-9 (the scipy
  /// default's order), 10.4 at 1e-5 (before the profile likelihood), and with it 7.2 at 1e-5 and
  /// 6.3 at 1e-4: stages (b) and (d) 6 % faster, flags and maps equal (precision 0.941 both,
  /// recall 0.979 against 0.977, map RMSE 0.729 / 0.929 dB against 0.732 / 0.929). 1e-3 saves
  /// another 15 % but loses precision (0.935) and map quality (0.740 dB).
  double relative_tolerance = 1e-4;
  void Validate() const;                            ///< Throws ConfigError naming the field.
};

/// The fitted mean function.
struct MeanModel {
  MeanFunction kind = MeanFunction::kConstant;
  Point2d ap_position_m = Point2d::Zero();
  std::shared_ptr<const WallCrossings> walls;  ///< kMultiWall.
  double offset_db = 0;          ///< a
  double slope_db_per_decade = 0;  ///< b (0 for the constant mean)
  double wall_db = 0;            ///< c, per wall (kMultiWall; 0 otherwise)
  double At(const Point2d& x) const;
  /// The mean function's covariates at x: log10(max(d, 1 m)) and the walls crossed (0 where the
  /// kind has none).
  Eigen::Vector2d Features(const Point2d& x) const;
  /// a + b h + c w from Features().
  double AtFeatures(const Eigen::Vector2d& features) const {
    return offset_db + slope_db_per_decade * features(0) + wall_db * features(1);
  }
};
/// The mean function by least squares (all readings at one distance: the constant mean).
MeanModel FitMean(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db, const FitParams& params);
/// The same from the readings' features (rows: MeanModel::Features of each reading, as
/// `FitMeanTemplate(params)` gives them), for callers that refit the mean often on subsets.
MeanModel FitMeanOnFeatures(const Eigen::MatrixX2d& features, const Eigen::VectorXd& y_db, const FitParams& params);
/// A mean model of params' kind and geometry with zero coefficients (for its Features()).
MeanModel FitMeanTemplate(const FitParams& params);
/// MeanModel::Features of each point, a row each.
Eigen::MatrixX2d MeanFeatures(const MeanModel& shape, const std::vector<Point2d>& x_m);

/// The composite likelihood's blocks of at most `m` readings (indices into `x_m`, ascending in
/// each block), B = ceil(n / m) of them. kInterleaved: reading i into block i mod B. kSpatial:
/// the readings are split recursively across the longer side of their bounding box, in
/// proportion to the blocks each side is to hold (ties by index: deterministic). \pre m > 0.
std::vector<std::vector<std::size_t>> CompositeBlockIndices(const std::vector<Point2d>& x_m, std::size_t m,
                                                            CompositeBlocks kind);

/// The kernel matrix k(x_i, x_j) plus sigma_n^2 on the diagonal.
Eigen::MatrixXd KernelMatrix(const std::vector<Point2d>& x_m, const Hyperparameters& hyper);

/// How a fit ended.
struct FitSummary {
  bool optimized = false;          ///< False: the hyperparameters were given.
  int starts = 0;                  ///< Optimiser runs made.
  int iterations = 0;              ///< Of the winning run.
  int evaluations = 0;             ///< Likelihood evaluations over all runs.
  std::string termination;         ///< "converged", "max iterations", "line search failed: ...".
  bool at_bound = false;           ///< A hyperparameter of the winner sits on its bound.
  double log_marginal_likelihood = 0;
  double jitter = 0;               ///< Added to the diagonal to factorise (0 when none was needed).
};

/// Hyperparameters by ML-II without the posterior (for callers that factorise themselves).
struct HyperparameterFit {
  Hyperparameters hyperparameters;
  MeanModel mean;
  FitSummary summary;
};
/// \throws as GaussianProcess::Fit.
HyperparameterFit FitHyperparameters(const std::vector<Point2d>& x_m, const Eigen::VectorXd& y_db,
                                     const FitParams& params);

/// One prediction: the latent signal's mean and variance, and the variance of a new reading
/// (latent plus noise).
struct Prediction {
  double mean_db = 0;
  double variance_db2 = 0;
  double reading_variance_db2 = 0;
};

/// The arithmetic of the posterior variances' triangular solve, V = L^-1 k(X, x*), the
/// prediction's costliest step (n^2 m for n readings and m points). kSingle does it in single
/// precision, about twice as fast; the factor itself, the means and the sums of squares stay
/// double. As a variance is sigma_f^2 - |v|^2, its error is about |v|^2 times single's
/// rounding, at most some 1e-5 of sigma_f^2 (tests/core/gaussian_process_test.cpp, 300
/// readings at 0.9 m spacing, sigma_f 10 dB: 1e-4 dB^2 at sigma_n 2 dB, where that is 1e-4 of
/// the smallest variance; 5e-4 dB^2 at the fit's lowest noise, 0.3 dB, where the variances on
/// the readings fall to 0.006 dB^2 and the error is 0.5 % of them).
enum class VariancePrecision { kDouble, kSingle };

class GaussianProcess {
 public:
  /// Fits the mean function and optimises the hyperparameters. \throws InputError for fewer than
  /// two points, sizes that differ, or a non-finite value (naming the index); ConfigError for bad
  /// params.
  static GaussianProcess Fit(std::vector<Point2d> x_m, Eigen::VectorXd y_db, const FitParams& params);
  /// The same with given hyperparameters (no optimisation).
  static GaussianProcess WithHyperparameters(std::vector<Point2d> x_m, Eigen::VectorXd y_db,
                                             const Hyperparameters& hyper, const FitParams& params);
  /// The same with a given mean function too (a local posterior on part of a fit's readings,
  /// under the mean fitted on all of them).
  static GaussianProcess WithHyperparameters(std::vector<Point2d> x_m, Eigen::VectorXd y_db,
                                             const Hyperparameters& hyper, const MeanModel& mean,
                                             const FitParams& params);

  Prediction Predict(const Point2d& x) const;
  /// Batch prediction: means and latent variances (and reading variances when asked).
  void Predict(const std::vector<Point2d>& x, Eigen::VectorXd& mean_db, Eigen::VectorXd& variance_db2,
               Eigen::VectorXd* reading_variance_db2 = nullptr,
               VariancePrecision precision = VariancePrecision::kDouble) const;

  double MeanAt(const Point2d& x) const { return mean_.At(x); }  ///< The mean function alone.
  const MeanModel& mean() const { return mean_; }
  const Hyperparameters& hyperparameters() const { return hyper_; }
  const FitSummary& summary() const { return summary_; }
  const std::vector<Point2d>& inputs() const { return x_; }
  const Eigen::VectorXd& targets() const { return y_; }
  std::size_t size() const { return x_.size(); }

 private:
  GaussianProcess() = default;
  void Factorise();

  std::vector<Point2d> x_;
  Eigen::VectorXd y_;          ///< Readings.
  Eigen::VectorXd residual_;   ///< Readings minus the mean function.
  MeanModel mean_;
  Hyperparameters hyper_;
  FitSummary summary_;
  Eigen::MatrixXd factor_;     ///< L of K = L L^T in the lower triangle (the upper is K's).
  Eigen::VectorXd alpha_;      ///< K^-1 residual.
};

/// The log marginal likelihood of zero-mean `residual_db` at `x_m` under log hyperparameters
/// (log sigma_f, log l, log sigma_n), and its gradient with respect to them when `gradient` is
/// non-null. Returns -infinity when the kernel matrix cannot be factorised. Exposed for the
/// gradient check.
double LogMarginalLikelihood(const std::vector<Point2d>& x_m, const Eigen::VectorXd& residual_db,
                             const Eigen::Vector3d& log_hyper, Eigen::Vector3d* gradient);

/// The profile log marginal likelihood that FitParams::profile_signal optimises: over
/// phi = (log l, log(sigma_n / sigma_f)), at the sigma_f that maximises the likelihood for them
/// (returned in `signal_sigma_db` when non-null), and its gradient with respect to phi when
/// `gradient` is non-null. -infinity when the kernel matrix cannot be factorised. Exposed for the
/// gradient check.
double ProfileLogMarginalLikelihood(const std::vector<Point2d>& x_m, const Eigen::VectorXd& residual_db,
                                    const Eigen::Vector2d& phi, Eigen::Vector2d* gradient, double* signal_sigma_db);

}  // namespace auf::gp
