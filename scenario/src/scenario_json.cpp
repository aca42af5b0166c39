#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "json_fields.hpp"
#include "ptzcov/coverage/limits.hpp"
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

double positive(const json& obj, const std::string& path, std::string_view key) {
  const double v = f::number(f::required(obj, path, key), f::join(path, key));
  if (!(v > 0.0)) throw ScenarioError(f::join(path, key), "must be > 0");
  return v;
}

double non_negative(const json& obj, const std::string& path, std::string_view key) {
  const double v = f::number(f::required(obj, path, key), f::join(path, key));
  if (!(v >= 0.0)) throw ScenarioError(f::join(path, key), "must be >= 0");
  return v;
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

coverage::CameraLimits parse_limits(const json& j, const std::string& path, int dim) {
  f::object(j, path);
  f::reject_unknown(j, path, {"half_angle_deg", "cone", "pan_tilt"});
  coverage::CameraLimits limits;
  if (const json* h = f::optional(j, "half_angle_deg")) {
    std::tie(limits.alpha_min, limits.alpha_max) =
        degree_range(*h, f::join(path, "half_angle_deg"), 0.0, 90.0);
  }
  if (f::optional(j, "cone") != nullptr && f::optional(j, "pan_tilt") != nullptr) {
    throw ScenarioError(f::join(path, "cone"), "give either cone or pan_tilt, not both");
  }
  if (const json* c = f::optional(j, "cone")) {
    const std::string cp = f::join(path, "cone");
    f::object(*c, cp);
    f::reject_unknown(*c, cp, {"axis", "half_angle_deg"});
    coverage::ConeLimit cone;
    cone.axis = unit_direction(f::required(*c, cp, "axis"), f::join(cp, "axis"), dim);
    const std::string hp = f::join(cp, "half_angle_deg");
    const double deg = f::number(f::required(*c, cp, "half_angle_deg"), hp);
    if (!(deg >= 0.0 && deg <= 180.0)) throw ScenarioError(hp, "must be in [0, 180] degrees");
    cone.half_angle = radians(deg);
    limits.direction = cone;
  }
  if (const json* pt = f::optional(j, "pan_tilt")) {
    const std::string pp = f::join(path, "pan_tilt");
    f::object(*pt, pp);
    coverage::PanTiltLimit limit;
    limit.frame.resize(dim, dim);
    if (dim == 2) {
      f::reject_unknown(*pt, pp, {"forward", "pan_deg"});
      const Eigen::VectorXd fw =
          unit_direction(f::required(*pt, pp, "forward"), f::join(pp, "forward"), 2);
      limit.frame.col(0) = fw;
      limit.frame(0, 1) = -fw[1];  // left: forward turned by +90 degrees
      limit.frame(1, 1) = fw[0];
    } else {
      f::reject_unknown(*pt, pp, {"forward", "up", "pan_deg", "tilt_deg"});
      const Eigen::Vector3d up = unit_direction(f::required(*pt, pp, "up"), f::join(pp, "up"), 3);
      Eigen::Vector3d fw =
          unit_direction(f::required(*pt, pp, "forward"), f::join(pp, "forward"), 3);
      fw -= fw.dot(up) * up;  // the mount's forward lies in its horizontal plane
      if (fw.norm() < 1e-9)
        throw ScenarioError(f::join(pp, "forward"), "must not be parallel to up");
      fw.normalize();
      limit.frame.col(0) = fw;
      limit.frame.col(1) = up.cross(fw);
      limit.frame.col(2) = up;
      if (const json* t = f::optional(*pt, "tilt_deg")) {
        std::tie(limit.tilt_min, limit.tilt_max) =
            degree_range(*t, f::join(pp, "tilt_deg"), -90.0, 90.0);
      }
    }
    if (const json* p = f::optional(*pt, "pan_deg")) {
      std::tie(limit.pan_min, limit.pan_max) =
          degree_range(*p, f::join(pp, "pan_deg"), -720.0, 720.0);
    }
    limits.direction = limit;
  }
  return limits;
}

}  // namespace

coverage::Grid parse_environment(const json& j, const std::string& path, std::int64_t max_cells) {
  f::object(j, path);
  f::reject_unknown(j, path, {"min", "max", "resolution"});
  const json& jmin = f::array(f::required(j, path, "min"), f::join(path, "min"));
  const int dim = static_cast<int>(jmin.size());
  if (dim != 2 && dim != 3) throw ScenarioError(f::join(path, "min"), "expected 2 or 3 numbers");
  const Eigen::VectorXd lo = f::vector(jmin, f::join(path, "min"), dim);
  const Eigen::VectorXd hi = f::vector(f::required(j, path, "max"), f::join(path, "max"), dim);
  const std::string rp = f::join(path, "resolution");
  const json& jres = f::array(f::required(j, path, "resolution"), rp);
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
      throw ScenarioError(f::index(f::join(path, "max"), static_cast<std::size_t>(d)),
                          "must exceed min");
    }
  }
  return coverage::Grid(lo, hi, res, max_cells);
}

coverage::Model parse_model(const json& j, const std::string& path,
                            coverage::SensingParams& defaults) {
  f::object(j, path);
  f::reject_unknown(j, path, {"sensing", "R", "kappa", "sigma", "lambda", "epsilon"});
  coverage::Model model;
  const std::string sp = f::join(path, "sensing");
  const std::string sensing = f::string(f::required(j, path, "sensing"), sp);
  if (sensing == "unlimited") {
    model.sensing = coverage::Sensing::kUnlimited;
  } else if (sensing == "limited") {
    model.sensing = coverage::Sensing::kLimited;
  } else {
    throw ScenarioError(sp, "must be \"unlimited\" or \"limited\", got \"" + sensing + "\"");
  }
  defaults.R = positive(j, path, "R");
  defaults.kappa = positive(j, path, "kappa");
  defaults.sigma = positive(j, path, "sigma");
  defaults.lambda = non_negative(j, path, "lambda");
  const std::string ep = f::join(path, "epsilon");
  model.epsilon = f::number(f::required(j, path, "epsilon"), ep);
  if (!(model.epsilon > 0.0 && model.epsilon < 1.0)) throw ScenarioError(ep, "must be in (0, 1)");
  return model;
}

coverage::Density parse_density(const json& j, const std::string& path, int dim) {
  f::object(j, path);
  f::reject_unknown(j, path, {"base", "gaussians"});
  coverage::Density density;
  density.base = non_negative(j, path, "base");
  const std::string gp = f::join(path, "gaussians");
  const json& gs = f::array(f::required(j, path, "gaussians"), gp);
  for (std::size_t k = 0; k < gs.size(); ++k) {
    const std::string at = f::index(gp, k);
    f::object(gs[k], at);
    f::reject_unknown(gs[k], at, {"mean", "sigma", "weight"});
    coverage::Gaussian g;
    g.mean = f::vector(f::required(gs[k], at, "mean"), f::join(at, "mean"), dim);
    g.sigma = positive(gs[k], at, "sigma");
    g.weight = non_negative(gs[k], at, "weight");
    density.gaussians.push_back(std::move(g));
  }
  return density;
}

coverage::Camera parse_camera(const json& j, const std::string& path, int dim,
                              const coverage::SensingParams& defaults, bool allow_unknown,
                              std::string& id) {
  f::object(j, path);
  if (!allow_unknown) {
    f::reject_unknown(j, path,
                      {"id", "position", "direction", "half_angle_deg", "R", "kappa", "sigma",
                       "lambda", "limits"});
  }
  id = f::string(f::required(j, path, "id"), f::join(path, "id"));
  if (id.empty()) throw ScenarioError(f::join(path, "id"), "must not be empty");
  coverage::Camera cam;
  cam.position = f::vector(f::required(j, path, "position"), f::join(path, "position"), dim);
  cam.direction =
      unit_direction(f::required(j, path, "direction"), f::join(path, "direction"), dim);
  cam.half_angle =
      half_angle(f::required(j, path, "half_angle_deg"), f::join(path, "half_angle_deg"));
  cam.params = defaults;
  if (f::optional(j, "R") != nullptr) cam.params.R = positive(j, path, "R");
  if (f::optional(j, "kappa") != nullptr) cam.params.kappa = positive(j, path, "kappa");
  if (f::optional(j, "sigma") != nullptr) cam.params.sigma = positive(j, path, "sigma");
  if (f::optional(j, "lambda") != nullptr) cam.params.lambda = non_negative(j, path, "lambda");
  if (const json* l = f::optional(j, "limits")) {
    cam.limits = parse_limits(*l, f::join(path, "limits"), dim);
    const Eigen::VectorXd reachable =
        coverage::clamp_direction(cam.limits.direction, cam.direction);
    if (reachable.dot(cam.direction) < 1.0 - 1e-12) {
      throw ScenarioError(f::join(path, "direction"), "outside the camera's direction limits");
    }
    if (cam.half_angle < cam.limits.alpha_min - 1e-12 ||
        cam.half_angle > cam.limits.alpha_max + 1e-12) {
      throw ScenarioError(f::join(path, "half_angle_deg"), "outside limits.half_angle_deg");
    }
  }
  try {
    coverage::validate(cam, dim);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(path, e.what());
  }
  return cam;
}

Scenario parse_scenario(const json& doc, const ParseOptions& options) {
  f::object(doc, "");
  coverage::Grid grid =
      parse_environment(f::required(doc, "", "environment"), "environment", options.max_cells);
  const int dim = grid.dim();
  coverage::SensingParams defaults;
  const coverage::Model model = parse_model(f::required(doc, "", "model"), "model", defaults);
  coverage::Density density = parse_density(f::required(doc, "", "density"), "density", dim);
  const json& jc = f::array(f::required(doc, "", "cameras"), "cameras");
  std::vector<std::string> ids;
  std::vector<coverage::Camera> cameras;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < jc.size(); ++i) {
    std::string id;
    cameras.push_back(parse_camera(jc[i], f::index("cameras", i), dim, defaults,
                                   options.allow_unknown_camera_fields, id));
    if (!seen.insert(id).second) {
      throw ScenarioError(f::join(f::index("cameras", i), "id"), "duplicate id \"" + id + "\"");
    }
    ids.push_back(std::move(id));
  }
  return Scenario{coverage::Site(std::move(grid), std::move(density)), model, std::move(ids),
                  std::move(cameras)};
}

Scenario parse_scenario_text(const std::string& text, const ParseOptions& options) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw ScenarioError("(document)", std::string("malformed JSON: ") + e.what());
  }
  return parse_scenario(doc, options);
}

}  // namespace ptzcov::scenario
