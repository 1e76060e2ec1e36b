// The initialization figures (paper Fig. 2 a-h) from a run's floors/ layers: the occupancy grid,
// the inflated map, the free-space image, the zones after grouping, ripple removal and the final
// merge, and the survey plan (region axes, survey grid, survey path).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <set>

#include "auf/core/error.hpp"
#include "auf/core/io/coverage_path_json.hpp"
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
  bool discovered_any = false;
  for (const StoredFloor& floor : floors) {
    if (floor.map.empty()) continue;
    const fs::path dir = run.dir / "floors";
    const std::string& name = floor.name;
    raw.push_back({name + " occupancy grid", "map-raw-" + name, MapOnly(name + ": occupancy grid", floor.map), std::nullopt});
    if (fs::exists(dir / (name + "_discovered.yaml"))) {
      const OccupancyGrid discovered = ReadRosMap(dir / (name + "_discovered.yaml"));
      const auto free_right = run.metrics.Get("discovery." + name + ".free_cell_accuracy");
      const auto walls_right = run.metrics.Get("discovery." + name + ".wall_cell_accuracy");
      // The walls after the path's rigid alignment to the truth too, where the run has them (the
      // panel's label names the laser map, so the title can drop it for room).
      const auto aligned = run.metrics.Get("discovery." + name + ".aligned_wall_cell_accuracy");
      std::ostringstream title;
      title << name << (aligned ? "" : " laser map");
      if (free_right && walls_right) {
        title << std::fixed << std::setprecision(1) << ": free " << 100 * *free_right << " %, walls "
              << 100 * *walls_right << (aligned ? " %" : " % right");
        if (aligned) title << " (aligned " << 100 * *aligned << " %)";
      }
      raw.push_back({name + " laser map", "map-discovered-" + name, MapOnly(title.str(), discovered), std::nullopt});
      discovered_any = true;
    }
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
    // Zone ids of the grouping stage are folded into 16 bits in the file: the counts come from the
    // run's metrics where it has them.
    auto count = [&](const char* key, const RegionLabels& labels) {
      const auto stored = run.metrics.Get("segmentation." + name + "." + key);
      return std::to_string(stored ? static_cast<long long>(std::llround(*stored)) : static_cast<long long>(Distinct(labels)));
    };
    grouped.push_back({name + " zones", "regions-grouped-" + name,
                       Regions(name + ": " + count("zones_grouped", g) + " zones of equal value", floor.map, g), std::nullopt});
    ripples.push_back({name + " after ripple removal", "regions-ripples-" + name,
                       Regions(name + ": " + count("zones_after_ripples", r) + " zones after ripple removal", floor.map, r),
                       std::nullopt});
    final_regions.push_back({name + " regions", "regions-final-" + name,
                             Regions(name + ": " + std::to_string(Distinct(f)) + " regions", floor.map, f), std::nullopt});
  }
  sink.Add("map-raw", raw,
           run.manifest.value("job", "") == "scenario"
               ? (discovered_any
                      ? "Simulated floors: the ground-truth raster, and the grid the robot built by frontier exploration "
                        "with scan-to-map matching and a pose graph, its headings held by the walls along the floor's two "
                        "axes where it has them (walls right = within one cell of the truth; "
                        "aligned = after the rigid motion that best maps the robot's path onto the true one; the "
                        "segmentation uses the raster)."
                      : "Simulated floors: the ground-truth raster (laser map discovery runs with --discovery).")
               : "");
  sink.Add("map-inflated", inflated);
  sink.Add("free-space", free_space);
  sink.Add("regions-grouped", grouped);
  sink.Add("regions-ripples", ripples);
  sink.Add("regions-final", final_regions);
}

namespace {

// A crop of about 24 x 18 m around the plan's start, where single grid points stay visible.
std::pair<Point2d, Point2d> DetailView(const CoveragePath& path, const OccupancyGrid& map) {
  const Point2d centre = path.waypoints_m.empty() ? Point2d(map.width_m() / 2, map.height_m() / 2) : path.waypoints_m.front();
  const Point2d half(12.0, 9.0);
  const Point2d lo = map.origin().position_m, hi = lo + Point2d(map.width_m(), map.height_m());
  Point2d a = (centre - half).cwiseMax(lo), b = (centre + half).cwiseMin(hi);
  return {a, b};
}

}  // namespace

void AddPlanFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink) {
  std::vector<Panel> axes, grids, paths;
  for (const StoredFloor& floor : floors) {
    const fs::path plan_file = run.dir / "floors" / (floor.name + "_plan.json");
    if (floor.map.empty() || !fs::exists(plan_file)) continue;
    const CoveragePath plan = CoveragePathFromJson(ReadJsonFile(plan_file), plan_file.string());
    const GridGeometry geometry{floor.map.width_cells(), floor.map.height_cells(), floor.map.resolution_m(),
                                floor.map.origin().position_m};
    const RegionLabels regions = ReadLabelPng(run.dir / "floors" / (floor.name + "_regions_final.png"), geometry);
    const std::string& name = floor.name;
    // Principal axes: an arrow along each region's axis through its centroid.
    render::MapViewSpec spec;
    spec.title = name + ": principal axis of each region";
    spec.map = &floor.map;
    spec.width_px = 520;
    spec.regions = render::MapRegions{&regions, 0.45, true};
    render::MapArrows arrows;
    arrows.label = "principal (PCA) axis";
    arrows.color = render::Rgba{0, 0, 0, 255};
    arrows.width_px = 1.4;
    render::MapPoints centroids;
    centroids.label = "region centroid";
    centroids.color = render::Rgba{0, 0, 0, 255};
    centroids.size_px = 4;
    for (const RegionSurveyPlan& r : plan.regions) {
      const Point2d along(std::cos(r.axis_rad), std::sin(r.axis_rad));
      const double half = std::min(0.4 * r.length_along_m, 6.0);
      arrows.from_to_m.emplace_back(r.centroid_m - half * along, r.centroid_m + half * along);
      centroids.points_m.push_back(r.centroid_m);
    }
    spec.arrows.push_back(arrows);
    spec.points.push_back(centroids);
    axes.push_back({name + " region axes", "region-axes-" + name, render::RenderMapView(spec), std::nullopt});
    // Survey grid: whole floor and a detail.
    render::MapViewSpec grid = spec;
    grid.arrows.clear();
    grid.points.clear();
    render::MapPoints points;
    points.label = "survey point (0.8 m grid)";
    points.color = render::Rgba{213, 94, 0, 255};
    points.size_px = 2.2;
    for (const RegionSurveyPlan& r : plan.regions) points.points_m.insert(points.points_m.end(), r.grid_points_m.begin(), r.grid_points_m.end());
    grid.points.push_back(points);
    grid.title = name + ": survey grid, " + std::to_string(points.points_m.size()) + " points";
    grids.push_back({name + " survey grid", "survey-grid-" + name, render::RenderMapView(grid), std::nullopt});
    render::MapViewSpec grid_detail = grid;
    grid_detail.title = name + ": survey grid (detail)";
    grid_detail.view_m = DetailView(plan, floor.map);
    grid_detail.points.front().size_px = 5;
    grids.push_back({name + " survey grid, detail", "survey-grid-detail-" + name, render::RenderMapView(grid_detail), std::nullopt});
    // The driven path.
    render::MapViewSpec path_spec;
    path_spec.map = &floor.map;
    path_spec.width_px = 520;
    render::MapPath path;
    path.label = "survey path";
    path.points_m = plan.waypoints_m;
    path.width_px = 0.8;
    path.arrow_every_m = 0;
    path_spec.paths.push_back(path);
    path_spec.title = name + ": survey path, " + std::to_string(static_cast<int>(std::lround(plan.LengthM()))) + " m";
    paths.push_back({name + " survey path", "survey-path-" + name, render::RenderMapView(path_spec), std::nullopt});
    render::MapViewSpec path_detail = path_spec;
    path_detail.title = name + ": survey path (detail, with direction)";
    path_detail.view_m = DetailView(plan, floor.map);
    path_detail.paths.front().width_px = 1.6;
    path_detail.paths.front().arrow_every_m = 4.0;
    render::MapPoints start;
    start.label = "start";
    start.color = render::Rgba{0, 158, 115, 255};
    start.marker = render::Marker::kSquare;
    start.size_px = 10;
    if (!plan.waypoints_m.empty()) start.points_m.push_back(plan.waypoints_m.front());
    path_detail.points.push_back(start);
    paths.push_back({name + " survey path, detail", "survey-path-detail-" + name, render::RenderMapView(path_detail), std::nullopt});
  }
  sink.Add("region-axes", axes);
  sink.Add("survey-grid", grids);
  sink.Add("survey-path", paths, "The planned path; the detail panels show 24 x 18 m around the start.");
}

}  // namespace auf::reports::detail
