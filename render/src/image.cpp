#include "auf/render/image.hpp"

#include <cairo.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include "auf/core/error.hpp"
#include "canvas.hpp"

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
  SurfacePtr surface(detail::ImageToSurface(image), cairo_surface_destroy);
  std::string bytes;
  if (cairo_surface_write_to_png_stream(surface.get(), AppendToString, &bytes) != CAIRO_STATUS_SUCCESS) {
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
  if (cairo_image_surface_get_width(surface.get()) < 1 || cairo_image_surface_get_height(surface.get()) < 1) {
    throw InputError(label, 0, "", "PNG image has no pixels");
  }
  return detail::SurfaceToImage(surface.get(), label);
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
