#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ptzcov/coverage/limits.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/scenario/result.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::scenario {
namespace {

using nlohmann::json;
namespace f = fields;

double half_angle(const json& j, const std::string& path) {
  const double deg = f::number(j, path);
  if (!(deg > 0.0 && deg < 90.0)) throw ScenarioError(path, "must be in (0, 90) degrees");
  return radians(deg);
}

Eigen::VectorXd unit_direction(const json& j, const std::string& path, int dim) {
  const Eigen::VectorXd v = f::vector(j, path, dim);
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw ScenarioError(path, "must not be the zero vector");
  return v / n;
}

// [low, high] in degrees within [lo_bound, hi_bound].
std::pair<double, double> degree_range(const json& j, const std::string& path, double lo_bound,
                                       double hi_bound) {
  const Eigen::VectorXd r = f::vector(j, path, 2);
  if (!(r[0] <= r[1])) throw ScenarioError(path, "need [min, max] with min <= max");
  if (r[0] < lo_bound || r[1] > hi_bound) {
    throw ScenarioError(path, "must lie within [" + std::to_string(lo_bound) + ", " +
                                  std::to_string(hi_bound) + "] degrees");
  }
  return {radians(r[0]), radians(r[1])};
}

coverage::ConeLimit parse_cone(f::Object c, int dim) {
  coverage::ConeLimit cone;
  cone.axis = unit_direction(c.at("axis"), c.path_of("axis"), dim);
  const double deg = c.number("half_angle_deg");
  if (!(deg >= 0.0 && deg <= 180.0))
    throw ScenarioError(c.path_of("half_angle_deg"), "must be in [0, 180] degrees");
  cone.half_angle = radians(deg);
  c.finish();
  return cone;
}

coverage::PanTiltLimit parse_pan_tilt(f::Object pt, int dim) {
  coverage::PanTiltLimit limit;
  limit.frame.resize(dim, dim);
  if (dim == 2) {
    const Eigen::VectorXd fw = unit_direction(pt.at("forward"), pt.path_of("forward"), 2);
    limit.frame.col(0) = fw;
    limit.frame(0, 1) = -fw[1];  // left: forward turned by +90 degrees
    limit.frame(1, 1) = fw[0];
  } else {
    const Eigen::Vector3d up = unit_direction(pt.at("up"), pt.path_of("up"), 3);
    Eigen::Vector3d fw = unit_direction(pt.at("forward"), pt.path_of("forward"), 3);
    fw -= fw.dot(up) * up;  // the mount's forward lies in its horizontal plane
    if (fw.norm() < 1e-9) throw ScenarioError(pt.path_of("forward"), "must not be parallel to up");
    fw.normalize();
    limit.frame.col(0) = fw;
    limit.frame.col(1) = up.cross(fw);
    limit.frame.col(2) = up;
    if (const json* t = pt.find("tilt_deg")) {
      std::tie(limit.tilt_min, limit.tilt_max) =
          degree_range(*t, pt.path_of("tilt_deg"), -90.0, 90.0);
    }
  }
  if (const json* p = pt.find("pan_deg")) {
    std::tie(limit.pan_min, limit.pan_max) = degree_range(*p, pt.path_of("pan_deg"), -720.0, 720.0);
  }
  pt.finish();
  return limit;
}

}  // namespace

coverage::CameraLimits parse_limits(f::Object j, int dim) {
  coverage::CameraLimits limits;
  if (const json* h = j.find("half_angle_deg")) {
    std::tie(limits.alpha_min, limits.alpha_max) =
        degree_range(*h, j.path_of("half_angle_deg"), 0.0, 90.0);
  }
  if (j.has("cone") && j.has("pan_tilt")) {
    throw ScenarioError(j.path_of("cone"), "give either cone or pan_tilt, not both");
  }
  if (j.has("cone")) limits.direction = parse_cone(j.object("cone"), dim);
  if (j.has("pan_tilt")) limits.direction = parse_pan_tilt(j.object("pan_tilt"), dim);
  j.finish();
  return limits;
}

std::vector<coverage::Obstacle> parse_obstacles(const json& doc, const std::string& path, int dim) {
  const json& list = f::array(doc, path);
  std::vector<coverage::Obstacle> boxes;
  for (std::size_t k = 0; k < list.size(); ++k) {
    f::Object b(list[k], f::index(path, k));
    coverage::Obstacle box{b.vector("min", dim), b.vector("max", dim)};
    for (int d = 0; d < dim; ++d) {
      if (!(box.min[d] <= box.max[d])) {
        throw ScenarioError(f::index(b.path_of("max"), static_cast<std::size_t>(d)),
                            "must be >= min[" + std::to_string(d) + "]");
      }
    }
    b.finish();
    boxes.push_back(std::move(box));
  }
  return boxes;
}

coverage::Site make_site(coverage::Grid grid, coverage::Density density,
                         std::vector<coverage::Obstacle> obstacles,
                         const std::string& obstacles_path) {
  try {
    return coverage::Site(std::move(grid), std::move(density), std::move(obstacles));
  } catch (const std::invalid_argument& e) {
    // The core names its field "obstacles..." or the density's; the document's path replaces
    // the former.
    const std::string message = e.what();
    const std::string core = "obstacles";
    const auto colon = message.find(": ");
    if (message.rfind(core, 0) == 0 && colon != std::string::npos) {
      throw ScenarioError(obstacles_path + message.substr(core.size(), colon - core.size()),
                          message.substr(colon + 2));
    }
    throw ScenarioError("density", message);
  }
}

void check_outside_obstacles(const coverage::Camera& camera, const std::string& camera_path,
                             std::span<const coverage::Obstacle> obstacles,
                             const std::string& obstacles_path) {
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    if (coverage::contains(obstacles[k], camera.position)) {
      throw ScenarioError(f::join(camera_path, "position"),
                          "inside " + f::index(obstacles_path, k) +
                              " (a camera must stand outside every obstacle)");
    }
  }
}

Environment parse_environment(const json& doc, const std::string& path, std::int64_t max_cells) {
  f::Object j(doc, path);
  const json& jmin = f::array(j.at("min"), j.path_of("min"));
  const int dim = static_cast<int>(jmin.size());
  if (dim != 2 && dim != 3) throw ScenarioError(j.path_of("min"), "expected 2 or 3 numbers");
  const Eigen::VectorXd lo = j.vector("min", dim);
  const Eigen::VectorXd hi = j.vector("max", dim);
  const std::string rp = j.path_of("resolution");
  const json& jres = f::array(j.at("resolution"), rp);
  if (jres.size() != static_cast<std::size_t>(dim)) {
    throw ScenarioError(
        rp, "expected " + std::to_string(dim) + " integers, got " + std::to_string(jres.size()));
  }
  Eigen::VectorXi res(dim);
  std::int64_t cells = 1;
  for (int d = 0; d < dim; ++d) {
    const std::string ip = f::index(rp, static_cast<std::size_t>(d));
    const std::int64_t n = f::integer(jres[static_cast<std::size_t>(d)], ip);
    if (n <= 0) throw ScenarioError(ip, "must be > 0");
    if (n > max_cells || (cells *= n) > max_cells) {
      throw ScenarioError(rp, "grid exceeds the cell budget of " + std::to_string(max_cells) +
                                  " cells (raise it with --max-cells)");
    }
    res[d] = static_cast<int>(n);
  }
  for (int d = 0; d < dim; ++d) {
    if (!(hi[d] > lo[d])) {
      throw ScenarioError(f::index(j.path_of("max"), static_cast<std::size_t>(d)),
                          "must exceed min");
    }
  }
  std::vector<coverage::Obstacle> obstacles;
  if (const json* o = j.find("obstacles"))
    obstacles = parse_obstacles(*o, j.path_of("obstacles"), dim);
  j.finish();
  return {coverage::Grid(lo, hi, res, max_cells), std::move(obstacles)};
}

coverage::Model parse_model(const json& doc, const std::string& path,
                            coverage::SensingParams& defaults) {
  f::Object j(doc, path);
  coverage::Model model;
  const std::string sensing = j.string("sensing");
  if (sensing == "unlimited") {
    model.sensing = coverage::Sensing::kUnlimited;
  } else if (sensing == "limited") {
    model.sensing = coverage::Sensing::kLimited;
  } else {
    throw ScenarioError(j.path_of("sensing"),
                        "must be \"unlimited\" or \"limited\", got \"" + sensing + "\"");
  }
  defaults.R = j.positive("R");
  defaults.kappa = j.positive("kappa");
  defaults.sigma = j.positive("sigma");
  defaults.lambda = j.non_negative("lambda");
  model.epsilon = j.number("epsilon");
  if (!(model.epsilon > 0.0 && model.epsilon < 1.0))
    throw ScenarioError(j.path_of("epsilon"), "must be in (0, 1)");
  j.finish();
  return model;
}

coverage::Density parse_density(const json& doc, const std::string& path, int dim) {
  f::Object j(doc, path);
  coverage::Density density;
  density.base = j.non_negative("base");
  const std::string gp = j.path_of("gaussians");
  const json& gs = f::array(j.at("gaussians"), gp);
  for (std::size_t k = 0; k < gs.size(); ++k) {
    f::Object g(gs[k], f::index(gp, k));
    coverage::Gaussian gaussian;
    gaussian.mean = g.vector("mean", dim);
    gaussian.sigma = g.positive("sigma");
    gaussian.weight = g.non_negative("weight");
    g.finish();
    density.gaussians.push_back(std::move(gaussian));
  }
  j.finish();
  return density;
}

coverage::Camera parse_camera(const json& doc, const std::string& path, int dim,
                              const coverage::SensingParams& defaults, bool allow_unknown,
                              std::string& id) {
  f::Object j(doc, path);
  if (allow_unknown) j.allow_unknown();
  id = j.string("id");
  if (id.empty()) throw ScenarioError(j.path_of("id"), "must not be empty");
  coverage::Camera cam;
  cam.position = j.vector("position", dim);
  cam.direction = unit_direction(j.at("direction"), j.path_of("direction"), dim);
  cam.half_angle = half_angle(j.at("half_angle_deg"), j.path_of("half_angle_deg"));
  cam.params = defaults;
  j.read_positive("R", cam.params.R);
  j.read_positive("kappa", cam.params.kappa);
  j.read_positive("sigma", cam.params.sigma);
  j.read_non_negative("lambda", cam.params.lambda);
  if (j.has("limits")) {
    cam.limits = parse_limits(j.object("limits"), dim);
    const Eigen::VectorXd reachable =
        coverage::clamp_direction(cam.limits.direction, cam.direction);
    if (reachable.dot(cam.direction) < 1.0 - 1e-12) {
      throw ScenarioError(j.path_of("direction"), "outside the camera's direction limits");
    }
    if (cam.half_angle < cam.limits.alpha_min - 1e-12 ||
        cam.half_angle > cam.limits.alpha_max + 1e-12) {
      throw ScenarioError(j.path_of("half_angle_deg"), "outside limits.half_angle_deg");
    }
  }
  j.finish();
  try {
    coverage::validate(cam, dim);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(path, e.what());
  }
  return cam;
}

Scenario parse_scenario(const json& doc, const ParseOptions& options) {
  f::Object j(doc, "");
  Environment env = parse_environment(j.at("environment"), "environment", options.max_cells);
  const int dim = env.grid.dim();
  coverage::SensingParams defaults;
  const coverage::Model model = parse_model(j.at("model"), "model", defaults);
  coverage::Density density = parse_density(j.at("density"), "density", dim);
  const json& jc = f::array(j.at("cameras"), "cameras");
  // Other top-level members are not refused: a comment, a camsim scene's tags.
  std::vector<std::string> ids;
  std::vector<coverage::Camera> cameras;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < jc.size(); ++i) {
    std::string id;
    cameras.push_back(parse_camera(jc[i], f::index("cameras", i), dim, defaults,
                                   options.allow_unknown_camera_fields, id));
    check_outside_obstacles(cameras.back(), f::index("cameras", i), env.obstacles,
                            "environment.obstacles");
    if (!seen.insert(id).second) {
      throw ScenarioError(f::join(f::index("cameras", i), "id"), "duplicate id \"" + id + "\"");
    }
    ids.push_back(std::move(id));
  }
  return Scenario{make_site(std::move(env.grid), std::move(density), std::move(env.obstacles),
                            "environment.obstacles"),
                  model, std::move(ids), std::move(cameras)};
}

Scenario parse_scenario_text(const std::string& text, const ParseOptions& options) {
  return parse_scenario(f::parse(text, "(document)"), options);
}

}  // namespace ptzcov::scenario
