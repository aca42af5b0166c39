// Scenario: the offline simulator's input (spec's scenario file) as the core's types, with ids.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/coverage/diagram.hpp"
#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/coverage/site.hpp"
#include "ptzcov/fields/field_error.hpp"

namespace ptzcov::fields {
class Object;  // ptzcov/fields/reader.hpp
}  // namespace ptzcov::fields

namespace ptzcov::scenario {

// A rejected input: `field` is a JSON path such as "cameras[2].direction".
using ScenarioError = fields::FieldError;

struct Scenario {
  coverage::Site site;
  coverage::Model model;
  std::vector<std::string> ids;
  std::vector<coverage::Camera> cameras;
};

struct ParseOptions {
  std::int64_t max_cells = coverage::Grid::kDefaultMaxCells;
  // Camera objects may carry fields this parser does not know (a camsim scene's mount, lens...).
  bool allow_unknown_camera_fields = false;
};

// Throws ScenarioError naming the field and the reason.
Scenario parse_scenario(const nlohmann::json& doc, const ParseOptions& options = {});
Scenario parse_scenario_text(const std::string& text, const ParseOptions& options = {});

// The environment object: the box and its grid, and the obstacles in it.
struct Environment {
  coverage::Grid grid;
  std::vector<coverage::Obstacle> obstacles;
};

// The pieces, for documents that embed them (daemon configuration, camsim scenes).
Environment parse_environment(const nlohmann::json& j, const std::string& path,
                              std::int64_t max_cells);
// An obstacle list, `[{"min": [...], "max": [...]}]` in `dim` dimensions.
std::vector<coverage::Obstacle> parse_obstacles(const nlohmann::json& j, const std::string& path,
                                                int dim);
// The site of a grid, a density and obstacles; a rejection names `obstacles_path` (all cells
// covered) or the density.
coverage::Site make_site(coverage::Grid grid, coverage::Density density,
                         std::vector<coverage::Obstacle> obstacles,
                         const std::string& obstacles_path);
// Throws ScenarioError "<camera_path>.position: inside <obstacles_path>[k]".
void check_outside_obstacles(const coverage::Camera& camera, const std::string& camera_path,
                             std::span<const coverage::Obstacle> obstacles,
                             const std::string& obstacles_path);
coverage::Model parse_model(const nlohmann::json& j, const std::string& path,
                            coverage::SensingParams& defaults);
coverage::Density parse_density(const nlohmann::json& j, const std::string& path, int dim);
// A camera's `limits` object (half_angle_deg, cone or pan_tilt), for readers of camera-like
// objects that carry no direction yet (ptzcov plan's candidate mounts).
coverage::CameraLimits parse_limits(fields::Object j, int dim);
coverage::Camera parse_camera(const nlohmann::json& j, const std::string& path, int dim,
                              const coverage::SensingParams& defaults, bool allow_unknown,
                              std::string& id);

}  // namespace ptzcov::scenario
