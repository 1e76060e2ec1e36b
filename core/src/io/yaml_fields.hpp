#pragma once
// Private helper of core/src/io: strict YAML mapping access. Each loader declares the keys it
// knows; an unknown key, a wrong type or a bad value is an InputError with the file and the
// key's line (yaml-cpp marks are 0-based, messages are 1-based).

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include "auf/core/error.hpp"

namespace auf::io_detail {

/// Parses YAML text; a syntax error becomes InputError at its line.
YAML::Node ParseYaml(const std::string& text, const std::string& file);

class YamlMap {
 public:
  /// \param node a mapping node (InputError otherwise). \param path dotted name for messages.
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  /// InputError for the first key not in `known`.
  void RejectUnknownKeys(std::initializer_list<std::string_view> known) const;
  bool Has(std::string_view key) const;
  YAML::Node Get(std::string_view key) const;  ///< Undefined (false) node if missing.

  /// Typed getters: keep `*value` when the key is missing; InputError on a wrong type.
  void Read(std::string_view key, double* value) const;
  void Read(std::string_view key, int* value) const;
  void Read(std::string_view key, std::uint64_t* value) const;
  void Read(std::string_view key, bool* value) const;
  void Read(std::string_view key, std::string* value) const;

  /// InputError at the key's line (or the map's line when the key is absent).
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;
  std::string FieldName(std::string_view key) const;
  std::size_t LineOf(std::string_view key) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// 1-based line of a node, 0 if unknown.
std::size_t NodeLine(const YAML::Node& node);

}  // namespace auf::io_detail
