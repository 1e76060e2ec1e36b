#pragma once
/// \file
/// Dense layers on a metric grid, shared between the stages that make them and the renderer:
/// region labels (segmentation) and scalar fields (RSSI heatmaps, GP means and variances).

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf {

/// Axis-aligned grid placement: cell (0,0) has its lower-left corner at origin_m.
struct GridGeometry {
  int width_cells = 0;
  int height_cells = 0;
  double resolution_m = 1.0;
  Point2d origin_m = Point2d::Zero();

  std::size_t size() const {
    return static_cast<std::size_t>(width_cells) * static_cast<std::size_t>(height_cells);
  }
  bool Contains(CellIndex c) const {
    return c.col >= 0 && c.row >= 0 && c.col < width_cells && c.row < height_cells;
  }
  std::size_t Offset(CellIndex c) const {
    return static_cast<std::size_t>(c.row) * static_cast<std::size_t>(width_cells) +
           static_cast<std::size_t>(c.col);
  }
  Point2d CellCenter(CellIndex c) const {
    return origin_m + Point2d((c.col + 0.5) * resolution_m, (c.row + 0.5) * resolution_m);
  }
  std::optional<CellIndex> CellAt(const Point2d& p) const {
    const double col = std::floor((p.x() - origin_m.x()) / resolution_m);
    const double row = std::floor((p.y() - origin_m.y()) / resolution_m);
    if (!(col >= 0 && row >= 0 && col < width_cells && row < height_cells)) return std::nullopt;
    return CellIndex{static_cast<int>(col), static_cast<int>(row)};
  }
};

/// Region ids per cell: 0 = no region, 1..N = region.
struct RegionLabels {
  GridGeometry geometry;
  std::vector<std::int32_t> labels;  ///< geometry.size() entries, row 0 first.
  std::int32_t at(CellIndex c) const { return labels[geometry.Offset(c)]; }
};

/// A scalar per cell; NaN = no data.
struct ScalarField {
  GridGeometry geometry;
  std::vector<double> values;  ///< geometry.size() entries, row 0 first.
  double at(CellIndex c) const { return values[geometry.Offset(c)]; }
  /// Value at a point (nearest cell), NaN outside.
  double Sample(const Point2d& p) const {
    const auto cell = geometry.CellAt(p);
    return cell ? at(*cell) : std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace auf
