#include "auf/core/io/scenario_yaml.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "auf/core/error.hpp"
#include "io/text_table.hpp"
#include "io/yaml_fields.hpp"

namespace auf {

namespace fs = std::filesystem;
using io_detail::YamlMap;

namespace {

std::string ResolvePath(const std::string& value, const fs::path& base_dir) {
  if (value.empty() || fs::path(value).is_absolute() || base_dir.empty()) return value;
  return (base_dir / value).lexically_normal().string();
}

FloorSpec ParseFloor(const YAML::Node& node, const std::string& label, std::size_t index,
                     const fs::path& base_dir) {
  const YamlMap yaml(node, label, "floors[" + std::to_string(index) + "]");
  yaml.RejectUnknownKeys({"name", "layout", "width_m", "height_m", "resolution_m",
                          "access_points", "map_file", "ap_table_file"});
  FloorSpec floor;
  if (!yaml.Has("name")) yaml.Fail("name", "is required");
  yaml.Read("name", &floor.name);
  std::string layout(FloorLayoutName(floor.layout));
  yaml.Read("layout", &layout);
  const auto parsed = ParseFloorLayout(layout);
  if (!parsed) yaml.Fail("layout", "= '" + layout + "': must be corridors, square or map");
  floor.layout = *parsed;
  yaml.Read("width_m", &floor.width_m);
  yaml.Read("height_m", &floor.height_m);
  yaml.Read("resolution_m", &floor.resolution_m);
  yaml.Read("access_points", &floor.access_points);
  yaml.Read("map_file", &floor.map_file);
  yaml.Read("ap_table_file", &floor.ap_table_file);
  floor.map_file = ResolvePath(floor.map_file, base_dir);
  floor.ap_table_file = ResolvePath(floor.ap_table_file, base_dir);
  return floor;
}

}  // namespace

ScenarioParams ParseScenarioYaml(const std::string& text, const std::string& label,
                                 const fs::path& base_dir) {
  const YAML::Node root = io_detail::ParseYaml(text, label);
  if (!root || root.IsNull()) throw InputError(label, 0, "", "file is empty");
  const YamlMap yaml(root, label, "");
  yaml.RejectUnknownKeys({"name", "seed", "floors"});
  ScenarioParams params;
  yaml.Read("name", &params.name);
  yaml.Read("seed", &params.seed);
  const YAML::Node floors = yaml.Get("floors");
  if (!floors) yaml.Fail("floors", "is required: a list of floors");
  if (!floors.IsSequence()) yaml.Fail("floors", "must be a list of floors");
  for (std::size_t i = 0; i < floors.size(); ++i) {
    params.floors.push_back(ParseFloor(floors[i], label, i, base_dir));
  }
  try {
    params.Validate(label);
  } catch (const ConfigError& e) {
    // Name the line of the offending floor when the rule concerns one.
    const std::string message = e.what();
    const auto open = message.find("floors[");
    std::size_t line = io_detail::NodeLine(floors);
    if (open != std::string::npos) {
      const std::size_t index = std::stoul(message.substr(open + 7));
      if (index < floors.size()) line = io_detail::NodeLine(floors[index]);
    }
    throw InputError(label, line, "", message.substr(message.find(": ") + 2));
  }
  return params;
}

ScenarioParams LoadScenarioYaml(const fs::path& path) {
  return ParseScenarioYaml(io_detail::ReadFileText(path), path.string(), path.parent_path());
}

ScenarioParams DefaultScenario() {
  return ParseScenarioYaml(std::string(DefaultScenarioYaml()), "<default scenario>");
}

std::string ScenarioToYaml(const ScenarioParams& params) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << params.name;
  out << YAML::Key << "seed" << YAML::Value << params.seed;
  out << YAML::Key << "floors" << YAML::Value << YAML::BeginSeq;
  for (const FloorSpec& f : params.floors) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << f.name;
    out << YAML::Key << "layout" << YAML::Value << std::string(FloorLayoutName(f.layout));
    if (f.layout == FloorLayout::kMap) {
      out << YAML::Key << "map_file" << YAML::Value << f.map_file;
    } else {
      out << YAML::Key << "width_m" << YAML::Value << io_detail::FormatDouble(f.width_m);
      out << YAML::Key << "height_m" << YAML::Value << io_detail::FormatDouble(f.height_m);
      out << YAML::Key << "resolution_m" << YAML::Value << io_detail::FormatDouble(f.resolution_m);
      out << YAML::Key << "access_points" << YAML::Value << f.access_points;
    }
    if (!f.ap_table_file.empty()) {
      out << YAML::Key << "ap_table_file" << YAML::Value << f.ap_table_file;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

nlohmann::json ScenarioToJson(const ScenarioParams& params) {
  nlohmann::json floors = nlohmann::json::array();
  for (const FloorSpec& f : params.floors) {
    nlohmann::json floor = {{"name", f.name}, {"layout", std::string(FloorLayoutName(f.layout))}};
    if (f.layout == FloorLayout::kMap) {
      floor["map_file"] = f.map_file;
    } else {
      floor["width_m"] = f.width_m;
      floor["height_m"] = f.height_m;
      floor["resolution_m"] = f.resolution_m;
      floor["access_points"] = f.access_points;
    }
    if (!f.ap_table_file.empty()) floor["ap_table_file"] = f.ap_table_file;
    floors.push_back(std::move(floor));
  }
  return {{"name", params.name}, {"seed", params.seed}, {"floors", floors}};
}

}  // namespace auf
