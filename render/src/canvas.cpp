#include "canvas.hpp"

#include <cairo-ft.h>
#include <cairo-svg.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <cmath>
#include <mutex>
#include <string>

#include "auf/core/error.hpp"
#include "auf/render/ticks.hpp"

namespace auf::render::detail {

namespace {

// The two font faces, loaded once from the pinned files and kept for the process lifetime.
struct Fonts {
  FT_Library library = nullptr;
  cairo_font_face_t* regular = nullptr;
  cairo_font_face_t* bold = nullptr;
};

cairo_font_face_t* LoadFace(FT_Library library, const std::string& path) {
  FT_Face face = nullptr;
  if (FT_New_Face(library, path.c_str(), 0, &face) != 0) {
    throw IoError(path + ": cannot load the figure font (install fonts-dejavu-core)");
  }
  return cairo_ft_font_face_create_for_ft_face(face, 0);
}

const Fonts& GetFonts() {
  static Fonts fonts;
  static std::once_flag once;
  std::call_once(once, [] {
    AUF_CHECK(FT_Init_FreeType(&fonts.library) == 0) << "FreeType initialisation failed";
    const std::string regular = AUF_FONT_FILE;
    std::string bold = regular;
    const auto dot = bold.rfind(".ttf");
    if (dot != std::string::npos) bold.insert(dot, "-Bold");
    fonts.regular = LoadFace(fonts.library, regular);
    fonts.bold = LoadFace(fonts.library, bold);
  });
  return fonts;
}

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void Configure(cairo_t* cr) {
  // Unhinted, gray-antialiased glyph outlines: the same pixels whatever the machine's settings.
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_GOOD);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
}

}  // namespace

Canvas::Canvas(int width_px, int height_px) : width_px_(width_px), height_px_(height_px) {
  AUF_CHECK(width_px >= 1 && height_px >= 1) << width_px << " x " << height_px;
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px);
  cr_ = cairo_create(surface_);
  Configure(cr_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

Canvas::Canvas(int width_px, int height_px, std::string* svg)
    : width_px_(width_px), height_px_(height_px), svg_(true) {
  surface_ = cairo_svg_surface_create_for_stream(AppendToString, svg, width_px, height_px);
  cr_ = cairo_create(surface_);
  Configure(cr_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::SetColor(const Rgba& color, double alpha_scale) {
  cairo_set_source_rgba(cr_, color.r / 255.0, color.g / 255.0, color.b / 255.0,
                        color.a / 255.0 * alpha_scale);
}

void Canvas::SetFont(double size_px, bool bold) {
  const Fonts& fonts = GetFonts();
  cairo_set_font_face(cr_, bold ? fonts.bold : fonts.regular);
  cairo_set_font_size(cr_, size_px);
}

double Canvas::TextWidth(std::string_view text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, std::string(text).c_str(), &extents);
  return extents.x_advance;
}

void Canvas::Text(double x, double y, std::string_view text, HAlign h, VAlign v, double angle_rad) {
  const std::string s(text);
  cairo_font_extents_t font;
  cairo_font_extents(cr_, &font);
  const double width = TextWidth(s);
  double dx = 0, dy = 0;
  if (h == HAlign::kCenter) dx = -width / 2;
  if (h == HAlign::kRight) dx = -width;
  // Cap-height based vertical anchors read better than the full font box for labels.
  const double cap = font.ascent * 0.72;
  if (v == VAlign::kTop) dy = cap;
  if (v == VAlign::kMiddle) dy = cap / 2;
  if (v == VAlign::kBottom) dy = -font.descent;
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  cairo_rotate(cr_, -angle_rad);
  cairo_move_to(cr_, dx, dy);
  cairo_show_text(cr_, s.c_str());
  cairo_restore(cr_);
}

void Canvas::FillRect(double x, double y, double w, double h, const Rgba& color) {
  SetColor(color);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_fill(cr_);
}

void Canvas::StrokeRect(double x, double y, double w, double h, const Rgba& color, double width_px) {
  SetColor(color);
  cairo_set_line_width(cr_, width_px);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_stroke(cr_);
}

void Canvas::Line(double x0, double y0, double x1, double y1, const Rgba& color, double width_px,
                  bool dashed) {
  SetColor(color);
  cairo_set_line_width(cr_, width_px);
  if (dashed) {
    const double dashes[] = {6.0, 4.0};
    cairo_set_dash(cr_, dashes, 2, 0);
  }
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  cairo_stroke(cr_);
  cairo_set_dash(cr_, nullptr, 0, 0);
}

void Canvas::DrawImage(const Image& image, double x, double y) {
  cairo_surface_t* source = ImageToSurface(image);
  cairo_save(cr_);
  cairo_set_source_surface(cr_, source, x, y);
  cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
  cairo_paint(cr_);
  cairo_restore(cr_);
  cairo_surface_destroy(source);
}

void DrawColorBar(Canvas& canvas, double x, double y, double width, double height,
                  const ColorMap& colormap, double lo, double hi, const std::string& label) {
  for (int i = 0; i < static_cast<int>(height); ++i) {
    canvas.FillRect(x, y + i, width, 1.0, colormap.At(1.0 - (i + 0.5) / height));
  }
  canvas.StrokeRect(x - 0.5, y - 0.5, width + 1, height + 1, kInk, 1.0);
  const Ticks ticks = FixedTicks(lo, hi, 5);
  canvas.SetFont(12);
  for (double v : ticks.values) {
    const double ty = std::round(y + (1.0 - (v - lo) / (hi - lo)) * height) + 0.5;
    canvas.Line(x + width, ty, x + width + 4, ty, kInk, 1.0);
    canvas.SetColor(kInk);
    canvas.Text(x + width + 7, ty, FormatTick(v, ticks.step), HAlign::kLeft, VAlign::kMiddle);
  }
  canvas.SetFont(13);
  canvas.Text(x + width + 62, y + height / 2, label, HAlign::kCenter, VAlign::kTop, M_PI / 2);
}

cairo_surface_t* ImageToSurface(const Image& image) {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width_px, image.height_px);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int row = 0; row < image.height_px; ++row) {
    auto* out = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(row) * stride);
    for (int col = 0; col < image.width_px; ++col) {
      const std::uint8_t* p = image.Pixel(col, row);
      const std::uint32_t a = p[3];
      out[col] = a << 24 | ((p[0] * a + 127) / 255) << 16 | ((p[1] * a + 127) / 255) << 8 |
                 ((p[2] * a + 127) / 255);
    }
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}

Image SurfaceToImage(cairo_surface_t* surface, const std::string& label) {
  cairo_surface_flush(surface);
  const cairo_format_t format = cairo_image_surface_get_format(surface);
  if (format != CAIRO_FORMAT_ARGB32 && format != CAIRO_FORMAT_RGB24 && format != CAIRO_FORMAT_A8) {
    throw InputError(label, 0, "", "unsupported pixel format");
  }
  const int width = cairo_image_surface_get_width(surface);
  const int height = cairo_image_surface_get_height(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    const unsigned char* row = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < width; ++x) {
      std::uint8_t* out = image.Pixel(x, y);
      if (format == CAIRO_FORMAT_A8) {
        out[0] = out[1] = out[2] = 0;
        out[3] = row[x];
        continue;
      }
      const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(row)[x];
      const std::uint32_t a = format == CAIRO_FORMAT_ARGB32 ? v >> 24 : 255;
      auto unpremultiply = [a](std::uint32_t c) {
        return static_cast<std::uint8_t>(a == 0 ? 0 : std::min<std::uint32_t>(255, (c * 255 + a / 2) / a));
      };
      out[0] = unpremultiply(v >> 16 & 0xff);
      out[1] = unpremultiply(v >> 8 & 0xff);
      out[2] = unpremultiply(v & 0xff);
      out[3] = static_cast<std::uint8_t>(a);
    }
  }
  return image;
}

void MarkerPath(cairo_t* cr, Marker marker, double x, double y, double size) {
  const double r = size / 2;
  switch (marker) {
    case Marker::kNone:
      return;
    case Marker::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      break;
    case Marker::kSquare:
      cairo_rectangle(cr, x - r, y - r, size, size);
      break;
    case Marker::kTriangle:
      cairo_move_to(cr, x, y - r * 1.15);
      cairo_line_to(cr, x + r, y + r * 0.75);
      cairo_line_to(cr, x - r, y + r * 0.75);
      cairo_close_path(cr);
      break;
    case Marker::kDiamond:
      cairo_move_to(cr, x, y - r * 1.2);
      cairo_line_to(cr, x + r, y);
      cairo_line_to(cr, x, y + r * 1.2);
      cairo_line_to(cr, x - r, y);
      cairo_close_path(cr);
      break;
    case Marker::kCross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      break;
  }
}

Image Canvas::ToImage() {
  AUF_CHECK(!svg_) << "ToImage on an SVG canvas";
  return SurfaceToImage(surface_);
}

void Canvas::Finish() {
  cairo_surface_finish(surface_);
}

}  // namespace auf::render::detail
