#include "auf/render/map_view.hpp"

#include <algorithm>
#include <cmath>

#include "auf/core/error.hpp"
#include "auf/render/ticks.hpp"
#include "canvas.hpp"

namespace auf::render {

using detail::Canvas;
using detail::kInk;
using detail::HAlign;
using detail::VAlign;

namespace {

constexpr double kFreeGray = 255, kUnknownGray = 222, kWallGray = 45;

void Blend(double* rgb, const Rgba& color, double alpha) {
  rgb[0] += (color.r - rgb[0]) * alpha;
  rgb[1] += (color.g - rgb[1]) * alpha;
  rgb[2] += (color.b - rgb[2]) * alpha;
}

// Area-averaged map raster with the field and region layers composed in, walls on top.
Image Raster(const MapViewSpec& spec, const Point2d& lo, double scale_px_per_m, int w, int h) {
  const OccupancyGrid& map = *spec.map;
  const double res = map.resolution_m();
  Image image(w, h);
  const ColorMap colormap(spec.field ? spec.field->colormap : ColorMapKind::kViridis);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // Metric footprint of this output pixel.
      const double x0 = lo.x() + x / scale_px_per_m, x1 = lo.x() + (x + 1) / scale_px_per_m;
      const double y1 = lo.y() + (h - y) / scale_px_per_m, y0 = lo.y() + (h - y - 1) / scale_px_per_m;
      const Point2d centre(0.5 * (x0 + x1), 0.5 * (y0 + y1));
      const Point2d origin = map.origin().position_m;
      const int c0 = std::max(0, static_cast<int>(std::floor((x0 - origin.x()) / res)));
      const int c1 = std::min(map.width_cells() - 1, static_cast<int>(std::floor((x1 - origin.x()) / res - 1e-9)));
      const int r0 = std::max(0, static_cast<int>(std::floor((y0 - origin.y()) / res)));
      const int r1 = std::min(map.height_cells() - 1, static_cast<int>(std::floor((y1 - origin.y()) / res - 1e-9)));
      double gray = kUnknownGray, occupied_share = 0.0;
      int cells = 0, occupied = 0;
      double sum = 0;
      for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) {
          const std::int8_t v = map.at({c, r});
          ++cells;
          if (v == OccupancyGrid::kOccupied) {
            ++occupied;
            sum += kWallGray;
          } else if (v == OccupancyGrid::kFree) {
            sum += kFreeGray;
          } else if (v == OccupancyGrid::kUnknown) {
            sum += kUnknownGray;
          } else {
            sum += 255.0 - 2.1 * v;
          }
        }
      }
      if (cells > 0) {
        gray = sum / cells;
        occupied_share = static_cast<double>(occupied) / cells;
      }
      double rgb[3] = {gray, gray, gray};
      if (spec.regions && spec.regions->labels) {
        const RegionLabels& regions = *spec.regions->labels;
        if (const auto cell = regions.geometry.CellAt(centre)) {
          const std::int32_t label = regions.at(*cell);
          if (label > 0) {
            bool boundary = false;
            if (spec.regions->boundaries) {
              for (const Point2d& d : {Point2d(1, 0), Point2d(-1, 0), Point2d(0, 1), Point2d(0, -1)}) {
                const auto n = regions.geometry.CellAt(centre + d / scale_px_per_m);
                if (n && regions.at(*n) != label && regions.at(*n) > 0) boundary = true;
              }
            }
            const Rgba color = RegionColor(static_cast<std::size_t>(label - 1));
            Blend(rgb, color, boundary ? 1.0 : spec.regions->opacity);
            if (boundary) Blend(rgb, kInk, 0.55);
          }
        }
      }
      if (spec.field && spec.field->field) {
        const double value = spec.field->field->Sample(centre);
        if (std::isfinite(value)) {
          Blend(rgb, colormap.Map(value, spec.field->lo, spec.field->hi), spec.field->opacity);
        }
      }
      if (occupied_share > 0) Blend(rgb, Rgba{45, 45, 45, 255}, std::min(1.0, occupied_share * 1.6));
      std::uint8_t* p = image.Pixel(x, y);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(std::clamp(rgb[k], 0.0, 255.0)));
      p[3] = 255;
    }
  }
  return image;
}

void Arrowhead(cairo_t* cr, double x0, double y0, double x1, double y1, double size) {
  const double angle = std::atan2(y1 - y0, x1 - x0);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - size * std::cos(angle - 0.45), y1 - size * std::sin(angle - 0.45));
  cairo_line_to(cr, x1 - size * std::cos(angle + 0.45), y1 - size * std::sin(angle + 0.45));
  cairo_close_path(cr);
  cairo_fill(cr);
}

double NiceLength(double max_m) {
  for (double candidate : {100.0, 50.0, 20.0, 10.0, 5.0, 2.0, 1.0, 0.5}) {
    if (candidate <= max_m) return candidate;
  }
  return 0.5;
}

}  // namespace

Image RenderMapView(const MapViewSpec& spec) {
  AUF_CHECK(spec.map != nullptr && !spec.map->empty()) << "a map view needs a map";
  const OccupancyGrid& map = *spec.map;
  Point2d lo = map.origin().position_m, hi = lo + Point2d(map.width_m(), map.height_m());
  if (spec.view_m) {
    lo = spec.view_m->first;
    hi = spec.view_m->second;
  }
  AUF_CHECK(hi.x() > lo.x() && hi.y() > lo.y()) << "empty view";

  // Legend entries decide the side panel.
  struct Entry {
    std::string label;
    Rgba color;
    int kind;  // 0 marker, 1 line, 2 arrow
    Marker marker;
  };
  std::vector<Entry> entries;
  for (const MapPath& p : spec.paths) if (!p.label.empty()) entries.push_back({p.label, p.color, 1, Marker::kNone});
  for (const MapArrows& a : spec.arrows) if (!a.label.empty()) entries.push_back({a.label, a.color, 2, Marker::kNone});
  for (const MapPoints& p : spec.points) if (!p.label.empty()) entries.push_back({p.label, p.color, 0, p.marker});

  // With a colour bar the legend shares the side panel; without one it runs below the map so
  // that the map gets the width.
  const bool legend_below = !spec.field && !entries.empty();
  const double left = 62, top = spec.title.empty() ? 14 : 42;
  const double legend_rows = legend_below ? static_cast<double>(entries.size()) : 0.0;
  const double bottom = 56 + (legend_below ? 8 + 22 * legend_rows : 0);
  // A colour bar alone needs its ticks and rotated label; legend entries beside it need more.
  const double side = spec.field ? (entries.empty() ? 130 : 210) : 24;
  const double map_w = spec.width_px - left - side;
  AUF_CHECK(map_w > 50) << "map view too narrow";
  const double scale = map_w / (hi.x() - lo.x());
  const int raster_w = static_cast<int>(std::lround(map_w));
  const int raster_h = static_cast<int>(std::lround((hi.y() - lo.y()) * scale));
  const int height = static_cast<int>(top + raster_h + bottom);
  Canvas canvas(spec.width_px, height);
  cairo_t* cr = canvas.cr();
  auto px = [&](const Point2d& p) {
    return std::make_pair(left + (p.x() - lo.x()) * scale, top + (hi.y() - p.y()) * scale);
  };

  if (!spec.title.empty()) {
    canvas.SetFont(17, true);
    canvas.SetColor(kInk);
    canvas.Text(left + map_w / 2, 24, spec.title, HAlign::kCenter, VAlign::kMiddle);
  }
  canvas.DrawImage(Raster(spec, lo, scale, raster_w, raster_h), left, top);

  // Vector layers, clipped to the map.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, raster_w, raster_h);
  cairo_clip(cr);
  for (const MapPath& path : spec.paths) {
    if (path.points_m.size() < 2) continue;
    canvas.SetColor(path.color);
    cairo_set_line_width(cr, path.width_px);
    for (std::size_t i = 0; i < path.points_m.size(); ++i) {
      const auto [x, y] = px(path.points_m[i]);
      if (i == 0) cairo_move_to(cr, x, y); else cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
    if (path.arrow_every_m > 0) {
      double travelled = 0, next = path.arrow_every_m / 2;
      for (std::size_t i = 1; i < path.points_m.size(); ++i) {
        const double length = DistanceM(path.points_m[i - 1], path.points_m[i]);
        while (length > 0 && travelled + length >= next) {
          const double t = (next - travelled) / length;
          const Point2d at = path.points_m[i - 1] + t * (path.points_m[i] - path.points_m[i - 1]);
          const Point2d before = at - 0.01 * (path.points_m[i] - path.points_m[i - 1]) / length;
          const auto [x0, y0] = px(before);
          const auto [x1, y1] = px(at);
          Arrowhead(cr, x0, y0, x1, y1, 4.0 + 2.0 * path.width_px);
          next += path.arrow_every_m;
        }
        travelled += length;
      }
    }
  }
  for (const MapArrows& arrows : spec.arrows) {
    canvas.SetColor(arrows.color);
    cairo_set_line_width(cr, arrows.width_px);
    for (const auto& [from, to] : arrows.from_to_m) {
      const auto [x0, y0] = px(from);
      const auto [x1, y1] = px(to);
      cairo_move_to(cr, x0, y0);
      cairo_line_to(cr, x1, y1);
      cairo_stroke(cr);
      if (std::hypot(x1 - x0, y1 - y0) > 3) Arrowhead(cr, x0, y0, x1, y1, 5.0);
    }
  }
  for (const MapPoints& group : spec.points) {
    canvas.SetFont(10.5, true);
    for (std::size_t i = 0; i < group.points_m.size(); ++i) {
      const auto [x, y] = px(group.points_m[i]);
      cairo_new_path(cr);
      // Markers with a white rim so they read on any background (a thinner one on small
      // markers, which a full rim would turn white, and none on dots).
      const double r = group.size_px / 2;
      if (group.size_px >= 2) {
        canvas.SetColor(Rgba{255, 255, 255, 255});
        cairo_arc(cr, x, y, r + (group.size_px < 4 ? 0.6 : 1.6), 0, 2 * M_PI);
        cairo_fill(cr);
      }
      canvas.SetColor(group.color);
      detail::MarkerPath(cr, group.marker == Marker::kNone ? Marker::kCircle : group.marker, x, y,
                         group.size_px);
      cairo_fill(cr);
      if (i < group.texts.size() && !group.texts[i].empty()) {
        // White halo first so that labels stay legible over walls and dark cores.
        cairo_save(cr);
        cairo_move_to(cr, x + r + 3, y - r - 1);
        cairo_text_path(cr, group.texts[i].c_str());
        canvas.SetColor(Rgba{255, 255, 255, 255});
        cairo_set_line_width(cr, 3.0);
        cairo_stroke_preserve(cr);
        canvas.SetColor(kInk);
        cairo_fill(cr);
        cairo_restore(cr);
      }
    }
  }
  cairo_restore(cr);
  canvas.StrokeRect(std::round(left) - 0.5, std::round(top) - 0.5, raster_w + 1, raster_h + 1, kInk, 1.0);

  // Metre axes.
  canvas.SetFont(12);
  const Ticks xt = FixedTicks(lo.x(), hi.x(), std::max(3, raster_w / 90));
  const Ticks yt = FixedTicks(lo.y(), hi.y(), std::max(3, raster_h / 90));
  for (double v : xt.values) {
    const double x = std::round(px(Point2d(v, lo.y())).first) + 0.5;
    canvas.Line(x, top + raster_h, x, top + raster_h + 5, kInk, 1.0);
    canvas.SetColor(kInk);
    canvas.Text(x, top + raster_h + 9, FormatTick(v, xt.step), HAlign::kCenter, VAlign::kTop);
  }
  for (double v : yt.values) {
    const double y = std::round(px(Point2d(lo.x(), v)).second) + 0.5;
    canvas.Line(left - 5, y, left, y, kInk, 1.0);
    canvas.SetColor(kInk);
    canvas.Text(left - 8, y, FormatTick(v, yt.step), HAlign::kRight, VAlign::kMiddle);
  }
  canvas.SetFont(13.5);
  canvas.Text(left + map_w / 2, top + raster_h + 46, "x [m]", HAlign::kCenter, VAlign::kBottom);
  canvas.Text(14, top + raster_h / 2.0, "y [m]", HAlign::kCenter, VAlign::kTop, M_PI / 2);

  // Scale bar, bottom-left inside the map.
  const double bar_m = NiceLength((hi.x() - lo.x()) / 5);
  const double bar_px = bar_m * scale;
  const double sx = left + 12, sy = top + raster_h - 14;
  canvas.SetColor(Rgba{255, 255, 255, 255}, 0.85);
  cairo_rectangle(cr, sx - 6, sy - 20, bar_px + 12, 28);
  cairo_fill(cr);
  canvas.FillRect(sx, sy - 3, bar_px, 5, kInk);
  canvas.FillRect(sx + bar_px / 2, sy - 2, bar_px / 2, 3, Rgba{255, 255, 255, 255});
  canvas.SetFont(11.5, true);
  canvas.SetColor(kInk);
  char text[32];
  std::snprintf(text, sizeof(text), "%g m", bar_m);
  canvas.Text(sx + bar_px / 2, sy - 7, text, HAlign::kCenter, VAlign::kBottom);

  // Side panel: colour bar, then the legend.
  double panel_y = top;
  const double panel_x = left + raster_w + 22;
  if (spec.field) {
    const double bar_h = std::min(300.0, raster_h * 0.6);
    detail::DrawColorBar(canvas, panel_x, panel_y, 18, bar_h, ColorMap(spec.field->colormap),
                         spec.field->lo, spec.field->hi, spec.field->label);
    panel_y += bar_h + 28;
  }
  if (legend_below) panel_y = top + raster_h + 60;
  const double legend_x = legend_below ? left : panel_x;
  if (!entries.empty()) {
    canvas.SetFont(12.5);
    for (const Entry& e : entries) {
      const double cy = panel_y + 10;
      if (e.kind == 0) {
        canvas.SetColor(e.color);
        detail::MarkerPath(cr, e.marker == Marker::kNone ? Marker::kCircle : e.marker, legend_x + 9, cy, 10.0);
        cairo_fill(cr);
      } else {
        canvas.Line(legend_x, cy, legend_x + 20, cy, e.color, 2.0);
        if (e.kind == 2 || e.kind == 1) {
          canvas.SetColor(e.color);
          Arrowhead(cr, legend_x, cy, legend_x + 22, cy, 7);
        }
      }
      canvas.SetColor(kInk);
      canvas.Text(legend_x + 28, cy, e.label, HAlign::kLeft, VAlign::kMiddle);
      panel_y += 22;
    }
  }
  return canvas.ToImage();
}

}  // namespace auf::render
