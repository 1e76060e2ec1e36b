#pragma once
/// \file
/// ROS map_server maps: a YAML file (image, resolution, origin, negate, occupied_thresh,
/// free_thresh, optional mode) next to a PGM/PNG image. Reading follows map_server's
/// image_loader rules exactly; writing follows map_saver (254 free, 0 occupied, 205 unknown).

#include <filesystem>
#include <optional>
#include <utility>
#include <vector>
#include <string>

#include "auf/core/types/occupancy_grid.hpp"

namespace auf {

/// How gray levels become cell values (map_server `mode`).
enum class MapMode { kTrinary, kScale, kRaw };

/// The map YAML's fields; defaults are map_saver's.
struct RosMapMetadata {
  std::filesystem::path image;      ///< Image path, relative to the YAML's folder if not absolute.
  double resolution_m = 0.05;       ///< Metres per pixel, > 0.
  Pose2d origin;                    ///< Pose of the lower-left pixel in the map frame.
  bool negate = false;              ///< Invert gray levels before thresholding.
  double occupied_thresh = 0.65;    ///< Occupancy probability above which a cell is occupied, (0, 1].
  double free_thresh = 0.196;       ///< Probability below which a cell is free, [0, occupied_thresh).
  MapMode mode = MapMode::kTrinary;
  /// The first violated rule as (YAML key, "= value: rule"), or nullopt when valid.
  std::optional<std::pair<std::string, std::string>> FirstViolation() const;
  void Validate(const std::string& file) const;  ///< Throws InputError naming file and field.
};

/// Reads a map YAML and its image. \throws IoError (missing file), InputError (bad key, value or
/// image, naming file, line and field).
OccupancyGrid ReadRosMap(const std::filesystem::path& yaml_path);

/// Converts an image (PGM, PNG; gray, gray+alpha, RGB or RGBA) with the given metadata.
/// `metadata.image` is the image read. \throws IoError, InputError.
OccupancyGrid ReadMapImage(const RosMapMetadata& metadata);

/// Writes `<stem>.yaml` and `<stem>.pgm` next to each other (atomic each), in map_saver's
/// trinary convention. Cells 1..99 are thresholded. \throws IoError.
void WriteRosMap(const OccupancyGrid& map, const std::filesystem::path& yaml_path);

/// The map's gray image (top row first, 254/0/205; 1..99 scaled) as 8-bit values, for renderers.
std::vector<std::uint8_t> MapToGray(const OccupancyGrid& map);

}  // namespace auf
