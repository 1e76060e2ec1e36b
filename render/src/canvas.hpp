#pragma once
// Private to render/: a cairo drawing surface (image or SVG) with the pinned font, and the
// drawing primitives every figure uses.

#include <cairo.h>

#include <string>
#include <string_view>

#include "auf/render/color.hpp"
#include "auf/render/image.hpp"
#include "auf/render/marker.hpp"

namespace auf::render::detail {

/// Text, axes and frames of every figure.
inline constexpr Rgba kInk{34, 34, 34, 255};

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

class Canvas {
 public:
  /// An image canvas filled with white.
  Canvas(int width_px, int height_px);
  /// An SVG canvas writing into `*svg` when finished.
  Canvas(int width_px, int height_px, std::string* svg);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() { return cr_; }
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }

  void SetColor(const Rgba& color, double alpha_scale = 1.0);
  /// Pinned DejaVu Sans (regular or bold) at `size_px`.
  void SetFont(double size_px, bool bold = false);
  /// Width of `text` in the current font, px.
  double TextWidth(std::string_view text);
  /// Draws text anchored at (x, y); `angle_rad` rotates around the anchor (counter-clockwise
  /// positive on screen means -angle in cairo's y-down frame).
  void Text(double x, double y, std::string_view text, HAlign h = HAlign::kLeft,
            VAlign v = VAlign::kBaseline, double angle_rad = 0.0);
  void FillRect(double x, double y, double w, double h, const Rgba& color);
  void StrokeRect(double x, double y, double w, double h, const Rgba& color, double width_px);
  void Line(double x0, double y0, double x1, double y1, const Rgba& color, double width_px,
            bool dashed = false);
  /// Draws a paint (image) at (x, y) pixel-exact.
  void DrawImage(const Image& image, double x, double y);

  /// The pixels of an image canvas.
  Image ToImage();
  /// Completes an SVG canvas (writes the document into the sink).
  void Finish();

 private:
  int width_px_, height_px_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  bool svg_ = false;
};

/// A vertical colour bar at (x, y) of the given size with ticks and a rotated label on its right.
void DrawColorBar(Canvas& canvas, double x, double y, double width, double height,
                  const ColorMap& colormap, double lo, double hi, const std::string& label);

/// Converts an image surface (ARGB32, RGB24 or A8, premultiplied) into a straight-alpha Image.
/// \throws InputError naming `label` for other formats.
Image SurfaceToImage(cairo_surface_t* surface, const std::string& label = "image");
/// A new ARGB32 surface holding `image` (caller destroys it).
cairo_surface_t* ImageToSurface(const Image& image);

/// Adds the outline of a marker of diameter `size` centred on (x, y) to the current path
/// (nothing for Marker::kNone).
void MarkerPath(cairo_t* cr, Marker marker, double x, double y, double size);

}  // namespace auf::render::detail
