#pragma once
// Small file helpers of the composition root.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "auf/core/error.hpp"

namespace auf::gui {

/// Whole file as bytes. \throws IoError naming the path.
inline std::string ReadBinaryFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path.string() + ": file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace auf::gui
