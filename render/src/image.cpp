#include "auf/render/image.hpp"

#include <cairo.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include "auf/core/error.hpp"

namespace auf::render {

Image::Image(int width, int height, std::uint32_t fill) : width_px(width), height_px(height) {
  AUF_CHECK(width >= 1 && height >= 1) << "image size " << width << " x " << height;
  rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = static_cast<std::uint8_t>(fill >> 24);
    rgba[i + 1] = static_cast<std::uint8_t>(fill >> 16);
    rgba[i + 2] = static_cast<std::uint8_t>(fill >> 8);
    rgba[i + 3] = static_cast<std::uint8_t>(fill);
  }
}

namespace {
using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct ReadCursor {
  const std::string* bytes;
  std::size_t offset;
};

cairo_status_t ReadFromString(void* closure, unsigned char* data, unsigned int length) {
  auto* cursor = static_cast<ReadCursor*>(closure);
  if (cursor->offset + length > cursor->bytes->size()) return CAIRO_STATUS_READ_ERROR;
  std::memcpy(data, cursor->bytes->data() + cursor->offset, length);
  cursor->offset += length;
  return CAIRO_STATUS_SUCCESS;
}
}  // namespace

std::string EncodePng(const Image& image) {
  AUF_CHECK(image.width_px >= 1 && image.height_px >= 1) << "empty image";
  // cairo keeps premultiplied native-endian ARGB32.
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width_px, image.height_px),
                     cairo_surface_destroy);
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height_px; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width_px; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      const std::uint32_t a = p[3];
      const std::uint32_t r = (p[0] * a + 127) / 255, g = (p[1] * a + 127) / 255,
                          b = (p[2] * a + 127) / 255;
      row[x] = a << 24 | r << 16 | g << 8 | b;
    }
  }
  cairo_surface_mark_dirty(surface.get());
  std::string bytes;
  if (cairo_surface_write_to_png_stream(surface.get(), AppendToString, &bytes) !=
      CAIRO_STATUS_SUCCESS) {
    throw IoError("PNG encoding failed");
  }
  return bytes;
}

Image DecodePng(const std::string& bytes, const std::string& label) {
  ReadCursor cursor{&bytes, 0};
  SurfacePtr surface(cairo_image_surface_create_from_png_stream(ReadFromString, &cursor),
                     cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw InputError(label, 0, "", "not a readable PNG image");
  }
  const int width = cairo_image_surface_get_width(surface.get());
  const int height = cairo_image_surface_get_height(surface.get());
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  if (width < 1 || height < 1) throw InputError(label, 0, "", "PNG image has no pixels");
  Image image(width, height);
  cairo_surface_flush(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < height; ++y) {
    const unsigned char* row = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < width; ++x) {
      std::uint8_t* out = image.Pixel(x, y);
      if (format == CAIRO_FORMAT_ARGB32 || format == CAIRO_FORMAT_RGB24) {
        const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(row)[x];
        const std::uint32_t a = format == CAIRO_FORMAT_ARGB32 ? v >> 24 : 255;
        auto unpremultiply = [a](std::uint32_t c) {
          return static_cast<std::uint8_t>(a == 0 ? 0 : std::min<std::uint32_t>(255, (c * 255 + a / 2) / a));
        };
        out[0] = unpremultiply(v >> 16 & 0xff);
        out[1] = unpremultiply(v >> 8 & 0xff);
        out[2] = unpremultiply(v & 0xff);
        out[3] = static_cast<std::uint8_t>(a);
      } else if (format == CAIRO_FORMAT_A8) {
        out[0] = out[1] = out[2] = 0;
        out[3] = row[x];
      } else {
        throw InputError(label, 0, "", "unsupported PNG pixel format");
      }
    }
  }
  return image;
}

Image FromGray(const std::vector<std::uint8_t>& gray, int width_px, int height_px) {
  AUF_CHECK(gray.size() == static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px))
      << "gray buffer has " << gray.size() << " bytes for " << width_px << " x " << height_px;
  Image image(width_px, height_px);
  for (std::size_t i = 0; i < gray.size(); ++i) {
    image.rgba[i * 4] = image.rgba[i * 4 + 1] = image.rgba[i * 4 + 2] = gray[i];
    image.rgba[i * 4 + 3] = 255;
  }
  return image;
}

}  // namespace auf::render
