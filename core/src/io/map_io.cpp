#include "auf/core/io/map_io.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "io/text_table.hpp"
#include "io/yaml_fields.hpp"

namespace auf {

namespace fs = std::filesystem;
using io_detail::YamlMap;

std::optional<std::pair<std::string, std::string>> RosMapMetadata::FirstViolation() const {
  using io_detail::FormatDouble;
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    return std::make_pair("resolution", "= " + FormatDouble(resolution_m) +
                                            ": must be finite and > 0");
  }
  if (!(occupied_thresh > 0.0 && occupied_thresh <= 1.0)) {
    return std::make_pair("occupied_thresh",
                          "= " + FormatDouble(occupied_thresh) + ": must be in (0, 1]");
  }
  if (!(free_thresh >= 0.0 && free_thresh < occupied_thresh)) {
    return std::make_pair("free_thresh", "= " + FormatDouble(free_thresh) +
                                             ": must be in [0, occupied_thresh)");
  }
  return std::nullopt;
}

void RosMapMetadata::Validate(const std::string& file) const {
  if (const auto violation = FirstViolation()) {
    throw InputError(file, 0, violation->first, violation->second);
  }
}

OccupancyGrid ReadRosMap(const fs::path& yaml_path) {
  const std::string file = yaml_path.string();
  const YAML::Node root = io_detail::ParseYaml(io_detail::ReadFileText(yaml_path), file);
  if (!root || root.IsNull()) throw InputError(file, 0, "", "file is empty");
  const YamlMap yaml(root, file, "");
  yaml.RejectUnknownKeys(
      {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
  RosMapMetadata metadata;
  for (const char* required : {"image", "resolution", "origin"}) {
    if (!yaml.Has(required)) yaml.Fail(required, "is required");
  }
  std::string image;
  yaml.Read("image", &image);
  if (image.empty()) yaml.Fail("image", "must name the map image");
  metadata.image = fs::path(image).is_absolute() ? fs::path(image) : yaml_path.parent_path() / image;
  yaml.Read("resolution", &metadata.resolution_m);
  const YAML::Node origin = yaml.Get("origin");
  if (!origin.IsSequence() || origin.size() != 3) {
    yaml.Fail("origin", "must be a list [x_m, y_m, yaw_rad]");
  }
  double values[3];
  for (std::size_t i = 0; i < 3; ++i) {
    if (!origin[i].IsScalar() || !YAML::convert<double>::decode(origin[i], values[i]) ||
        !std::isfinite(values[i])) {
      yaml.Fail("origin", "element " + std::to_string(i) + " = '" + YAML::Dump(origin[i]) +
                              "': must be a finite number");
    }
  }
  metadata.origin.position_m = Point2d(values[0], values[1]);
  metadata.origin.yaw_rad = values[2];
  yaml.Read("negate", &metadata.negate);
  yaml.Read("occupied_thresh", &metadata.occupied_thresh);
  yaml.Read("free_thresh", &metadata.free_thresh);
  std::string mode = "trinary";
  yaml.Read("mode", &mode);
  if (mode == "trinary") {
    metadata.mode = MapMode::kTrinary;
  } else if (mode == "scale") {
    metadata.mode = MapMode::kScale;
  } else if (mode == "raw") {
    metadata.mode = MapMode::kRaw;
  } else {
    yaml.Fail("mode", "= '" + mode + "': must be trinary, scale or raw");
  }
  if (const auto violation = metadata.FirstViolation()) {
    yaml.Fail(violation->first, violation->second);
  }
  return ReadMapImage(metadata);
}

OccupancyGrid ReadMapImage(const RosMapMetadata& metadata) {
  const std::string file = metadata.image.string();
  metadata.Validate(file);
  std::error_code ec;
  if (!fs::exists(metadata.image, ec)) throw IoError(file + ": map image not found");
  cv::Mat image;
  try {
    image = cv::imread(file, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(file, 0, "", std::string("cannot decode image: ") + e.what());
  }
  if (image.empty()) throw InputError(file, 0, "", "cannot decode image (not a PGM/PNG?)");
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
  if (image.depth() != CV_8U) throw InputError(file, 0, "", "image must have 8 or 16 bits");
  const int channels = image.channels();
  const bool has_alpha = channels == 2 || channels == 4;
  const int color_channels = has_alpha ? channels - 1 : channels;

  OccupancyGrid grid(image.cols, image.rows, metadata.resolution_m, metadata.origin);
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      const std::uint8_t* pixel = row + x * channels;
      int sum = 0;
      for (int c = 0; c < color_channels; ++c) sum += pixel[c];
      double color = static_cast<double>(sum) / color_channels;
      const int alpha = has_alpha ? pixel[channels - 1] : 255;
      if (metadata.negate) color = 255.0 - color;
      std::int8_t value;
      if (metadata.mode == MapMode::kRaw) {
        value = static_cast<std::int8_t>(color >= 101 ? OccupancyGrid::kUnknown : color);
      } else {
        const double occupancy = (255.0 - color) / 255.0;
        if (occupancy > metadata.occupied_thresh) {
          value = OccupancyGrid::kOccupied;
        } else if (occupancy < metadata.free_thresh) {
          value = OccupancyGrid::kFree;
        } else if (metadata.mode == MapMode::kTrinary || alpha < 1) {
          value = OccupancyGrid::kUnknown;
        } else {
          const double ratio = (occupancy - metadata.free_thresh) /
                               (metadata.occupied_thresh - metadata.free_thresh);
          value = static_cast<std::int8_t>(1 + 98 * ratio);
        }
      }
      // Image row 0 is the top (largest y); grid row 0 is the bottom.
      grid.at({x, image.rows - 1 - y}) = value;
    }
  }
  return grid;
}

std::vector<std::uint8_t> MapToGray(const OccupancyGrid& map) {
  std::vector<std::uint8_t> gray(map.cells().size());
  const int w = map.width_cells(), h = map.height_cells();
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const std::int8_t v = map.at({col, row});
      std::uint8_t g;
      if (v == OccupancyGrid::kUnknown) {
        g = 205;
      } else if (v == OccupancyGrid::kFree) {
        g = 254;
      } else if (v == OccupancyGrid::kOccupied) {
        g = 0;
      } else {
        g = static_cast<std::uint8_t>(std::lround(255.0 * (100 - v) / 100.0));
      }
      gray[static_cast<std::size_t>(h - 1 - row) * static_cast<std::size_t>(w) +
           static_cast<std::size_t>(col)] = g;
    }
  }
  return gray;
}

void WriteRosMap(const OccupancyGrid& map, const fs::path& yaml_path) {
  AUF_CHECK(!map.empty()) << "cannot write an empty map";
  fs::path image_path = yaml_path;
  image_path.replace_extension(".pgm");
  // map_saver trinary convention: thresholds between the three written levels.
  std::vector<std::uint8_t> gray = MapToGray(map);
  for (std::uint8_t& g : gray) {
    if (g != 0 && g != 205 && g != 254) g = g < 90 ? 0 : (g > 230 ? 254 : 205);
  }
  std::ostringstream pgm;
  pgm << "P5\n# auf occupancy grid, resolution " << io_detail::FormatDouble(map.resolution_m())
      << " m/px\n"
      << map.width_cells() << " " << map.height_cells() << "\n255\n";
  pgm.write(reinterpret_cast<const char*>(gray.data()), static_cast<std::streamsize>(gray.size()));
  WriteFileAtomically(image_path, pgm.str());

  std::ostringstream yaml;
  yaml << "image: " << image_path.filename().string() << "\n"
       << "mode: trinary\n"
       << "resolution: " << io_detail::FormatDouble(map.resolution_m()) << "\n"
       << "origin: [" << io_detail::FormatDouble(map.origin().position_m.x()) << ", "
       << io_detail::FormatDouble(map.origin().position_m.y()) << ", "
       << io_detail::FormatDouble(map.origin().yaw_rad) << "]\n"
       << "negate: 0\n"
       << "occupied_thresh: 0.65\n"
       << "free_thresh: 0.196\n";
  WriteFileAtomically(yaml_path, yaml.str());
}

}  // namespace auf
