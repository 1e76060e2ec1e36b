#include "auf/render/chart.hpp"

#include "auf/core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "auf/core/error.hpp"
#include "auf/render/ticks.hpp"
#include "canvas.hpp"

namespace auf::render {

using detail::Canvas;
using detail::kInk;
using detail::HAlign;
using detail::VAlign;

namespace {

constexpr Rgba kGridColor{225, 225, 225, 255};
constexpr Rgba kMutedInk{90, 90, 90, 255};
constexpr double kTitlePx = 17, kLabelPx = 14, kTickPx = 12.5, kLegendPx = 12.5;

bool Finite(double v) { return std::isfinite(v); }

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (Finite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  bool valid() const { return lo <= hi; }
};

Ticks AxisTicks(const AxisSpec& axis, Range data, bool include_zero) {
  if (include_zero) data.Add(0.0);
  if (!data.valid()) data = Range{0.0, 1.0};
  if (axis.min && axis.max) return FixedTicks(*axis.min, *axis.max, axis.target_ticks);
  if (axis.min) data.lo = *axis.min;
  if (axis.max) data.hi = *axis.max;
  Ticks ticks = NiceTicks(data.lo, data.hi, axis.target_ticks);
  if (axis.min || axis.max) ticks = FixedTicks(axis.min.value_or(ticks.lo), axis.max.value_or(ticks.hi), axis.target_ticks);
  return ticks;
}

void FillOrStrokeMarker(Canvas& canvas, Marker marker, double x, double y, double size,
                        const Rgba& color, double opacity) {
  cairo_t* cr = canvas.cr();
  if (marker == Marker::kNone) return;
  detail::MarkerPath(cr, marker, x, y, size);
  canvas.SetColor(color, opacity);
  if (marker == Marker::kCross) {
    cairo_set_line_width(cr, 1.6);
    cairo_stroke(cr);
  } else {
    cairo_fill_preserve(cr);
    canvas.SetColor(Rgba{255, 255, 255, 255}, 0.6 * opacity);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
  }
}

Marker EffectiveMarker(const Series& s) {
  return s.kind == SeriesKind::kScatter && s.marker == Marker::kNone ? Marker::kCircle : s.marker;
}

void DrawChart(Canvas& canvas, const ChartSpec& spec) {
  const int width = canvas.width_px(), height = canvas.height_px();
  cairo_t* cr = canvas.cr();

  // Data ranges.
  Range xr, yr;
  bool has_bars = false;
  int bar_series = 0;
  for (const Series& s : spec.series) {
    if (s.kind == SeriesKind::kBar) {
      has_bars = true;
      ++bar_series;
    }
    if (s.kind == SeriesKind::kHistogram) has_bars = true;
    for (double v : s.x) xr.Add(v);
    for (double v : s.y) yr.Add(v);
  }
  const bool categorical = !spec.x.categories.empty();
  Ticks xt;
  if (categorical) {
    const double n = static_cast<double>(spec.x.categories.size());
    xt.lo = -0.5;
    xt.hi = n - 0.5;
    xt.step = 1;
    for (std::size_t i = 0; i < spec.x.categories.size(); ++i) xt.values.push_back(static_cast<double>(i));
  } else {
    xt = AxisTicks(spec.x, xr, false);
  }
  // Bars leave no free corner for the legend: reserve headroom above the tallest bar instead.
  std::size_t legend_entries = 0;
  for (const Series& s : spec.series) legend_entries += s.label.empty() ? 0 : 1;
  if (has_bars && legend_entries > 0 && spec.legend != LegendPosition::kNone && !spec.y.max && yr.valid()) {
    const double estimated_plot_px = height - (spec.title.empty() ? 16 : 44) - 60.0;
    const double legend_px = 12.0 + 20.0 * static_cast<double>(legend_entries) + 14.0;
    const double share = std::clamp(legend_px / estimated_plot_px, 0.0, 0.6);
    const double lo = std::min(0.0, yr.lo);
    yr.Add(lo + (yr.hi - lo) / (1.0 - share));
  }
  Ticks yt = AxisTicks(spec.y, yr, has_bars);

  // Layout.
  canvas.SetFont(kTickPx);
  double y_label_width = 0;
  for (double v : yt.values) y_label_width = std::max(y_label_width, canvas.TextWidth(FormatTick(v, yt.step)));
  const double left = 14 + (spec.y.label.empty() ? 0 : kLabelPx + 10) + y_label_width + 8;
  const double right = 24;
  const double top = spec.title.empty() ? 16 : 44;
  const bool legend_below = spec.legend == LegendPosition::kBelow;
  const double bottom = 12 + kTickPx + 10 + (spec.x.label.empty() ? 0 : kLabelPx + 12) + (legend_below ? 26 : 0);
  const double pw = width - left - right, ph = height - top - bottom;
  AUF_CHECK(pw > 20 && ph > 20) << "chart too small: " << width << " x " << height;
  auto px = [&](double x) { return left + (x - xt.lo) / (xt.hi - xt.lo) * pw; };
  auto py = [&](double y) { return top + ph - (y - yt.lo) / (yt.hi - yt.lo) * ph; };

  // Title.
  if (!spec.title.empty()) {
    canvas.SetColor(kInk);
    canvas.SetFont(kTitlePx, true);
    canvas.Text(left + pw / 2, 26, spec.title, HAlign::kCenter, VAlign::kMiddle);
  }
  // Grid and ticks.
  canvas.SetFont(kTickPx);
  for (double v : yt.values) {
    const double y = std::round(py(v)) + 0.5;
    if (spec.grid) canvas.Line(left, y, left + pw, y, kGridColor, 1.0);
    canvas.Line(left - 5, y, left, y, kInk, 1.0);
    canvas.SetColor(kInk);
    canvas.Text(left - 8, y, FormatTick(v, yt.step), HAlign::kRight, VAlign::kMiddle);
  }
  for (std::size_t i = 0; i < xt.values.size(); ++i) {
    const double v = xt.values[i];
    const double x = std::round(px(v)) + 0.5;
    if (spec.grid && !categorical) canvas.Line(x, top, x, top + ph, kGridColor, 1.0);
    canvas.Line(x, top + ph, x, top + ph + 5, kInk, 1.0);
    canvas.SetColor(kInk);
    const std::string text = categorical ? spec.x.categories[i] : FormatTick(v, xt.step);
    canvas.Text(x, top + ph + 10, text, HAlign::kCenter, VAlign::kTop);
  }
  // Axis labels.
  canvas.SetFont(kLabelPx);
  canvas.SetColor(kInk);
  if (!spec.x.label.empty()) {
    canvas.Text(left + pw / 2, height - 12 - (legend_below ? 26 : 0), spec.x.label, HAlign::kCenter, VAlign::kBottom);
  }
  if (!spec.y.label.empty()) {
    canvas.Text(14, top + ph / 2, spec.y.label, HAlign::kCenter, VAlign::kTop, M_PI / 2);
  }

  // Series, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_clip(cr);
  int bar_index = 0;
  for (std::size_t si = 0; si < spec.series.size(); ++si) {
    const Series& s = spec.series[si];
    const Rgba color = s.color.value_or(Categorical(si));
    const std::size_t n = std::min(s.x.size(), s.y.size());
    switch (s.kind) {
      case SeriesKind::kLine:
      case SeriesKind::kStep: {
        canvas.SetColor(color, s.opacity);
        cairo_set_line_width(cr, s.line_width_px);
        if (s.dashed) {
          const double dashes[] = {7.0, 4.0};
          cairo_set_dash(cr, dashes, 2, 0);
        }
        bool pen_down = false;
        double last_y = 0;
        for (std::size_t i = 0; i < n; ++i) {
          if (!Finite(s.x[i]) || !Finite(s.y[i])) {
            pen_down = false;
            continue;
          }
          const double x = px(s.x[i]), y = py(s.y[i]);
          if (!pen_down) {
            cairo_move_to(cr, x, y);
            pen_down = true;
          } else {
            if (s.kind == SeriesKind::kStep) cairo_line_to(cr, x, last_y);
            cairo_line_to(cr, x, y);
          }
          last_y = y;
        }
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        if (s.marker != Marker::kNone) {
          for (std::size_t i = 0; i < n; ++i) {
            if (Finite(s.x[i]) && Finite(s.y[i])) {
              FillOrStrokeMarker(canvas, s.marker, px(s.x[i]), py(s.y[i]), s.marker_size_px, color, s.opacity);
            }
          }
        }
        break;
      }
      case SeriesKind::kScatter: {
        const Marker marker = EffectiveMarker(s);
        for (std::size_t i = 0; i < n; ++i) {
          if (!Finite(s.x[i]) || !Finite(s.y[i])) continue;
          const Rgba c = i < s.point_colors.size() ? s.point_colors[i] : color;
          FillOrStrokeMarker(canvas, marker, px(s.x[i]), py(s.y[i]), s.marker_size_px, c, s.opacity);
        }
        break;
      }
      case SeriesKind::kBar: {
        const double group = 0.8, w = group / std::max(1, bar_series);
        for (std::size_t i = 0; i < n; ++i) {
          if (!Finite(s.y[i])) continue;
          const double x0 = s.x[i] - group / 2 + bar_index * w;
          const double y0 = std::max(0.0, yt.lo);
          canvas.SetColor(color, s.opacity);
          cairo_rectangle(cr, px(x0), py(s.y[i]), px(x0 + w) - px(x0) - 1, py(y0) - py(s.y[i]));
          cairo_fill(cr);
        }
        ++bar_index;
        break;
      }
      case SeriesKind::kHistogram: {
        for (std::size_t i = 0; i + 1 < s.x.size() && i < s.y.size(); ++i) {
          if (!Finite(s.y[i])) continue;
          const double x0 = px(s.x[i]), x1 = px(s.x[i + 1]), y1 = py(s.y[i]), y0 = py(std::max(0.0, yt.lo));
          canvas.SetColor(color, s.opacity * 0.55);
          cairo_rectangle(cr, x0, y1, x1 - x0, y0 - y1);
          cairo_fill_preserve(cr);
          canvas.SetColor(color, s.opacity);
          cairo_set_line_width(cr, 1.0);
          cairo_stroke(cr);
        }
        break;
      }
    }
  }
  cairo_restore(cr);
  // Frame.
  canvas.StrokeRect(std::round(left) + 0.5, std::round(top) + 0.5, std::round(pw), std::round(ph), kInk, 1.0);

  // Annotations.
  canvas.SetFont(13);
  for (const Annotation& a : spec.annotations) {
    canvas.SetColor(kInk);
    canvas.Text(left + a.x_fraction * pw, top + (1 - a.y_fraction) * ph, a.text, HAlign::kLeft, VAlign::kTop);
  }

  // Legend.
  std::vector<std::size_t> entries;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    if (!spec.series[i].label.empty()) entries.push_back(i);
  }
  if (spec.legend == LegendPosition::kNone || entries.empty()) return;
  canvas.SetFont(kLegendPx);
  auto swatch_at = [&](const Series& s, const Rgba& color, double sx, double cy, double swatch) {
    if (s.kind == SeriesKind::kBar || s.kind == SeriesKind::kHistogram) {
      canvas.SetColor(color, s.kind == SeriesKind::kHistogram ? 0.55 : 1.0);
      cairo_rectangle(cr, sx + 4, cy - 6, swatch - 8, 12);
      cairo_fill(cr);
    } else if (s.kind == SeriesKind::kScatter) {
      FillOrStrokeMarker(canvas, EffectiveMarker(s), sx + swatch / 2, cy, s.marker_size_px, color, 1.0);
    } else {
      canvas.Line(sx, cy, sx + swatch, cy, color, s.line_width_px, s.dashed);
      if (s.marker != Marker::kNone) FillOrStrokeMarker(canvas, s.marker, sx + swatch / 2, cy, s.marker_size_px, color, 1.0);
    }
  };
  if (legend_below) {
    // One centred row under the x label.
    double total = 0;
    for (std::size_t i : entries) total += 26 + 6 + canvas.TextWidth(spec.series[i].label) + 18;
    double x = left + pw / 2 - total / 2;
    const double cy = height - 16;
    for (std::size_t i : entries) {
      const Series& s = spec.series[i];
      swatch_at(s, s.color.value_or(Categorical(i)), x, cy, 26);
      canvas.SetColor(kInk);
      canvas.Text(x + 32, cy, s.label, HAlign::kLeft, VAlign::kMiddle);
      x += 26 + 6 + canvas.TextWidth(s.label) + 18;
    }
    return;
  }
  double text_width = 0;
  for (std::size_t i : entries) text_width = std::max(text_width, canvas.TextWidth(spec.series[i].label));
  const double row = 20, swatch = 26, pad = 8;
  const double box_w = pad + swatch + 6 + text_width + pad, box_h = pad + row * entries.size() + pad - 4;
  auto box_at = [&](LegendPosition position) {
    const bool at_right = position == LegendPosition::kTopRight || position == LegendPosition::kBottomRight;
    const bool at_top = position == LegendPosition::kTopRight || position == LegendPosition::kTopLeft;
    return std::make_pair(at_right ? left + pw - box_w - 10 : left + 10,
                          at_top ? top + 10 : top + ph - box_h - 10);
  };
  LegendPosition position = spec.legend;
  if (position == LegendPosition::kBest) {
    // Count what each candidate box would hide: data points, line samples and bar areas.
    std::size_t best_hidden = std::numeric_limits<std::size_t>::max();
    for (LegendPosition candidate : {LegendPosition::kTopRight, LegendPosition::kTopLeft,
                                     LegendPosition::kBottomRight, LegendPosition::kBottomLeft}) {
      const auto [cx, cy] = box_at(candidate);
      std::size_t hidden = 0;
      auto inside = [&](double x, double y) {
        return x >= cx - 4 && x <= cx + box_w + 4 && y >= cy - 4 && y <= cy + box_h + 4;
      };
      int bar_k = 0;
      for (const Series& s : spec.series) {
        const std::size_t n = std::min(s.x.size(), s.y.size());
        if (s.kind == SeriesKind::kBar || s.kind == SeriesKind::kHistogram) {
          const double group = 0.8, w = group / std::max(1, bar_series);
          for (std::size_t i = 0; i < s.y.size(); ++i) {
            if (!Finite(s.y[i])) continue;
            double x0, x1;
            if (s.kind == SeriesKind::kBar) {
              if (i >= s.x.size()) continue;
              x0 = px(s.x[i] - group / 2 + bar_k * w);
              x1 = px(s.x[i] - group / 2 + (bar_k + 1) * w);
            } else {
              if (i + 1 >= s.x.size()) continue;
              x0 = px(s.x[i]);
              x1 = px(s.x[i + 1]);
            }
            const double y_top = py(s.y[i]);
            // Overlap area of the bar with the box, in 10-px units.
            const double ox = std::max(0.0, std::min(x1, cx + box_w) - std::max(x0, cx));
            const double oy = std::max(0.0, std::min(top + ph, cy + box_h) - std::max(y_top, cy));
            hidden += static_cast<std::size_t>(ox * oy / 100.0);
          }
          if (s.kind == SeriesKind::kBar) ++bar_k;
          continue;
        }
        for (std::size_t i = 0; i < n; ++i) {
          if (!Finite(s.x[i]) || !Finite(s.y[i])) continue;
          hidden += inside(px(s.x[i]), py(s.y[i])) ? 1 : 0;
          // Lines also cross the box between their points.
          if (s.kind != SeriesKind::kScatter && i + 1 < n && Finite(s.x[i + 1]) && Finite(s.y[i + 1])) {
            for (int k = 1; k < 8; ++k) {
              const double t = k / 8.0;
              hidden += inside(px(s.x[i] + t * (s.x[i + 1] - s.x[i])), py(s.y[i] + t * (s.y[i + 1] - s.y[i]))) ? 1 : 0;
            }
          }
        }
      }
      // Annotations must stay readable: covering one costs more than any amount of data.
      for (const Annotation& a : spec.annotations) {
        const double ax = left + a.x_fraction * pw, ay = top + (1 - a.y_fraction) * ph;
        const double aw = 9.0 * static_cast<double>(a.text.size()), ah = 16.0;
        const bool overlap = ax < cx + box_w && ax + aw > cx && ay < cy + box_h && ay + ah > cy;
        hidden += overlap ? 1000000 : 0;
      }
      if (hidden < best_hidden) {
        best_hidden = hidden;
        position = candidate;
      }
    }
  }
  const auto [bx, by] = box_at(position);
  canvas.SetColor(Rgba{255, 255, 255, 255}, 0.88);
  cairo_rectangle(cr, bx, by, box_w, box_h);
  cairo_fill(cr);
  canvas.StrokeRect(std::round(bx) + 0.5, std::round(by) + 0.5, std::round(box_w), std::round(box_h), Rgba{170, 170, 170, 255}, 1.0);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Series& s = spec.series[entries[k]];
    const Rgba color = s.color.value_or(Categorical(entries[k]));
    const double cy = by + pad + row * k + row / 2 - 2;
    const double sx = bx + pad;
    swatch_at(s, color, sx, cy, swatch);
    canvas.SetColor(kInk);
    canvas.Text(sx + swatch + 6, cy, s.label, HAlign::kLeft, VAlign::kMiddle);
  }
}

}  // namespace

Image RenderChart(const ChartSpec& spec) {
  AUF_CHECK(spec.width_px >= 100 && spec.height_px >= 100) << spec.width_px << " x " << spec.height_px;
  Canvas canvas(spec.width_px, spec.height_px);
  DrawChart(canvas, spec);
  return canvas.ToImage();
}

std::string RenderChartSvg(const ChartSpec& spec) {
  AUF_CHECK(spec.width_px >= 100 && spec.height_px >= 100) << spec.width_px << " x " << spec.height_px;
  std::string svg;
  {
    Canvas canvas(spec.width_px, spec.height_px, &svg);
    DrawChart(canvas, spec);
    canvas.Finish();
  }
  return svg;
}

Series EmpiricalCdf(const std::vector<double>& samples, const std::string& label) {
  std::vector<double> sorted;
  for (double v : samples) {
    if (Finite(v)) sorted.push_back(v);
  }
  std::sort(sorted.begin(), sorted.end());
  Series s;
  s.kind = SeriesKind::kStep;
  s.label = label;
  if (sorted.empty()) return s;
  s.x.push_back(sorted.front());
  s.y.push_back(0.0);
  const double n = static_cast<double>(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    // Equal samples give one vertical step.
    if (i + 1 < sorted.size() && sorted[i + 1] == sorted[i]) continue;
    s.x.push_back(sorted[i]);
    s.y.push_back(static_cast<double>(i + 1) / n);
  }
  return s;
}

double Percentile(std::vector<double> samples, double p) { return auf::Percentile(std::move(samples), p); }

std::pair<Series, Series> HistogramWithNormalFit(const std::vector<double>& samples, int bins,
                                                 double lo, double hi, const std::string& label,
                                                 double* fit_mean, double* fit_sd) {
  AUF_CHECK(bins >= 1 && hi > lo) << "bins " << bins << " range [" << lo << ", " << hi << "]";
  Series histogram;
  histogram.kind = SeriesKind::kHistogram;
  histogram.label = label;
  const double width = (hi - lo) / bins;
  for (int i = 0; i <= bins; ++i) histogram.x.push_back(lo + i * width);
  histogram.y.assign(static_cast<std::size_t>(bins), 0.0);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (double v : samples) {
    if (!Finite(v)) continue;
    ++n;
    sum += v;
    sum2 += v * v;
    const int bin = static_cast<int>(std::floor((v - lo) / width));
    if (bin >= 0 && bin < bins) histogram.y[static_cast<std::size_t>(bin)] += 1.0;
    if (v == hi) histogram.y.back() += 1.0;
  }
  for (double& h : histogram.y) h = n ? h / (static_cast<double>(n) * width) : 0.0;
  const double mean = n ? sum / n : 0.0;
  const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : 0.0;
  if (fit_mean) *fit_mean = mean;
  if (fit_sd) *fit_sd = sd;
  Series fit;
  fit.kind = SeriesKind::kLine;
  fit.line_width_px = 2.2;
  char text[96];
  std::snprintf(text, sizeof(text), "normal fit (mean %.2f, sd %.2f)", mean, sd);
  fit.label = text;
  if (sd > 0) {
    for (int i = 0; i <= 200; ++i) {
      const double x = lo + (hi - lo) * i / 200.0;
      fit.x.push_back(x);
      fit.y.push_back(std::exp(-0.5 * std::pow((x - mean) / sd, 2)) / (sd * std::sqrt(2 * M_PI)));
    }
  }
  return {histogram, fit};
}

Image RenderTable(const TableSpec& spec) {
  const double row_h = 26, pad = 10, title_h = spec.title.empty() ? 0 : 36;
  const std::size_t columns = spec.header.size();
  AUF_CHECK(columns > 0) << "a table needs a header";
  const int height = static_cast<int>(title_h + row_h * (spec.rows.size() + 1) + 2 * pad);
  Canvas canvas(spec.width_px, height);
  // Column widths from content.
  std::vector<double> widths(columns, 0.0);
  canvas.SetFont(13, true);
  for (std::size_t c = 0; c < columns; ++c) widths[c] = canvas.TextWidth(spec.header[c]);
  canvas.SetFont(13);
  for (const auto& row : spec.rows) {
    for (std::size_t c = 0; c < columns && c < row.size(); ++c) widths[c] = std::max(widths[c], canvas.TextWidth(row[c]));
  }
  const double total = std::accumulate(widths.begin(), widths.end(), 0.0);
  const double spare = std::max(0.0, (spec.width_px - 2 * pad - total) / columns);
  auto is_number = [](const std::string& s) {
    return !s.empty() && (std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-' || s.rfind("\u2212", 0) == 0 || s[0] == '+');
  };
  // A column whose cells are mostly numbers is right-aligned, header included.
  std::vector<bool> numeric(columns, false);
  for (std::size_t c = 0; c < columns; ++c) {
    std::size_t numbers = 0;
    for (const auto& row : spec.rows) numbers += c < row.size() && is_number(row[c]) ? 1 : 0;
    numeric[c] = !spec.rows.empty() && 2 * numbers >= spec.rows.size();
  }
  if (!spec.title.empty()) {
    canvas.SetFont(15, true);
    canvas.SetColor(kInk);
    canvas.Text(pad, pad + 18, spec.title, HAlign::kLeft, VAlign::kMiddle);
  }
  double y = pad + title_h;
  for (std::size_t r = 0; r <= spec.rows.size(); ++r) {
    const bool header = r == 0;
    if (!header && r % 2 == 0) canvas.FillRect(pad, y, spec.width_px - 2 * pad, row_h, Rgba{246, 246, 246, 255});
    canvas.SetFont(13, header);
    double x = pad;
    for (std::size_t c = 0; c < columns; ++c) {
      const std::string& text = header ? spec.header[c] : (c < spec.rows[r - 1].size() ? spec.rows[r - 1][c] : "");
      const double w = widths[c] + spare;
      canvas.SetColor(header ? kInk : kMutedInk);
      if (numeric[c] && (header || is_number(text))) {
        canvas.Text(x + w - 8, y + row_h / 2, text, HAlign::kRight, VAlign::kMiddle);
      } else {
        canvas.Text(x + 6, y + row_h / 2, text, HAlign::kLeft, VAlign::kMiddle);
      }
      x += w;
    }
    y += row_h;
    if (header) canvas.Line(pad, std::round(y) + 0.5, spec.width_px - pad, std::round(y) + 0.5, kInk, 1.0);
  }
  return canvas.ToImage();
}

}  // namespace auf::render
