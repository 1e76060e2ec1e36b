#include "auf/core/io/coverage_path_json.hpp"

#include "auf/core/error.hpp"

namespace auf {
namespace {

nlohmann::json Points(const std::vector<Point2d>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const Point2d& p : points) out.push_back({p.x(), p.y()});
  return out;
}

std::vector<Point2d> ReadPoints(const nlohmann::json& json) {
  std::vector<Point2d> out;
  for (const auto& p : json) out.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  return out;
}

}  // namespace

nlohmann::json CoveragePathToJson(const CoveragePath& path) {
  nlohmann::json regions = nlohmann::json::array();
  for (const RegionSurveyPlan& r : path.regions) {
    regions.push_back({{"region_id", r.region_id},
                       {"centroid_m", {r.centroid_m.x(), r.centroid_m.y()}},
                       {"axis_rad", r.axis_rad},
                       {"length_along_m", r.length_along_m},
                       {"length_across_m", r.length_across_m},
                       {"grid_points_m", Points(r.grid_points_m)}});
  }
  return {{"regions", regions}, {"waypoints_m", Points(path.waypoints_m)}, {"survey_waypoints", path.survey_waypoints}};
}

CoveragePath CoveragePathFromJson(const nlohmann::json& json, const std::string& label) {
  try {
    CoveragePath path;
    for (const auto& r : json.at("regions")) {
      RegionSurveyPlan plan;
      plan.region_id = r.at("region_id").get<std::int32_t>();
      plan.centroid_m = Point2d(r.at("centroid_m").at(0).get<double>(), r.at("centroid_m").at(1).get<double>());
      plan.axis_rad = r.at("axis_rad").get<double>();
      plan.length_along_m = r.at("length_along_m").get<double>();
      plan.length_across_m = r.at("length_across_m").get<double>();
      plan.grid_points_m = ReadPoints(r.at("grid_points_m"));
      path.regions.push_back(std::move(plan));
    }
    path.waypoints_m = ReadPoints(json.at("waypoints_m"));
    path.survey_waypoints = json.at("survey_waypoints").get<std::vector<std::size_t>>();
    for (std::size_t index : path.survey_waypoints) {
      if (index >= path.waypoints_m.size()) {
        throw InputError(label, 0, "survey_waypoints", "index " + std::to_string(index) + " is past the last waypoint");
      }
    }
    return path;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(label, 0, "", std::string("malformed survey plan: ") + e.what());
  }
}

}  // namespace auf
