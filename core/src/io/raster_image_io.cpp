#include "auf/core/io/raster_image_io.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"

namespace auf {
namespace {

cv::Mat Decode(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": image not found");
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), 0, "", std::string("cannot decode image: ") + e.what());
  }
  if (image.empty()) throw InputError(path.string(), 0, "", "cannot decode image (not a PNG/PGM?)");
  return image;
}

}  // namespace

RasterImage ReadRasterImage(const std::filesystem::path& path) {
  cv::Mat image = Decode(path);
  if (image.depth() == CV_16U) {
    image.convertTo(image, CV_8U, 1.0 / 257.0);
  } else if (image.depth() != CV_8U) {
    throw InputError(path.string(), 0, "", "image must have 8 or 16 bits per channel");
  }
  RasterImage out;
  out.width_px = image.cols;
  out.height_px = image.rows;
  const int in_channels = image.channels();
  if (in_channels < 1 || in_channels > 4) {
    throw InputError(path.string(), 0, "", "unsupported channel count " + std::to_string(in_channels));
  }
  // OpenCV decodes colour as BGR(A); gray + alpha becomes RGBA.
  out.channels = in_channels == 2 ? 4 : in_channels;
  out.pixels.resize(static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(image.rows) *
                    static_cast<std::size_t>(out.channels));
  std::size_t at = 0;
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      const std::uint8_t* px = row + static_cast<std::ptrdiff_t>(x) * in_channels;
      switch (in_channels) {
        case 1: out.pixels[at++] = px[0]; break;
        case 2: for (int k = 0; k < 3; ++k) out.pixels[at++] = px[0]; out.pixels[at++] = px[1]; break;
        case 3: out.pixels[at++] = px[2]; out.pixels[at++] = px[1]; out.pixels[at++] = px[0]; break;
        default: out.pixels[at++] = px[2]; out.pixels[at++] = px[1]; out.pixels[at++] = px[0]; out.pixels[at++] = px[3]; break;
      }
    }
  }
  return out;
}

void WriteLabelPng(const RegionLabels& labels, const std::filesystem::path& path) {
  const GridGeometry& g = labels.geometry;
  AUF_CHECK(labels.labels.size() == g.size()) << "labels do not match their geometry";
  cv::Mat image(g.height_cells, g.width_cells, CV_16U);
  for (int r = 0; r < g.height_cells; ++r) {
    for (int c = 0; c < g.width_cells; ++c) {
      const std::int32_t id = labels.at({c, r});
      if (id < 0 || id > 65535) {
        throw InputError(path.string(), 0, "label", "region id " + std::to_string(id) + " does not fit a 16-bit PNG");
      }
      image.at<std::uint16_t>(g.height_cells - 1 - r, c) = static_cast<std::uint16_t>(id);
    }
  }
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) throw IoError(path.string() + ": cannot encode the label PNG");
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

RegionLabels ReadLabelPng(const std::filesystem::path& path, const GridGeometry& geometry) {
  const cv::Mat image = Decode(path);
  if (image.channels() != 1 || (image.depth() != CV_16U && image.depth() != CV_8U)) {
    throw InputError(path.string(), 0, "", "a label image must be 8- or 16-bit gray");
  }
  if (image.cols != geometry.width_cells || image.rows != geometry.height_cells) {
    throw InputError(path.string(), 0, "size", std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                                   " differs from the map's " + std::to_string(geometry.width_cells) +
                                                   "x" + std::to_string(geometry.height_cells));
  }
  RegionLabels out;
  out.geometry = geometry;
  out.labels.assign(geometry.size(), 0);
  for (int r = 0; r < geometry.height_cells; ++r) {
    for (int c = 0; c < geometry.width_cells; ++c) {
      const int y = geometry.height_cells - 1 - r;
      out.labels[geometry.Offset({c, r})] =
          image.depth() == CV_16U ? image.at<std::uint16_t>(y, c) : image.at<std::uint8_t>(y, c);
    }
  }
  return out;
}

}  // namespace auf
