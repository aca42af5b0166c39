// Writes the daemon's view of the simulated cameras: where to reach them, their calibration, and
// for a scene with tags what to look for instead of the tags' density.
#include "ptzcov/camsim/ptzcovd_config.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "ptzcov/drivers/calibration_json.hpp"

namespace ptzcov::camsim {

namespace {

using nlohmann::json;

// A density Gaussian this close to a tag is taken for that tag's component of (33).
constexpr double kAtTagM = 0.05;
// The paper's (33) when the scene's density says nothing about its tags.
constexpr double kPaperWeight = 10.0;
constexpr double kPaperSigma = 0.8;

// The scene's density is passed through unparsed (the daemon validates it): malformed entries
// are skipped here, not reported.
std::optional<std::pair<double, double>> gaussian_at(const json& density,
                                                     const Eigen::Vector3d& at) {
  const json* gaussians =
      density.is_object() && density.contains("gaussians") ? &density.at("gaussians") : nullptr;
  if (gaussians == nullptr || !gaussians->is_array()) return std::nullopt;
  for (const json& g : *gaussians) {
    if (!g.is_object()) continue;
    const json& mean = g.value("mean", json());
    const json& weight = g.value("weight", json());
    const json& sigma = g.value("sigma", json());
    if (!mean.is_array() || mean.size() != 3 || !weight.is_number() || !sigma.is_number()) continue;
    if (!std::all_of(mean.begin(), mean.end(), [](const json& v) { return v.is_number(); }))
      continue;
    const Eigen::Vector3d m(mean[0].get<double>(), mean[1].get<double>(), mean[2].get<double>());
    if ((m - at).norm() <= kAtTagM) return std::pair{weight.get<double>(), sigma.get<double>()};
  }
  return std::nullopt;
}

// The mount as an integrator of a camera that cannot pan (and tilt) would give it: turned so
// that its pan 0 (tilt 0) is where the camera looks, since the daemon reads such an axis as 0.
// A camera that tilts but cannot pan keeps its tilt map, which the turn about the pan axis
// leaves alone; one that pans but cannot tilt keeps the scene's mount (its view is then off by
// its fixed tilt: not a unit anyone makes).
json mount_of_view(const SimCamera& c) {
  Eigen::Matrix3d mount = c.cal.mount;
  if (!c.absolute_pan) {
    const double pan = c.cal.pan.to_angle(c.initial.pan);
    const double tilt = c.absolute_tilt ? 0.0 : c.cal.tilt.to_angle(c.initial.tilt);
    mount = mount * drivers::rotation_ypr(pan, -tilt, 0.0);
  }
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({mount(i, 0), mount(i, 1), mount(i, 2)});
  return {{"matrix", rows}};
}

// What the daemon is told of a camera's calibration: all of it over ONVIF, whose generic spaces
// say nothing about angles; over the vendor interfaces only what the camera does not report
// (its mount, and for ISAPI, which reports no angle of view, the zoom table).
json calibration_for(const SimCamera& c) {
  json full = drivers::calibration_to_json(c.cal);
  switch (c.protocol) {
    case Protocol::kOnvif:
      return full;
    case Protocol::kVapix:
      return {{"mount", mount_of_view(c)}};
    case Protocol::kIsapi:
      return {{"mount", mount_of_view(c)}, {"zoom", full["zoom"]}};
  }
  return full;
}

}  // namespace

json tags_section(const Scene& scene) {
  if (scene.tags.empty()) return json::object();
  json families = json::array();
  for (const Tag& t : scene.tags) {
    if (std::find(families.begin(), families.end(), t.family) == families.end())
      families.push_back(t.family);
  }
  const auto smallest =
      std::min_element(scene.tags.begin(), scene.tags.end(),
                       [](const Tag& a, const Tag& b) { return a.size < b.size; });
  const bool one_size = std::all_of(scene.tags.begin(), scene.tags.end(),
                                    [&](const Tag& t) { return t.size == smallest->size; });
  json section = {{"families", families}, {"size_m", smallest->size}};
  if (!one_size) {
    json sizes = json::array();
    for (std::size_t i = 0; i < scene.tags.size(); ++i) {
      const Tag& t = scene.tags[i];
      // A second tag with the same family and id (the daemon could not tell them apart) is the
      // first one's size.
      const bool seen =
          std::any_of(scene.tags.begin(), scene.tags.begin() + std::ptrdiff_t(i),
                      [&](const Tag& o) { return o.family == t.family && o.id == t.id; });
      if (!seen) sizes.push_back({{"family", t.family}, {"id", t.id}, {"size_m", t.size}});
    }
    section["sizes"] = sizes;
  }
  std::pair component{kPaperWeight, kPaperSigma};
  for (const Tag& t : scene.tags) {
    if (const auto g = gaussian_at(scene.density, t.position)) {
      component = *g;
      break;
    }
  }
  section["density"] = {{"weight", component.first}, {"sigma", component.second}};
  section["scan"] = {{"on_start", true}};
  return section;
}

json ptzcovd_config(const Scene& scene, const std::string& host, int port_base,
                    const std::vector<std::size_t>& served, bool find_tags) {
  json cameras = json::array();
  for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
    if (!served.empty() && std::find(served.begin(), served.end(), i) == served.end()) continue;
    const auto& c = scene.cameras[i];
    const auto& p = c.cal.position;
    const std::string base =
        "http://" + host + ":" + std::to_string(port_base + static_cast<int>(i));
    json entry = {{"id", c.id},
                  {"position", {p.x(), p.y(), p.z()}},
                  {"driver", to_string(c.protocol)},
                  {"url", c.protocol == Protocol::kOnvif ? base + "/onvif/device_service" : base},
                  {"user", c.user},
                  {"password", c.password},
                  {"calibration", calibration_for(c)}};
    cameras.push_back(std::move(entry));
  }
  json config = {{"environment", scene.environment},
                 {"model", scene.model},
                 {"density", scene.density},
                 {"cameras", cameras}};
  if (find_tags && !scene.tags.empty()) {
    config["density"]["gaussians"] = json::array();
    config["tags"] = tags_section(scene);
  }
  return config;
}

}  // namespace ptzcov::camsim
