#pragma once
/// \file
/// Map figures at true metric scale: the occupancy map as the base, optional region colours or
/// a scalar field (heatmap with colour bar), robot paths with direction arrows, arrows between
/// point pairs (error maps), point markers (APs, scans by provenance), metre axes, a scale bar
/// and a legend.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/occupancy_grid.hpp"
#include "auf/render/chart.hpp"
#include "auf/render/color.hpp"
#include "auf/render/image.hpp"

namespace auf::render {

struct MapPoints {
  std::string label;                 ///< Legend entry; empty = none.
  std::vector<Point2d> points_m;
  Rgba color{0, 114, 178, 255};
  Marker marker = Marker::kCircle;
  double size_px = 7.0;
  std::vector<std::string> texts;    ///< Optional label per point, drawn beside it.
};

struct MapPath {
  std::string label;
  std::vector<Point2d> points_m;
  Rgba color{213, 94, 0, 255};
  double width_px = 1.8;
  double arrow_every_m = 8.0;        ///< Direction arrows along the path; 0 = none.
};

struct MapArrows {
  std::string label;
  std::vector<std::pair<Point2d, Point2d>> from_to_m;
  Rgba color{213, 94, 0, 255};
  double width_px = 1.2;
};

struct MapField {
  const ScalarField* field = nullptr;
  ColorMapKind colormap = ColorMapKind::kViridis;
  double lo = kRssiScaleMinDbm;      ///< Colour scale; fixed per report for comparability.
  double hi = kRssiScaleMaxDbm;
  std::string label = "RSSI [dBm]";  ///< Colour bar label with unit.
  double opacity = 0.9;
};

struct MapRegions {
  const RegionLabels* labels = nullptr;
  double opacity = 0.6;
  bool boundaries = true;
};

struct MapViewSpec {
  std::string title;
  const OccupancyGrid* map = nullptr;          ///< Required.
  int width_px = 820;                          ///< Total width; height follows the map's aspect.
  std::optional<std::pair<Point2d, Point2d>> view_m;  ///< Crop (min, max corner); default: whole map.
  std::optional<MapField> field;
  std::optional<MapRegions> regions;
  std::vector<MapPath> paths;
  std::vector<MapArrows> arrows;
  std::vector<MapPoints> points;
};

/// Renders a map figure. \pre spec.map non-null and non-empty.
Image RenderMapView(const MapViewSpec& spec);

}  // namespace auf::render
