#include "auf/core/localization/particle_filter.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "auf/core/error.hpp"

namespace auf::localization {

void ParticleFilterParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("ParticleFilterParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(particles >= 10 && particles <= 1000000, "particles", particles, "must be in [10, 1e6]");
  require(speed_mps >= 0, "speed_mps", speed_mps, "must be >= 0");
  require(speed_sigma_mps >= 0, "speed_sigma_mps", speed_sigma_mps, "must be >= 0");
  require(heading_sigma_rad >= 0, "heading_sigma_rad", heading_sigma_rad, "must be >= 0");
  require(position_sigma_m >= 0, "position_sigma_m", position_sigma_m, "must be >= 0");
  require(temperature > 0, "temperature", temperature, "must be > 0");
  require(odometry_temperature > 0, "odometry_temperature", odometry_temperature, "must be > 0");
  require(knn_sigma_db > 0, "knn_sigma_db", knn_sigma_db, "must be > 0");
  require(lookup_radius_m > 0, "lookup_radius_m", lookup_radius_m, "must be > 0");
  require(lookup_cell_m > 0 && lookup_cell_m <= lookup_radius_m, "lookup_cell_m", lookup_cell_m, "must be in (0, lookup_radius_m]");
  require(resample_ess_fraction >= 0 && resample_ess_fraction <= 1, "resample_ess_fraction", resample_ess_fraction,
          "must be in [0, 1]");
  require(max_wall_retries >= 0, "max_wall_retries", max_wall_retries, "must be >= 0");
  require(initial_sigma_m >= 0, "initial_sigma_m", initial_sigma_m, "must be >= 0");
  require(injection_fraction >= 0 && injection_fraction < 1, "injection_fraction", injection_fraction, "must be in [0, 1)");
  require(odometry_sigma_fraction >= 0, "odometry_sigma_fraction", odometry_sigma_fraction, "must be >= 0");
  require(odometry_sigma_m >= 0, "odometry_sigma_m", odometry_sigma_m, "must be >= 0");
  require(odometry_heading_sigma_rad >= 0, "odometry_heading_sigma_rad", odometry_heading_sigma_rad, "must be >= 0");
}

ParticleFilter::ParticleFilter(const FingerprintLocalizer& localizer, const OccupancyGrid* walls,
                               const ParticleFilterParams& params)
    : localizer_(localizer), walls_(walls && !walls->empty() ? walls : nullptr), params_(params) {
  params.Validate();
  // The nearest grid point per lookup cell: each point claims the cells within the radius.
  const std::vector<Point2d>& points = localizer.points_m();
  Point2d lo = points.front(), hi = points.front();
  for (const Point2d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double reach = params.lookup_radius_m, cell = params.lookup_cell_m;
  lookup_origin_ = lo - Point2d(reach, reach);
  lookup_cols_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * reach) / cell)) + 1;
  lookup_rows_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * reach) / cell)) + 1;
  lookup_.assign(static_cast<std::size_t>(lookup_cols_) * static_cast<std::size_t>(lookup_rows_), -1);
  std::vector<double> best(lookup_.size(), std::numeric_limits<double>::infinity());
  const int r = static_cast<int>(std::ceil(reach / cell));
  for (std::size_t g = 0; g < points.size(); ++g) {
    const int c0 = static_cast<int>(std::floor((points[g].x() - lookup_origin_.x()) / cell));
    const int r0 = static_cast<int>(std::floor((points[g].y() - lookup_origin_.y()) / cell));
    for (int dr = -r; dr <= r; ++dr) {
      for (int dc = -r; dc <= r; ++dc) {
        const int c = c0 + dc, row = r0 + dr;
        if (c < 0 || row < 0 || c >= lookup_cols_ || row >= lookup_rows_) continue;
        const Point2d centre = lookup_origin_ + Point2d((c + 0.5) * cell, (row + 0.5) * cell);
        const double d = (centre - points[g]).norm();
        const std::size_t at = static_cast<std::size_t>(row) * static_cast<std::size_t>(lookup_cols_) + static_cast<std::size_t>(c);
        if (d <= reach && d < best[at]) {
          best[at] = d;
          lookup_[at] = static_cast<int>(g);
        }
      }
    }
  }
}

int ParticleFilter::NearestPoint(const Point2d& p) const {
  const int c = static_cast<int>(std::floor((p.x() - lookup_origin_.x()) / params_.lookup_cell_m));
  const int r = static_cast<int>(std::floor((p.y() - lookup_origin_.y()) / params_.lookup_cell_m));
  if (c < 0 || r < 0 || c >= lookup_cols_ || r >= lookup_rows_) return -1;
  return lookup_[static_cast<std::size_t>(r) * static_cast<std::size_t>(lookup_cols_) + static_cast<std::size_t>(c)];
}

bool ParticleFilter::MoveIsFree(const Point2d& a, const Point2d& b) const {
  if (!walls_) return true;
  const double step = 0.5 * walls_->resolution_m();
  const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int k = 0; k <= samples; ++k) {
    const auto cell = walls_->CellAt(a + (b - a) * (static_cast<double>(k) / samples));
    if (!cell || !walls_->IsFree(*cell)) return false;
  }
  return true;
}

std::vector<Point2d> ParticleFilter::Track(const std::vector<Observation>& walk, const std::vector<double>& t_s,
                                           PfLikelihood kind, Rng rng, const std::vector<Point2d>* displacement_m) const {
  if (walk.size() != t_s.size()) {
    throw InputError("<particle filter>", 0, "times", "= " + std::to_string(t_s.size()) + " for " + std::to_string(walk.size()) + " scans");
  }
  if (displacement_m) {
    if (displacement_m->size() != walk.size()) {
      throw InputError("<particle filter>", 0, "displacements",
                       "= " + std::to_string(displacement_m->size()) + " for " + std::to_string(walk.size()) + " scans");
    }
    for (std::size_t k = 1; k < displacement_m->size(); ++k) {
      if (!(*displacement_m)[k].allFinite()) {
        throw InputError("<particle filter>", 0, "displacement_m[" + std::to_string(k) + "]", "is not finite");
      }
    }
  }
  for (std::size_t k = 1; k < t_s.size(); ++k) {
    if (!(t_s[k] >= t_s[k - 1])) throw InputError("<particle filter>", 0, "t_s[" + std::to_string(k) + "]", "goes back in time");
  }
  std::vector<Point2d> out;
  if (walk.empty()) return out;
  // Per scan, the log-weight of each grid point, tempered.
  const double temperature = displacement_m ? params_.odometry_temperature : params_.temperature;
  const Eigen::MatrixXd score = [&] {
    if (kind == PfLikelihood::kBayes) return Eigen::MatrixXd(localizer_.BayesLogLikelihood(walk) / temperature);
    return Eigen::MatrixXd(localizer_.KnnSquaredDistance(walk) *
                           (-1.0 / (2 * params_.knn_sigma_db * params_.knn_sigma_db * temperature)));
  }();
  const std::vector<Point2d>& points = localizer_.points_m();
  const auto n = static_cast<std::size_t>(params_.particles);
  std::vector<Point2d> particle(n);
  std::vector<double> heading(n), log_w(n), w(n);
  auto normalise = [&]() {
    const double top = *std::max_element(log_w.begin(), log_w.end());
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += (w[i] = std::exp(log_w[i] - top));
    for (double& x : w) x /= sum;
  };
  auto estimate = [&]() {
    Point2d mean = Point2d::Zero();
    for (std::size_t i = 0; i < n; ++i) mean += w[i] * particle[i];
    return mean;
  };
  auto weigh = [&](std::size_t k) {
    const double worst = score.row(static_cast<Eigen::Index>(k)).minCoeff();
    for (std::size_t i = 0; i < n; ++i) {
      const int g = NearestPoint(particle[i]);
      log_w[i] += g >= 0 ? score(static_cast<Eigen::Index>(k), g) : worst;
    }
    normalise();
  };

  // Particles [from, to) drawn from scan k's posterior over the grid points.
  std::vector<double> cumulative(points.size());
  auto draw_from_scan = [&](std::size_t k, std::size_t from, std::size_t to) {
    const Eigen::RowVectorXd s = score.row(static_cast<Eigen::Index>(k));
    const double top = s.maxCoeff();
    double total = 0;
    for (std::size_t g = 0; g < points.size(); ++g) cumulative[g] = (total += std::exp(s(static_cast<Eigen::Index>(g)) - top));
    for (std::size_t i = from; i < to; ++i) {
      const double u = rng.Uniform01() * total;
      const auto g = static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
      const Point2d at = points[std::min(g, points.size() - 1)];
      particle[i] = at + Point2d(rng.Normal(0, params_.initial_sigma_m), rng.Normal(0, params_.initial_sigma_m));
      if (!MoveIsFree(at, particle[i])) particle[i] = at;
      // Without odometry a walking direction; with it, the odometry's heading error (none yet).
      heading[i] = displacement_m ? 0.0 : rng.Uniform(-M_PI, M_PI);
    }
  };
  draw_from_scan(0, 0, n);
  std::fill(log_w.begin(), log_w.end(), 0.0);
  normalise();
  out.push_back(estimate());
  const auto injected = static_cast<std::size_t>(std::floor(params_.injection_fraction * static_cast<double>(n)));
  std::vector<Point2d> resampled(n);
  std::vector<double> resampled_heading(n);
  for (std::size_t k = 1; k < walk.size(); ++k) {
    const double dt = t_s[k] - t_s[k - 1];
    std::size_t alive = 0;
    for (std::size_t i = 0; i < n; ++i) {
      bool moved = false;
      for (int attempt = 0; attempt <= params_.max_wall_retries && !moved; ++attempt) {
        double h = 0;
        Point2d to;
        if (displacement_m) {
          // heading[] holds the particle's odometry heading error here.
          h = heading[i] + rng.Normal(0, params_.odometry_heading_sigma_rad);
          const Point2d& d = (*displacement_m)[k];
          const double sigma = params_.odometry_sigma_fraction * d.norm() + params_.odometry_sigma_m;
          to = particle[i] + Eigen::Rotation2Dd(h) * d + Point2d(rng.Normal(0, sigma), rng.Normal(0, sigma));
        } else {
          h = heading[i] + rng.Normal(0, params_.heading_sigma_rad);
          const double v = std::max(0.0, rng.Normal(params_.speed_mps, params_.speed_sigma_mps));
          to = particle[i] + v * dt * Point2d(std::cos(h), std::sin(h)) +
               Point2d(rng.Normal(0, params_.position_sigma_m), rng.Normal(0, params_.position_sigma_m));
        }
        if (MoveIsFree(particle[i], to)) {
          particle[i] = to;
          heading[i] = h;
          moved = true;
        }
      }
      // A particle that only walks through walls is not a pedestrian's position: it dies (a
      // retry is a fresh draw of the same motion model, so survivors are unbiased).
      if (!moved) log_w[i] = -std::numeric_limits<double>::infinity();
      alive += moved;
    }
    if (alive == 0) std::fill(log_w.begin(), log_w.end(), 0.0);  // all blocked: keep them all
    weigh(k);
    out.push_back(estimate());
    double ess_inverse = 0;
    for (const double x : w) ess_inverse += x * x;
    if (1.0 / ess_inverse < params_.resample_ess_fraction * static_cast<double>(n)) {
      // Low-variance resampling: one uniform offset, n equally spaced pointers.
      const double step = 1.0 / static_cast<double>(n);
      double u = rng.Uniform01() * step, mass = w[0];
      std::size_t j = 0;
      for (std::size_t i = 0; i < n; ++i) {
        while (u > mass && j + 1 < n) mass += w[++j];
        resampled[i] = particle[j];
        resampled_heading[i] = heading[j];
        u += step;
      }
      particle.swap(resampled);
      heading.swap(resampled_heading);
      // The resampled set is in no particular order of position: replace its first particles.
      draw_from_scan(k, 0, injected);
      std::fill(log_w.begin(), log_w.end(), 0.0);
      std::fill(w.begin(), w.end(), step);
    }
  }
  return out;
}

}  // namespace auf::localization
