// The initialization figures (paper Fig. 2 a-f) from a run's floors/ layers: the occupancy grid,
// the inflated map, the free-space image and the zones after grouping, ripple removal and the
// final merge.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "auf/core/io/map_io.hpp"
#include "auf/core/io/raster_image_io.hpp"
#include "auf/render/map_view.hpp"
#include "report_parts.hpp"

namespace auf::reports::detail {

namespace {

namespace fs = std::filesystem;

constexpr int kWidthPx = 520;

GridGeometry GeometryOf(const OccupancyGrid& map) {
  return {map.width_cells(), map.height_cells(), map.resolution_m(), map.origin().position_m};
}

int Distinct(const RegionLabels& labels) {
  std::set<std::int32_t> ids(labels.labels.begin(), labels.labels.end());
  ids.erase(0);
  return static_cast<int>(ids.size());
}

render::Image MapOnly(const std::string& title, const OccupancyGrid& map) {
  render::MapViewSpec spec;
  spec.title = title;
  spec.map = &map;
  spec.width_px = kWidthPx;
  return render::RenderMapView(spec);
}

render::Image Regions(const std::string& title, const OccupancyGrid& map, const RegionLabels& labels) {
  render::MapViewSpec spec;
  spec.title = title;
  spec.map = &map;
  spec.width_px = kWidthPx;
  spec.regions = render::MapRegions{&labels, 0.65, true};
  return render::RenderMapView(spec);
}

}  // namespace

void AddInitializationFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink) {
  std::vector<Panel> raw, inflated, free_space, grouped, ripples, final_regions;
  for (const StoredFloor& floor : floors) {
    if (floor.map.empty()) continue;
    const fs::path dir = run.dir / "floors";
    const std::string& name = floor.name;
    raw.push_back({name + " occupancy grid", "map-raw-" + name, MapOnly(name + ": occupancy grid", floor.map), std::nullopt});
    if (!fs::exists(dir / (name + "_inflated.yaml"))) continue;
    const OccupancyGrid reduced = ReadRosMap(dir / (name + "_inflated.yaml"));
    inflated.push_back({name + " inflated", "map-inflated-" + name,
                        MapOnly(name + ": free space of the robot's centre", reduced), std::nullopt});
    const GridGeometry geometry = GeometryOf(floor.map);
    const RegionLabels millimetres = ReadLabelPng(dir / (name + "_free_space_mm.png"), geometry);
    ScalarField field;
    field.geometry = geometry;
    field.values.resize(millimetres.labels.size());
    double top = 0;
    for (std::size_t i = 0; i < field.values.size(); ++i) {
      const std::int32_t mm = millimetres.labels[i];
      field.values[i] = mm > 0 ? mm / 1000.0 : std::numeric_limits<double>::quiet_NaN();
      if (mm > 0) top = std::max(top, mm / 1000.0);
    }
    render::MapViewSpec spec;
    spec.title = name + ": free-space image";
    spec.map = &floor.map;
    spec.width_px = kWidthPx;
    spec.field = render::MapField{&field, render::ColorMapKind::kViridis, 0.0, std::max(0.5, std::ceil(top * 2) / 2),
                                  "inscribed radius [m]", 1.0};
    free_space.push_back({name + " free-space image", "free-space-" + name, render::RenderMapView(spec), std::nullopt});
    const RegionLabels g = ReadLabelPng(dir / (name + "_regions_grouped.png"), geometry);
    const RegionLabels r = ReadLabelPng(dir / (name + "_regions_ripples.png"), geometry);
    const RegionLabels f = ReadLabelPng(dir / (name + "_regions_final.png"), geometry);
    grouped.push_back({name + " zones", "regions-grouped-" + name,
                       Regions(name + ": " + std::to_string(Distinct(g)) + " zones of equal value", floor.map, g), std::nullopt});
    ripples.push_back({name + " after ripple removal", "regions-ripples-" + name,
                       Regions(name + ": " + std::to_string(Distinct(r)) + " zones after ripple removal", floor.map, r),
                       std::nullopt});
    final_regions.push_back({name + " regions", "regions-final-" + name,
                             Regions(name + ": " + std::to_string(Distinct(f)) + " regions", floor.map, f), std::nullopt});
  }
  sink.Add("map-raw", raw,
           run.manifest.value("job", "") == "scenario"
               ? "Simulated floors: the ground-truth raster (laser map discovery is measured separately, see the metrics "
                 "discovery.*, and does not feed this run yet)."
               : "");
  sink.Add("map-inflated", inflated);
  sink.Add("free-space", free_space);
  sink.Add("regions-grouped", grouped);
  sink.Add("regions-ripples", ripples);
  sink.Add("regions-final", final_regions);
}

}  // namespace auf::reports::detail
