#include "auf/robot/world/floor_generator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

namespace {

struct Rect {
  double x0, y0, x1, y1;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

enum class Side { kWest, kEast, kSouth, kNorth };

// An axis-aligned wall piece before merging: horizontal walls have constant y.
struct Edge {
  bool horizontal;
  double coord, lo, hi;
  WallMaterial material;
  double thickness_m;
};
struct DoorCut {
  bool horizontal;
  double coord, lo, hi;
};

int Priority(WallMaterial material) {
  switch (material) {
    case WallMaterial::kConcrete:
      return 3;
    case WallMaterial::kDrywall:
      return 2;
    case WallMaterial::kGlass:
      return 1;
  }
  return 0;
}

long long LineKey(double coord) { return std::llround(coord * 1000.0); }

class PlanBuilder {
 public:
  PlanBuilder(const FloorGeneratorParams& params, Rng& rng) : p_(params), rng_(rng) {}

  double Thickness(WallMaterial material) const {
    switch (material) {
      case WallMaterial::kConcrete:
        return p_.concrete_wall_thickness_m;
      case WallMaterial::kDrywall:
        return p_.drywall_thickness_m;
      case WallMaterial::kGlass:
        return p_.glass_thickness_m;
    }
    return p_.drywall_thickness_m;
  }

  void AddEdge(bool horizontal, double coord, double lo, double hi, WallMaterial material,
               double thickness_m) {
    edges_.push_back({horizontal, coord, std::min(lo, hi), std::max(lo, hi), material, thickness_m});
  }

  void AddSideWall(const Rect& r, Side side, WallMaterial material) {
    const double t = Thickness(material);
    switch (side) {
      case Side::kSouth:
        AddEdge(true, r.y0, r.x0, r.x1, material, t);
        break;
      case Side::kNorth:
        AddEdge(true, r.y1, r.x0, r.x1, material, t);
        break;
      case Side::kWest:
        AddEdge(false, r.x0, r.y0, r.y1, material, t);
        break;
      case Side::kEast:
        AddEdge(false, r.x1, r.y0, r.y1, material, t);
        break;
    }
  }

  void AddRoomWalls(const Rect& r, WallMaterial material) {
    for (Side side : {Side::kWest, Side::kEast, Side::kSouth, Side::kNorth}) {
      AddSideWall(r, side, material);
    }
  }

  /// A door on `side` of `r`, placed at random within [lo, hi] along the side.
  void AddDoor(const Rect& r, Side side, double lo, double hi, double width_m) {
    const bool horizontal = side == Side::kSouth || side == Side::kNorth;
    const double coord = side == Side::kSouth ? r.y0
                         : side == Side::kNorth ? r.y1
                         : side == Side::kWest  ? r.x0
                                                : r.x1;
    const double margin = 0.35;
    const double start_lo = lo + margin, start_hi = hi - margin - width_m;
    AUF_CHECK(start_hi >= start_lo) << "side too short for a door: [" << lo << ", " << hi << "]";
    const double start = rng_.Uniform(start_lo, start_hi);
    doors_.push_back({horizontal, coord, start, start + width_m});
    Door door;
    door.width_m = width_m;
    door.center_m = horizontal ? Point2d(start + width_m / 2, coord) : Point2d(coord, start + width_m / 2);
    door.yaw_rad = horizontal ? 0.0 : M_PI / 2;
    plan_.doors.push_back(door);
  }

  /// An opening spanning [lo, hi] of a line (connectors into the square, corridor mouths).
  void AddOpening(bool horizontal, double coord, double lo, double hi) {
    doors_.push_back({horizontal, coord, lo, hi});
    Door door;
    door.width_m = hi - lo;
    door.center_m = horizontal ? Point2d((lo + hi) / 2, coord) : Point2d(coord, (lo + hi) / 2);
    door.yaw_rad = horizontal ? 0.0 : M_PI / 2;
    plan_.doors.push_back(door);
  }

  void AddRoom(const Rect& r, const std::string& kind) {
    Room room;
    room.kind = kind;
    room.name = kind + "-" + std::to_string(++room_counter_[kind]);
    room.min_m = Point2d(r.x0, r.y0);
    room.max_m = Point2d(r.x1, r.y1);
    plan_.rooms.push_back(room);
  }

  /// Random cut positions splitting [lo, hi] into pieces of about [min, max] width.
  std::vector<double> Split(double lo, double hi) {
    const double length = hi - lo;
    const double mean = 0.5 * (p_.office_min_width_m + p_.office_max_width_m);
    const int n = std::max(1, static_cast<int>(std::lround(length / mean)));
    std::vector<double> widths(static_cast<std::size_t>(n));
    double sum = 0.0;
    for (double& w : widths) sum += (w = rng_.Uniform(p_.office_min_width_m, p_.office_max_width_m));
    std::vector<double> cuts = {lo};
    double at = lo;
    for (double w : widths) cuts.push_back(at += w * length / sum);
    cuts.back() = hi;
    return cuts;
  }

  /// A row of offices filling `row`, split along its long axis, each with a door on
  /// `door_side` restricted to [door_lo, door_hi] along that side.
  void AddOfficeRow(const Rect& row, Side door_side, double door_lo, double door_hi,
                    WallMaterial front_material = WallMaterial::kDrywall) {
    const bool along_x = door_side == Side::kSouth || door_side == Side::kNorth;
    // Cut within the span the door side can reach, then stretch the end offices to the row's
    // ends: corner offices get bigger instead of losing their door.
    const double row_lo = along_x ? row.x0 : row.y0, row_hi = along_x ? row.x1 : row.y1;
    std::vector<double> cuts = Split(std::max(row_lo, door_lo), std::min(row_hi, door_hi));
    cuts.front() = row_lo;
    cuts.back() = row_hi;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const Rect office = along_x ? Rect{cuts[i], row.y0, cuts[i + 1], row.y1}
                                  : Rect{row.x0, cuts[i], row.x1, cuts[i + 1]};
      for (Side side : {Side::kWest, Side::kEast, Side::kSouth, Side::kNorth}) {
        AddSideWall(office, side, side == door_side ? front_material : WallMaterial::kDrywall);
      }
      const double lo = std::max(along_x ? office.x0 : office.y0, door_lo);
      const double hi = std::min(along_x ? office.x1 : office.y1, door_hi);
      AddDoor(office, door_side, lo, hi, p_.door_width_m);
      AddRoom(office, "office");
    }
  }

  /// A closed concrete service core (stairs, lifts, shafts): solid in the map.
  void AddCore(const Rect& r) {
    AddRoomWalls(r, WallMaterial::kConcrete);
    plan_.obstacles_m.emplace_back(Point2d(r.x0, r.y0), Point2d(r.x1, r.y1));
    AddRoom(r, "core");
  }

  void AddOuterWalls(double width_m, double height_m) {
    const double t = p_.outer_wall_thickness_m;
    AddEdge(true, 0.0, 0.0, width_m, WallMaterial::kConcrete, t);
    AddEdge(true, height_m, 0.0, width_m, WallMaterial::kConcrete, t);
    AddEdge(false, 0.0, 0.0, height_m, WallMaterial::kConcrete, t);
    AddEdge(false, width_m, 0.0, height_m, WallMaterial::kConcrete, t);
  }

  FloorPlan Finish(std::string name, double width_m, double height_m) {
    plan_.name = std::move(name);
    plan_.width_m = width_m;
    plan_.height_m = height_m;
    MergeWalls();
    return std::move(plan_);
  }

  FloorPlan& plan() { return plan_; }

 private:
  // Each physical wall once: collinear pieces are merged per line, the strongest material wins
  // where they overlap, and door openings are cut out.
  void MergeWalls() {
    std::map<std::pair<bool, long long>, std::vector<const Edge*>> lines;
    for (const Edge& e : edges_) lines[{e.horizontal, LineKey(e.coord)}].push_back(&e);
    for (const auto& [key, edges] : lines) {
      std::set<double> points;
      for (const Edge* e : edges) {
        points.insert(e->lo);
        points.insert(e->hi);
      }
      std::vector<const DoorCut*> cuts;
      for (const DoorCut& d : doors_) {
        if (d.horizontal == key.first && LineKey(d.coord) == key.second) {
          cuts.push_back(&d);
          points.insert(d.lo);
          points.insert(d.hi);
        }
      }
      const std::vector<double> xs(points.begin(), points.end());
      std::optional<WallSegment> open;
      auto flush = [&]() {
        if (open) plan_.walls.push_back(*open);
        open.reset();
      };
      for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
        const double lo = xs[i], hi = xs[i + 1], mid = 0.5 * (lo + hi);
        if (hi - lo < 1e-9) continue;
        bool in_door = false;
        for (const DoorCut* d : cuts) in_door = in_door || (mid > d->lo && mid < d->hi);
        const Edge* best = nullptr;
        for (const Edge* e : edges) {
          if (mid > e->lo && mid < e->hi &&
              (!best || Priority(e->material) > Priority(best->material) ||
               (Priority(e->material) == Priority(best->material) &&
                e->thickness_m > best->thickness_m))) {
            best = e;
          }
        }
        if (in_door || !best) {
          flush();
          continue;
        }
        const double coord = best->coord;
        const Point2d a = key.first ? Point2d(lo, coord) : Point2d(coord, lo);
        const Point2d b = key.first ? Point2d(hi, coord) : Point2d(coord, hi);
        if (open && open->material == best->material && open->thickness_m == best->thickness_m) {
          open->b_m = b;
        } else {
          flush();
          open = WallSegment{a, b, best->thickness_m, best->material};
        }
      }
      flush();
    }
  }

  const FloorGeneratorParams& p_;
  Rng& rng_;
  FloorPlan plan_;
  std::vector<Edge> edges_;
  std::vector<DoorCut> doors_;
  std::map<std::string, int> room_counter_;
};

// Four walls of offices around the building, doors towards the ring of corridors inside them.
void AddPerimeterOffices(PlanBuilder& b, double w, double h, double depth, double cw) {
  b.AddOfficeRow({0, 0, w, depth}, Side::kNorth, depth, w - depth);
  b.AddOfficeRow({0, h - depth, w, h}, Side::kSouth, depth, w - depth);
  b.AddOfficeRow({0, depth, depth, h - depth}, Side::kEast, depth + cw, h - depth - cw);
  b.AddOfficeRow({w - depth, depth, w, h - depth}, Side::kWest, depth + cw, h - depth - cw);
}

FloorPlan Corridors(const FloorSpec& spec, const FloorGeneratorParams& p, Rng& rng) {
  PlanBuilder b(p, rng);
  const double w = spec.width_m, h = spec.height_m, cw = p.corridor_width_m;
  const double depth = 8.0;  // perimeter offices
  const double block_target = 14.8;
  const int blocks = std::max(1, static_cast<int>(std::lround((w - 2 * depth - cw) / (block_target + cw))));
  const double block = (w - 2 * depth - (blocks + 1) * cw) / blocks;
  const double inner_length = h - 2 * depth - 2 * cw;
  const int halves = std::max(1, static_cast<int>(std::lround(inner_length / (35.0 + cw))));
  const double half = (inner_length - (halves - 1) * cw) / halves;
  if (block < 2 * p.office_min_width_m || half < 2 * p.office_max_width_m) {
    throw ConfigError("floor '" + spec.name + "': " + std::to_string(spec.width_m) + " x " +
                      std::to_string(spec.height_m) + " m is too small for the corridors layout");
  }
  b.AddOuterWalls(w, h);
  AddPerimeterOffices(b, w, h, depth, cw);
  // Corridors, as rooms (their walls are the offices' walls).
  for (int j = 0; j <= blocks; ++j) {
    const double x0 = depth + j * (block + cw);
    b.AddRoom({x0, depth, x0 + cw, h - depth}, "corridor");
  }
  b.AddRoom({depth + cw, depth, w - depth - cw, depth + cw}, "corridor");
  b.AddRoom({depth + cw, h - depth - cw, w - depth - cw, h - depth}, "corridor");
  for (int i = 1; i < halves; ++i) {
    const double y0 = depth + cw + i * half + (i - 1) * cw;
    b.AddRoom({depth + cw, y0, w - depth - cw, y0 + cw}, "corridor");
  }
  // One service core, in a block-half chosen by the seed.
  const int core_block = static_cast<int>(rng.UniformInt(0, blocks - 1));
  const int core_half = static_cast<int>(rng.UniformInt(0, halves - 1));
  for (int j = 0; j < blocks; ++j) {
    const double x0 = depth + cw + j * (block + cw), x1 = x0 + block, xm = x0 + block / 2;
    for (int i = 0; i < halves; ++i) {
      const double y0 = depth + cw + i * (half + cw), y1 = y0 + half;
      // The spine between the two office rows is load-bearing.
      b.AddEdge(false, xm, y0, y1, WallMaterial::kConcrete, p.concrete_wall_thickness_m);
      std::vector<std::pair<double, double>> spans = {{y0, y1}};
      if (j == core_block && i == core_half) {
        const double core_length = 8.0;
        const double c0 = y0 + rng.Uniform(0.3, 0.7) * (half - core_length);
        b.AddCore({x0, c0, x1, c0 + core_length});
        spans = {{y0, c0}, {c0 + core_length, y1}};
      }
      for (const auto& [s0, s1] : spans) {
        if (s1 - s0 < p.office_min_width_m) continue;
        b.AddOfficeRow({x0, s0, xm, s1}, Side::kWest, s0, s1);
        b.AddOfficeRow({xm, s0, x1, s1}, Side::kEast, s0, s1);
      }
    }
  }
  return b.Finish(spec.name, w, h);
}

FloorPlan Square(const FloorSpec& spec, const FloorGeneratorParams& p, Rng& rng) {
  PlanBuilder b(p, rng);
  const double w = spec.width_m, h = spec.height_m, cw = p.corridor_width_m;
  const double depth = 8.0;
  const Rect inner{depth + cw, depth + cw, w - depth - cw, h - depth - cw};
  const double side_band = 7.6;  // offices between the ring corridor and the square, east/west
  const double q_width = inner.width() - 2 * side_band;
  const double q_height = std::min(q_width, inner.height() - 4 * p.office_max_width_m);
  if (q_width < 12.0 || q_height < 12.0) {
    throw ConfigError("floor '" + spec.name + "': " + std::to_string(spec.width_m) + " x " +
                      std::to_string(spec.height_m) + " m is too small for the square layout");
  }
  const double cy = 0.5 * (inner.y0 + inner.y1), cx = 0.5 * (inner.x0 + inner.x1);
  const Rect square{inner.x0 + side_band, cy - q_height / 2, inner.x1 - side_band, cy + q_height / 2};
  b.AddOuterWalls(w, h);
  AddPerimeterOffices(b, w, h, depth, cw);
  b.AddRoom({depth, depth, depth + cw, h - depth}, "corridor");
  b.AddRoom({w - depth - cw, depth, w - depth, h - depth}, "corridor");
  b.AddRoom({depth + cw, depth, w - depth - cw, depth + cw}, "corridor");
  b.AddRoom({depth + cw, h - depth - cw, w - depth - cw, h - depth}, "corridor");
  b.AddRoom(square, "square");

  // Connectors from the ring corridor into the square, one per side.
  const double c0x = cx - cw / 2, c1x = cx + cw / 2, c0y = cy - cw / 2, c1y = cy + cw / 2;
  b.AddRoom({inner.x0, c0y, square.x0, c1y}, "corridor");
  b.AddRoom({square.x1, c0y, inner.x1, c1y}, "corridor");
  b.AddRoom({c0x, inner.y0, c1x, square.y0}, "corridor");
  b.AddRoom({c0x, square.y1, c1x, inner.y1}, "corridor");

  // East and west bands: one row facing the ring corridor, split by the connector.
  const int core_part = static_cast<int>(rng.UniformInt(0, 1));
  for (int part = 0; part < 2; ++part) {
    const double s0 = part == 0 ? inner.y0 : c1y, s1 = part == 0 ? c0y : inner.y1;
    if (part == core_part) {
      // A service core at the outer end of the west band.
      const double core_length = 8.0;
      const double k0 = part == 0 ? s0 : s1 - core_length;
      b.AddCore({inner.x0, k0, square.x0, k0 + core_length});
      b.AddOfficeRow({inner.x0, part == 0 ? k0 + core_length : s0, square.x0,
                      part == 0 ? s1 : k0},
                     Side::kWest, s0, s1);
    } else {
      b.AddOfficeRow({inner.x0, s0, square.x0, s1}, Side::kWest, s0, s1);
    }
    b.AddOfficeRow({square.x1, s0, inner.x1, s1}, Side::kEast, s0, s1);
  }
  // North and south bands: an outer row facing the ring corridor and an inner row facing the
  // square through a glass front.
  for (int part = 0; part < 2; ++part) {
    const double x0 = part == 0 ? square.x0 : c1x, x1 = part == 0 ? c0x : square.x1;
    const double south_mid = 0.5 * (inner.y0 + square.y0), north_mid = 0.5 * (square.y1 + inner.y1);
    b.AddOfficeRow({x0, inner.y0, x1, south_mid}, Side::kSouth, x0, x1);
    b.AddOfficeRow({x0, south_mid, x1, square.y0}, Side::kNorth, x0, x1, WallMaterial::kGlass);
    b.AddOfficeRow({x0, square.y1, x1, north_mid}, Side::kSouth, x0, x1, WallMaterial::kGlass);
    b.AddOfficeRow({x0, north_mid, x1, inner.y1}, Side::kNorth, x0, x1);
  }
  // The square's east and west edges: openings where the connectors arrive.
  b.AddOpening(false, square.x0, c0y, c1y);
  b.AddOpening(false, square.x1, c0y, c1y);
  b.AddOpening(true, square.y0, c0x, c1x);
  b.AddOpening(true, square.y1, c0x, c1x);
  b.AddOpening(false, inner.x0, c0y, c1y);
  b.AddOpening(false, inner.x1, c0y, c1y);
  b.AddOpening(true, inner.y0, c0x, c1x);
  b.AddOpening(true, inner.y1, c0x, c1x);
  // Pillars on a regular grid inside the square.
  const double step = p.square_pillar_spacing_m, half_pillar = p.pillar_size_m / 2;
  const int nx = std::max(1, static_cast<int>(std::floor(square.width() / step)));
  const int ny = std::max(1, static_cast<int>(std::floor(square.height() / step)));
  for (int i = 1; i < nx; ++i) {
    for (int j = 1; j < ny; ++j) {
      const double px = square.x0 + i * square.width() / nx, py = square.y0 + j * square.height() / ny;
      b.plan().obstacles_m.emplace_back(Point2d(px - half_pillar, py - half_pillar),
                                        Point2d(px + half_pillar, py + half_pillar));
    }
  }
  return b.Finish(spec.name, w, h);
}

}  // namespace

void FloorGeneratorParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("FloorGeneratorParams.") + field + " = " +
                               std::to_string(value) + ": " + rule);
  };
  require(corridor_width_m >= 1.5 && corridor_width_m <= 4.0, "corridor_width_m", corridor_width_m, "must be in [1.5, 4]");
  require(office_min_width_m >= 2.5 && office_min_width_m <= 10.0, "office_min_width_m", office_min_width_m, "must be in [2.5, 10]");
  require(office_max_width_m >= office_min_width_m, "office_max_width_m", office_max_width_m, "must be >= office_min_width_m");
  require(door_width_m >= 0.8 && door_width_m <= 2.0, "door_width_m", door_width_m, "must be in [0.8, 2]");
  require(door_width_m + 0.7 <= office_min_width_m, "door_width_m", door_width_m, "must leave 0.35 m each side in the narrowest office");
  for (double t : {outer_wall_thickness_m, concrete_wall_thickness_m, drywall_thickness_m, glass_thickness_m}) {
    require(t > 0.0 && t <= 1.0, "wall thickness", t, "must be in (0, 1] m");
  }
  require(map_margin_m >= 0.0 && map_margin_m <= 10.0, "map_margin_m", map_margin_m, "must be in [0, 10]");
  require(square_pillar_spacing_m >= 2.0, "square_pillar_spacing_m", square_pillar_spacing_m, "must be >= 2");
  require(pillar_size_m > 0.0 && pillar_size_m <= 2.0, "pillar_size_m", pillar_size_m, "must be in (0, 2]");
}

FloorPlan GenerateFloorPlan(const FloorSpec& spec, const FloorGeneratorParams& params, Rng& rng) {
  params.Validate();
  switch (spec.layout) {
    case FloorLayout::kCorridors:
      return Corridors(spec, params, rng);
    case FloorLayout::kSquare:
      return Square(spec, params, rng);
    case FloorLayout::kMap:
      break;
  }
  throw ConfigError("floor '" + spec.name + "': layout 'map' is loaded, not generated");
}

OccupancyGrid RasterizeFloorPlan(const FloorPlan& plan, double resolution_m, double margin_m) {
  const int width = static_cast<int>(std::ceil((plan.width_m + 2 * margin_m) / resolution_m));
  const int height = static_cast<int>(std::ceil((plan.height_m + 2 * margin_m) / resolution_m));
  Pose2d origin;
  origin.position_m = Point2d(-margin_m, -margin_m);
  OccupancyGrid grid(width, height, resolution_m, origin, OccupancyGrid::kUnknown);
  // Fills cells whose centre lies in [x0, x1) x [y0, y1).
  auto fill = [&](double x0, double y0, double x1, double y1, std::int8_t value) {
    const int c0 = std::max(0, static_cast<int>(std::ceil((x0 + margin_m) / resolution_m - 0.5)));
    const int c1 = std::min(width, static_cast<int>(std::ceil((x1 + margin_m) / resolution_m - 0.5)));
    const int r0 = std::max(0, static_cast<int>(std::ceil((y0 + margin_m) / resolution_m - 0.5)));
    const int r1 = std::min(height, static_cast<int>(std::ceil((y1 + margin_m) / resolution_m - 0.5)));
    for (int r = r0; r < r1; ++r) {
      for (int c = c0; c < c1; ++c) grid.at({c, r}) = value;
    }
  };
  fill(0, 0, plan.width_m, plan.height_m, OccupancyGrid::kFree);
  for (const WallSegment& wall : plan.walls) {
    const double t = wall.thickness_m / 2;
    fill(std::min(wall.a_m.x(), wall.b_m.x()) - t, std::min(wall.a_m.y(), wall.b_m.y()) - t,
         std::max(wall.a_m.x(), wall.b_m.x()) + t, std::max(wall.a_m.y(), wall.b_m.y()) + t,
         OccupancyGrid::kOccupied);
  }
  for (const auto& [lo, hi] : plan.obstacles_m) {
    fill(lo.x(), lo.y(), hi.x(), hi.y(), OccupancyGrid::kOccupied);
  }
  return grid;
}

}  // namespace auf::robot
