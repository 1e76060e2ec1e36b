#pragma once
/// \file
/// Image files that are data rather than maps: ground-truth segmentations (gray or colour PNGs)
/// and 16-bit region label PNGs (0 = no region, 1..N = region id).

#include <filesystem>

#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/raster_image.hpp"

namespace auf {

/// Reads a PNG/PGM as 8-bit gray, RGB or RGBA (16-bit images are scaled to 8 bits).
/// \throws IoError (missing file), InputError (undecodable, naming the file).
RasterImage ReadRasterImage(const std::filesystem::path& path);

/// Writes labels as a 16-bit gray PNG, top row = the grid's last row (as map images are), atomically.
/// \throws InputError if a label is outside 0..65535; IoError on write failure.
void WriteLabelPng(const RegionLabels& labels, const std::filesystem::path& path);

/// Reads a label PNG written by WriteLabelPng into `geometry` (whose size must match).
/// \throws IoError, InputError (size mismatch, not 16-bit or 8-bit gray).
RegionLabels ReadLabelPng(const std::filesystem::path& path, const GridGeometry& geometry);

}  // namespace auf
