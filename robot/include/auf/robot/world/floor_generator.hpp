#pragma once
/// \file
/// Procedural floors for simulated scenarios: walls with materials, doors, rooms, obstacles, and
/// the rasterised ground-truth occupancy grid. Two layouts mirror the AuF paper's floors:
/// `corridors` (four long north-south corridors joined by three cross corridors, two rows of
/// offices between each pair, one concrete service core) and `square` (offices around a ring
/// corridor and a large open square with pillars and glass fronts).

#include "auf/core/rng.hpp"
#include "auf/core/scenario.hpp"
#include "auf/core/types/floor_plan.hpp"

namespace auf::robot {

/// Construction dimensions. Defaults are typical of European office buildings.
struct FloorGeneratorParams {
  double corridor_width_m = 2.4;        ///< Clear corridor width. Range [1.5, 4].
  double office_min_width_m = 3.2;      ///< Narrowest office along its corridor. Range [2.5, 10].
  double office_max_width_m = 6.4;      ///< Widest office. >= office_min_width_m.
  double door_width_m = 1.0;            ///< Office door opening. Range [0.8, 2].
  double outer_wall_thickness_m = 0.30; ///< Concrete facade.
  double concrete_wall_thickness_m = 0.20;  ///< Load-bearing inner walls and cores.
  double drywall_thickness_m = 0.12;    ///< Office partitions and corridor walls.
  double glass_thickness_m = 0.08;      ///< Glazed fronts of the square.
  double map_margin_m = 1.0;            ///< Unknown border around the building in the map.
  double square_pillar_spacing_m = 8.0; ///< Pillar grid in the open square.
  double pillar_size_m = 0.6;           ///< Square pillar edge.
  void Validate() const;                ///< Throws ConfigError naming the field.
};

/// Generates one floor. \pre spec.layout is corridors or square; spec validated.
/// The map frame has its origin at the building's south-west outer corner.
/// \throws ConfigError if the building is too small for the layout.
FloorPlan GenerateFloorPlan(const FloorSpec& spec, const FloorGeneratorParams& params, Rng& rng);

/// Rasterises a plan: building interior free, walls and obstacles occupied, the margin
/// unknown. Cell (0,0) lies at (-margin, -margin).
OccupancyGrid RasterizeFloorPlan(const FloorPlan& plan, double resolution_m, double margin_m);

}  // namespace auf::robot
