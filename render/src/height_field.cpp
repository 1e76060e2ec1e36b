#include "auf/render/height_field.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "auf/core/error.hpp"
#include "auf/render/ticks.hpp"
#include "canvas.hpp"

namespace auf::render {

using detail::Canvas;
using detail::kInk;
using detail::HAlign;
using detail::VAlign;

namespace {

using Mat4 = Eigen::Matrix4d;
using Vec3 = Eigen::Vector3d;


Mat4 Perspective(double fov_y_rad, double aspect, double near_m, double far_m) {
  const double f = 1.0 / std::tan(fov_y_rad / 2);
  Mat4 m = Mat4::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1;
  return m;
}

Mat4 LookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 f = (target - eye).normalized();
  const Vec3 s = f.cross(up).normalized();
  const Vec3 u = s.cross(f);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

// One offscreen context and colour buffer for the whole process, reused by every 3-D figure:
// creating a context per figure is slow, and Mesa keeps small per-bind allocations alive until
// the process ends. Renders are serialised because the context is shared.
struct GlTarget {
  std::mutex mutex;
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;
  int width = 0, height = 0;
};

GlTarget& Target() {
  static GlTarget* target = new GlTarget();  // process lifetime, intentionally never freed
  return *target;
}

void SetColor(const Rgba& c) { glColor4ub(c.r, c.g, c.b, c.a); }

}  // namespace

Image RenderHeightField(const HeightFieldSpec& spec) {
  AUF_CHECK(spec.height != nullptr) << "a height field needs a field";
  const ScalarField& field = *spec.height;
  const GridGeometry& g = field.geometry;
  AUF_CHECK(g.width_cells >= 2 && g.height_cells >= 2) << "field too small";
  AUF_CHECK(spec.supersample >= 1 && spec.supersample <= 4) << "supersample " << spec.supersample;
  const ScalarField& colour_field = spec.color_by ? *spec.color_by : field;
  AUF_CHECK(colour_field.geometry.width_cells == g.width_cells && colour_field.geometry.height_cells == g.height_cells)
      << "colour field must share the height field's grid";

  // Layout: the 3-D viewport left of a colour bar, under a title.
  const int top = spec.title.empty() ? 8 : 40, side = 120, left = 70;
  const int view_w = spec.width_px - side - left, view_h = spec.height_px - top - 8;
  AUF_CHECK(view_w > 100 && view_h > 100) << "3-D view too small";
  const int ss = spec.supersample;
  const int gl_w = view_w * ss, gl_h = view_h * ss;

  // Scene extent (metres) and camera.
  const double x0 = g.origin_m.x(), y0 = g.origin_m.y();
  const double x1 = x0 + g.width_cells * g.resolution_m, y1 = y0 + g.height_cells * g.resolution_m;
  const double zscale = spec.vertical_extent_m / (spec.height_hi - spec.height_lo);
  auto z_of = [&](double v) { return (std::clamp(v, spec.height_lo, spec.height_hi) - spec.height_lo) * zscale; };
  const Vec3 centre(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.3 * spec.vertical_extent_m);
  const double radius = 0.5 * std::hypot(x1 - x0, y1 - y0);
  const double fov = 30.0 * M_PI / 180.0;
  const double distance = radius / std::sin(fov / 2) * 0.9;
  const Vec3 eye = centre + distance * Vec3(std::cos(spec.elevation_rad) * std::cos(spec.azimuth_rad),
                                            std::cos(spec.elevation_rad) * std::sin(spec.azimuth_rad),
                                            std::sin(spec.elevation_rad));
  const Mat4 view = LookAt(eye, centre, Vec3(0, 0, 1));
  const Mat4 projection = Perspective(fov, static_cast<double>(view_w) / view_h, distance * 0.2, distance * 3.0);
  const Mat4 mvp = projection * view;
  auto project = [&](const Vec3& p) {
    const Eigen::Vector4d c = mvp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    return std::make_pair(left + (c.x() / c.w() * 0.5 + 0.5) * view_w, (1.0 - (c.y() / c.w() * 0.5 + 0.5)) * view_h + top);
  };

  // The corner nearest the camera on the left carries the value axis; the ground edges facing
  // the camera carry the metre ticks.
  const bool front_is_y0 = std::sin(spec.azimuth_rad) < 0;
  const double front_y = front_is_y0 ? y0 : y1, side_x = std::cos(spec.azimuth_rad) > 0 ? x1 : x0;
  const double axis_x = side_x == x1 ? x0 : x1;

  GlTarget& target = Target();
  std::lock_guard<std::mutex> lock(target.mutex);
  if (!target.context) {
    target.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!target.context) throw Error("OSMesa: cannot create an offscreen OpenGL context");
  }
  // The buffer keeps its allocation while the size repeats, so Mesa reuses its framebuffer.
  if (target.width != gl_w || target.height != gl_h) {
    target.buffer.assign(static_cast<std::size_t>(gl_w) * gl_h * 4, 255);
    target.width = gl_w;
    target.height = gl_h;
  }
  std::vector<std::uint8_t>& buffer = target.buffer;
  {
    if (!OSMesaMakeCurrent(target.context, buffer.data(), GL_UNSIGNED_BYTE, gl_w, gl_h)) {
      throw Error("OSMesa: cannot bind the offscreen buffer");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 = top, like Image
    glViewport(0, 0, gl_w, gl_h);
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glMatrixMode(GL_PROJECTION);
    const Eigen::Matrix4f pf = projection.cast<float>();
    glLoadMatrixf(pf.data());  // Eigen is column-major, as OpenGL expects
    glMatrixMode(GL_MODELVIEW);
    const Eigen::Matrix4f vf = view.cast<float>();
    glLoadMatrixf(vf.data());

    // Ground plane with the floor map (walls dark, free white, unknown light gray).
    if (spec.floor_map && !spec.floor_map->empty()) {
      const OccupancyGrid& map = *spec.floor_map;
      const int step = std::max(1, static_cast<int>(std::ceil(std::max(map.width_cells(), map.height_cells()) / 1024.0)));
      const int tw = map.width_cells() / step, th = map.height_cells() / step;
      std::vector<std::uint8_t> texture(static_cast<std::size_t>(tw) * th * 4);
      for (int r = 0; r < th; ++r) {
        for (int c = 0; c < tw; ++c) {
          int occupied = 0, free = 0;
          for (int dr = 0; dr < step; ++dr) {
            for (int dc = 0; dc < step; ++dc) {
              const std::int8_t v = map.at({c * step + dc, r * step + dr});
              occupied += v == OccupancyGrid::kOccupied;
              free += v == OccupancyGrid::kFree;
            }
          }
          const double n = step * step;
          const double gray = 255.0 - occupied / n * 210.0 - (n - occupied - free) / n * 30.0;
          std::uint8_t* t = texture.data() + (static_cast<std::size_t>(r) * tw + c) * 4;
          t[0] = t[1] = t[2] = static_cast<std::uint8_t>(std::clamp(gray, 0.0, 255.0));
          t[3] = 255;
        }
      }
      GLuint id = 0;
      glGenTextures(1, &id);
      glBindTexture(GL_TEXTURE_2D, id);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, tw, th, 0, GL_RGBA, GL_UNSIGNED_BYTE, texture.data());
      glEnable(GL_TEXTURE_2D);
      glColor3f(1, 1, 1);
      const Point2d o = map.origin().position_m;
      const double mx1 = o.x() + tw * step * map.resolution_m(), my1 = o.y() + th * step * map.resolution_m();
      glBegin(GL_QUADS);
      glTexCoord2f(0, 0); glVertex3d(o.x(), o.y(), -0.02);
      glTexCoord2f(1, 0); glVertex3d(mx1, o.y(), -0.02);
      glTexCoord2f(1, 1); glVertex3d(mx1, my1, -0.02);
      glTexCoord2f(0, 1); glVertex3d(o.x(), my1, -0.02);
      glEnd();
      glDisable(GL_TEXTURE_2D);
      glDeleteTextures(1, &id);
    }

    // The lit surface: per-vertex normals from central differences, colour per vertex.
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    glShadeModel(GL_SMOOTH);
    const GLfloat light_direction[] = {-0.4f, -0.6f, 1.0f, 0.0f};
    const GLfloat ambient[] = {0.42f, 0.42f, 0.42f, 1.0f}, diffuse[] = {0.72f, 0.72f, 0.72f, 1.0f};
    glLightfv(GL_LIGHT0, GL_POSITION, light_direction);
    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    const ColorMap colormap(spec.colormap);
    auto value = [&](int c, int r) { return field.at({std::clamp(c, 0, g.width_cells - 1), std::clamp(r, 0, g.height_cells - 1)}); };
    auto vertex = [&](int c, int r) {
      const Point2d p = g.CellCenter({c, r});
      const double v = value(c, r);
      double dzdx = (z_of(value(c + 1, r)) - z_of(value(c - 1, r))) / (2 * g.resolution_m);
      double dzdy = (z_of(value(c, r + 1)) - z_of(value(c, r - 1))) / (2 * g.resolution_m);
      if (!std::isfinite(dzdx)) dzdx = 0;
      if (!std::isfinite(dzdy)) dzdy = 0;
      glNormal3d(-dzdx, -dzdy, 1.0);
      SetColor(colormap.Map(colour_field.at({c, r}), spec.color_lo, spec.color_hi));
      glVertex3d(p.x(), p.y(), z_of(v));
    };
    glBegin(GL_TRIANGLES);
    for (int r = 0; r + 1 < g.height_cells; ++r) {
      for (int c = 0; c + 1 < g.width_cells; ++c) {
        if (!std::isfinite(value(c, r)) || !std::isfinite(value(c + 1, r)) ||
            !std::isfinite(value(c, r + 1)) || !std::isfinite(value(c + 1, r + 1))) {
          continue;
        }
        vertex(c, r); vertex(c + 1, r); vertex(c + 1, r + 1);
        vertex(c, r); vertex(c + 1, r + 1); vertex(c, r + 1);
      }
    }
    glEnd();
    glDisable(GL_LIGHTING);

    // Markers: small vertical stems from the ground to a diamond at the value's height.
    const double s = 0.012 * radius;
    for (const HeightMarker& m : spec.markers) {
      const double z = z_of(m.value);
      SetColor(Rgba{90, 90, 90, 255});
      glBegin(GL_LINES);
      glVertex3d(m.position_m.x(), m.position_m.y(), 0.0);
      glVertex3d(m.position_m.x(), m.position_m.y(), z);
      glEnd();
      SetColor(m.color);
      const Vec3 p(m.position_m.x(), m.position_m.y(), z);
      const Vec3 axes[3] = {Vec3(s, 0, 0), Vec3(0, s, 0), Vec3(0, 0, s)};
      glBegin(GL_TRIANGLES);
      for (int sx : {-1, 1}) {
        for (int sy : {-1, 1}) {
          for (int sz : {-1, 1}) {
            const Vec3 a = p + sx * axes[0], b = p + sy * axes[1], c = p + sz * axes[2];
            glVertex3d(a.x(), a.y(), a.z()); glVertex3d(b.x(), b.y(), b.z()); glVertex3d(c.x(), c.y(), c.z());
          }
        }
      }
      glEnd();
    }
    // A frame around the ground and the vertical value axis.
    SetColor(Rgba{120, 120, 120, 255});
    glBegin(GL_LINE_LOOP);
    glVertex3d(x0, y0, 0); glVertex3d(x1, y0, 0); glVertex3d(x1, y1, 0); glVertex3d(x0, y1, 0);
    glEnd();
    glBegin(GL_LINES);
    glVertex3d(axis_x, front_y, 0); glVertex3d(axis_x, front_y, spec.vertical_extent_m);
    glEnd();
    glFinish();
  }

  // Box-filter the supersampled buffer into the viewport image.
  Image view_image(view_w, view_h);
  for (int y = 0; y < view_h; ++y) {
    for (int x = 0; x < view_w; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < ss; ++dy) {
        for (int dx = 0; dx < ss; ++dx) {
          const std::uint8_t* p = buffer.data() + (static_cast<std::size_t>(y * ss + dy) * gl_w + (x * ss + dx)) * 4;
          for (int k = 0; k < 3; ++k) sum[k] += p[k];
        }
      }
      std::uint8_t* out = view_image.Pixel(x, y);
      for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>((sum[k] + ss * ss / 2) / (ss * ss));
      out[3] = 255;
    }
  }

  Canvas canvas(spec.width_px, spec.height_px);
  canvas.DrawImage(view_image, left, top);
  if (!spec.title.empty()) {
    canvas.SetFont(17, true);
    canvas.SetColor(kInk);
    canvas.Text(left + view_w / 2.0, 24, spec.title, HAlign::kCenter, VAlign::kMiddle);
  }
  // Axis labels projected from the scene: x along the front edge, y along the side edge, the
  // value axis on the vertical line.
  canvas.SetFont(11.5);
  canvas.SetColor(kInk);
  const Ticks xt = FixedTicks(x0, x1, 5), yt = FixedTicks(y0, y1, 5), zt = FixedTicks(spec.height_lo, spec.height_hi, 4);
  for (double v : xt.values) {
    const auto [px, py] = project(Vec3(v, front_y - (front_is_y0 ? 1 : -1) * 0.04 * radius, 0));
    canvas.Text(px, py, FormatTick(v, xt.step), HAlign::kCenter, VAlign::kTop);
  }
  for (double v : yt.values) {
    const auto [px, py] = project(Vec3(side_x + (side_x == x1 ? 1 : -1) * 0.05 * radius, v, 0));
    canvas.Text(px, py, FormatTick(v, yt.step), side_x == x1 ? HAlign::kLeft : HAlign::kRight, VAlign::kMiddle);
  }
  for (double v : zt.values) {
    const auto [px, py] = project(Vec3(axis_x, front_y, z_of(v)));
    canvas.Text(px - 6, py, FormatTick(v, zt.step), HAlign::kRight, VAlign::kMiddle);
  }
  canvas.SetFont(13);
  {
    const auto [px, py] = project(Vec3(0.5 * (x0 + x1), front_y - (front_is_y0 ? 1 : -1) * 0.13 * radius, 0));
    canvas.Text(px, py, "x [m]", HAlign::kCenter, VAlign::kTop);
    const auto [qx, qy] = project(Vec3(side_x + (side_x == x1 ? 1 : -1) * 0.16 * radius, 0.5 * (y0 + y1), 0));
    canvas.Text(qx, qy, "y [m]", HAlign::kCenter, VAlign::kMiddle);
    const auto [zx, zy] = project(Vec3(axis_x, front_y, spec.vertical_extent_m * 1.08));
    canvas.Text(zx, zy, spec.height_label, HAlign::kCenter, VAlign::kBottom);
  }
  detail::DrawColorBar(canvas, left + view_w + 14, top + 30, 18, std::min(300.0, view_h * 0.6),
                       ColorMap(spec.colormap), spec.color_lo, spec.color_hi, spec.color_label);
  return canvas.ToImage();
}

}  // namespace auf::render
