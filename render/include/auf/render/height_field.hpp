#pragma once
/// \file
/// 3-D view of a GP map with OSMesa (offscreen OpenGL, software rasteriser): the field as a lit
/// height field coloured by its value or by a second field (e.g. the variance), the floor map on
/// the ground plane, measured points as markers. Rendered supersampled and box-filtered
/// (anti-aliasing), then annotated with cairo: title, metre axes and a dBm axis projected from
/// the scene, and a colour bar.

#include <string>
#include <vector>

#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/occupancy_grid.hpp"
#include "auf/render/color.hpp"
#include "auf/render/image.hpp"

namespace auf::render {

/// A measured point drawn above the map at its value's height.
struct HeightMarker {
  Point2d position_m = Point2d::Zero();
  double value = 0.0;  ///< Same unit as the height field.
  Rgba color{213, 94, 0, 255};
};

struct HeightFieldSpec {
  std::string title;
  const ScalarField* height = nullptr;       ///< Required: e.g. GP mean [dBm]; NaN = hole.
  const ScalarField* color_by = nullptr;     ///< Optional: colour by this field instead (e.g. variance).
  ColorMapKind colormap = ColorMapKind::kViridis;
  double color_lo = kRssiScaleMinDbm, color_hi = kRssiScaleMaxDbm;
  std::string color_label = "RSSI [dBm]";
  double height_lo = kRssiScaleMinDbm;       ///< Height range mapped to [0, vertical_extent_m].
  double height_hi = kRssiScaleMaxDbm;
  std::string height_label = "RSSI [dBm]";
  double vertical_extent_m = 28.0;           ///< Drawn height of the full range (exaggeration).
  const OccupancyGrid* floor_map = nullptr;  ///< Optional ground plane.
  std::vector<HeightMarker> markers;
  double azimuth_rad = -0.95;                ///< Camera direction around the vertical axis.
  double elevation_rad = 0.55;               ///< Camera height angle above the ground.
  int width_px = 900;
  int height_px = 640;
  int supersample = 3;                       ///< Render at this multiple, then box-filter. [1, 4].
};

/// Renders the 3-D view. \pre spec.height non-null with at least 2 x 2 cells.
/// \throws Error if OSMesa cannot create a context.
Image RenderHeightField(const HeightFieldSpec& spec);

}  // namespace auf::render
