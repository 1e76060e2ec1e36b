#include "auf/robot/world/ap_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "auf/core/error.hpp"
#include "auf/robot/world/floor_generator.hpp"

namespace auf::robot {

void ApPlacementParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("ApPlacementParams.") + field + " = " +
                               std::to_string(value) + ": " + rule);
  };
  require(mount_height_m > 0.0 && mount_height_m <= 10.0, "mount_height_m", mount_height_m, "must be in (0, 10]");
  require(candidate_step_m >= 0.25 && candidate_step_m <= 5.0, "candidate_step_m", candidate_step_m, "must be in [0.25, 5]");
  require(coverage_step_m >= 0.5 && coverage_step_m <= 5.0, "coverage_step_m", coverage_step_m, "must be in [0.5, 5]");
  require(jitter_m >= 0.0 && jitter_m <= 2.0, "jitter_m", jitter_m, "must be in [0, 2]");
  require(oui <= 0xffffff, "oui", oui, "must fit in 24 bits");
  require(bssid_5g_offset >= 1 && bssid_5g_offset < 0x20, "bssid_5g_offset", bssid_5g_offset, "must be in [1, 31]");
}

namespace {
struct Candidate {
  Point2d point;
  const Room* room;
};

std::vector<Point2d> GridPoints(const Room& room, double step) {
  std::vector<Point2d> points;
  const Point2d size = room.max_m - room.min_m;
  const int nx = std::max(1, static_cast<int>(std::floor(size.x() / step)));
  const int ny = std::max(1, static_cast<int>(std::floor(size.y() / step)));
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      points.emplace_back(room.min_m.x() + (i + 0.5) * size.x() / nx,
                          room.min_m.y() + (j + 0.5) * size.y() / ny);
    }
  }
  return points;
}
}  // namespace

ApTable PlaceAccessPoints(const FloorPlan& plan, int count, int floor_index,
                          const ApPlacementParams& params, Rng& rng) {
  params.Validate();
  AUF_CHECK(count >= 1) << "count = " << count;
  std::vector<Candidate> candidates;
  std::vector<Point2d> coverage;
  for (const Room& room : plan.rooms) {
    if (room.kind == "core") continue;
    for (const Point2d& p : GridPoints(room, params.coverage_step_m)) coverage.push_back(p);
    if (room.kind != "corridor" && room.kind != "square") continue;
    for (const Point2d& p : GridPoints(room, params.candidate_step_m)) candidates.push_back({p, &room});
  }
  if (candidates.empty()) {
    throw PlanningError("floor '" + plan.name + "': no corridor or open area to mount APs in");
  }
  // Greedy placement minimising the mean squared distance from the floor to its nearest AP:
  // spreads APs evenly over the floor, as a coverage-driven installer would.
  std::vector<double> nearest_m2(coverage.size(), std::numeric_limits<double>::infinity());
  std::vector<std::size_t> chosen;
  for (int k = 0; k < count; ++k) {
    double best_cost = std::numeric_limits<double>::infinity();
    std::size_t best = 0;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (std::find(chosen.begin(), chosen.end(), c) != chosen.end()) continue;
      double cost = 0.0;
      for (std::size_t i = 0; i < coverage.size(); ++i) {
        cost += std::min(nearest_m2[i], (coverage[i] - candidates[c].point).squaredNorm());
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = c;
      }
    }
    chosen.push_back(best);
    for (std::size_t i = 0; i < coverage.size(); ++i) {
      nearest_m2[i] = std::min(nearest_m2[i], (coverage[i] - candidates[best].point).squaredNorm());
    }
  }

  ApTable table;
  std::set<std::uint32_t> used_suffixes;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const Candidate& c = candidates[chosen[k]];
    // Jitter inside the mount room, keeping 0.3 m from its walls.
    const Point2d lo = c.room->min_m + Point2d(0.3, 0.3), hi = c.room->max_m - Point2d(0.3, 0.3);
    Point2d position = c.point + Point2d(rng.Uniform(-params.jitter_m, params.jitter_m),
                                         rng.Uniform(-params.jitter_m, params.jitter_m));
    position = position.cwiseMax(lo).cwiseMin(hi);
    std::uint32_t suffix = 0;
    do {
      // Octet 4 random, octet 5 a multiple of 0x20 so that the 5 GHz offset stays in the octet.
      suffix = static_cast<std::uint32_t>(rng.UniformInt(0, 255) << 8 | rng.UniformInt(0, 7) << 5);
    } while (!used_suffixes.insert(suffix).second);
    const std::uint64_t base = static_cast<std::uint64_t>(params.oui) << 24 |
                               static_cast<std::uint64_t>(0x20 + (floor_index & 0x1f)) << 16 | suffix;
    AccessPoint ap;
    ap.name = plan.name + (k + 1 < 10 ? "-AP0" : "-AP") + std::to_string(k + 1);
    ap.ssid = params.ssid;
    ap.bssid[BandIndex(Band::k2G4)] = Bssid(base);
    ap.bssid[BandIndex(Band::k5G)] = Bssid(base + static_cast<std::uint64_t>(params.bssid_5g_offset));
    ap.position_m = position;
    ap.height_m = params.mount_height_m;
    table.Add(std::move(ap));
  }
  return table;
}

Floor GenerateFloor(const FloorSpec& spec, int floor_index, Rng& rng,
                    const FloorGeneratorParams& generator, const ApPlacementParams& placement) {
  Rng plan_rng = rng.Fork("plan/" + spec.name);
  Rng ap_rng = rng.Fork("aps/" + spec.name);
  Floor floor;
  floor.plan = GenerateFloorPlan(spec, generator, plan_rng);
  floor.map = RasterizeFloorPlan(floor.plan, spec.resolution_m, generator.map_margin_m);
  floor.aps = PlaceAccessPoints(floor.plan, spec.access_points, floor_index, placement, ap_rng);
  return floor;
}

}  // namespace auf::robot
