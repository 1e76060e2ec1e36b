#include "io/yaml_fields.hpp"

#include <cmath>
#include <limits>

namespace auf::io_detail {

std::size_t NodeLine(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? static_cast<std::size_t>(mark.line) + 1 : 0;
}

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const std::size_t line = e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0;
    throw InputError(file, line, "", "YAML syntax error: " + e.msg);
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw InputError(file_, NodeLine(node_), path_.empty() ? "<document>" : path_,
                     "must be a mapping of key: value");
  }
}

std::string YamlMap::FieldName(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::size_t YamlMap::LineOf(std::string_view key) const {
  for (const auto& entry : node_) {
    if (entry.first.as<std::string>() == key) return NodeLine(entry.first);
  }
  return NodeLine(node_);
}

void YamlMap::Fail(std::string_view key, const std::string& message) const {
  throw InputError(file_, LineOf(key), FieldName(key), message);
}

void YamlMap::RejectUnknownKeys(std::initializer_list<std::string_view> known) const {
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      throw InputError(file_, NodeLine(entry.first), path_, "keys must be plain names");
    }
    const std::string key = entry.first.as<std::string>();
    bool found = false;
    for (std::string_view k : known) found = found || k == key;
    if (!found) {
      std::string list;
      for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw InputError(file_, NodeLine(entry.first), FieldName(key),
                       "unknown key (known keys: " + list + ")");
    }
  }
}

bool YamlMap::Has(std::string_view key) const {
  for (const auto& entry : node_) {
    if (entry.first.as<std::string>() == key) return true;
  }
  return false;
}

YAML::Node YamlMap::Get(std::string_view key) const {
  for (const auto& entry : node_) {
    if (entry.first.as<std::string>() == key) return entry.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);  // converts to false, unlike YAML::Node()
}

namespace {
template <typename T>
bool Convert(const YAML::Node& node, T* out) {
  if (!node.IsScalar()) return false;
  return YAML::convert<T>::decode(node, *out);
}
}  // namespace

void YamlMap::Read(std::string_view key, double* value) const {
  const YAML::Node node = Get(key);
  if (!node || node.IsNull()) return;
  double parsed = 0.0;
  if (!Convert(node, &parsed)) Fail(key, "= '" + YAML::Dump(node) + "': must be a number");
  if (!std::isfinite(parsed)) Fail(key, "= " + node.Scalar() + ": must be finite");
  *value = parsed;
}

void YamlMap::Read(std::string_view key, int* value) const {
  const YAML::Node node = Get(key);
  if (!node || node.IsNull()) return;
  long long parsed = 0;
  if (!Convert(node, &parsed) || parsed < std::numeric_limits<int>::min() ||
      parsed > std::numeric_limits<int>::max()) {
    Fail(key, "= '" + YAML::Dump(node) + "': must be an integer");
  }
  *value = static_cast<int>(parsed);
}

void YamlMap::Read(std::string_view key, std::uint64_t* value) const {
  const YAML::Node node = Get(key);
  if (!node || node.IsNull()) return;
  std::uint64_t parsed = 0;
  if (!Convert(node, &parsed) || node.Scalar().find('-') != std::string::npos) {
    Fail(key, "= '" + YAML::Dump(node) + "': must be a non-negative integer");
  }
  *value = parsed;
}

void YamlMap::Read(std::string_view key, bool* value) const {
  const YAML::Node node = Get(key);
  if (!node || node.IsNull()) return;
  bool parsed = false;
  if (!Convert(node, &parsed)) {
    // map_server writes negate as 0/1.
    long long number = -1;
    if (Convert(node, &number) && (number == 0 || number == 1)) {
      *value = number == 1;
      return;
    }
    Fail(key, "= '" + YAML::Dump(node) + "': must be true/false (or 0/1)");
  }
  *value = parsed;
}

void YamlMap::Read(std::string_view key, std::string* value) const {
  const YAML::Node node = Get(key);
  if (!node || node.IsNull()) return;
  if (!node.IsScalar()) Fail(key, "must be a text value");
  *value = node.Scalar();
}

}  // namespace auf::io_detail
