// Parses and validates a camsim scene; every error names the field and the reason.
#include "ptzcov/camsim/scene.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "personalities.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::camsim {

namespace {

namespace f = fields;
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;

int image_size(f::Object& image, const char* key) {
  return static_cast<int>(f::integer(image.at(key), image.path_of(key), 1, 8192));
}

void parse_environment(f::Object& root, Scene& s) {
  s.environment = root.at("environment");
  s.model = root.at("model");
  s.density = root.at("density");
  if (!s.model.is_object()) throw SceneError("model", "must be an object");
  if (!s.density.is_object()) throw SceneError("density", "must be an object");
  f::Object env(s.environment, "environment");
  env.allow_unknown();  // the scenario parser checks the rest of it
  s.room_min = env.vec3("min");
  s.room_max = env.vec3("max");
  if (!(s.room_min.array() < s.room_max.array()).all()) {
    throw SceneError("environment.max", "must exceed environment.min on every axis");
  }
  const json& res = env.at("resolution");
  if (!res.is_array() || res.size() != 3)
    throw SceneError("environment.resolution", "must be three integers");
  for (std::size_t d = 0; d < 3; ++d) f::integer(res[d], f::index("environment.resolution", d), 1);
  if (const json* boxes = env.find("obstacles"))
    s.obstacles = scenario::parse_obstacles(*boxes, env.path_of("obstacles"), 3);
}

// The scene's per-axis objects are calibration axes plus a speed.
drivers::AxisMap axis(f::Object& cam, const char* key, double& speed) {
  f::Object a = cam.object(key);
  const drivers::AxisMap m = drivers::axis_from_json(a);
  speed = a.positive("speed_deg_s") * kDeg * std::abs(m.native_per_radian());
  a.finish();
  return m;
}

// The zoom table as given, or the lens law between the native ends.
drivers::ZoomTable zoom_table(f::Object& c, f::Object& zoom, std::pair<double, double> native) {
  if (const json* table = zoom.find("table")) {
    drivers::ZoomTable t = drivers::zoom_table_from_json(*table, zoom.path_of("table"));
    if (t.native_min() != native.first || t.native_max() != native.second) {
      throw SceneError(zoom.path_of("table"), "must start at native min and end at native max");
    }
    return t;
  }
  f::Object lens = c.object("lens");
  const drivers::Lens l{lens.positive("wide_vfov_deg") * kDeg,
                        lens.positive("tele_vfov_deg") * kDeg, lens.positive("zoom_ratio")};
  if (!(l.wide_vfov < std::numbers::pi))
    throw SceneError(lens.path_of("wide_vfov_deg"), "must be below 180");
  if (!(l.tele_vfov < l.wide_vfov))
    throw SceneError(lens.path_of("tele_vfov_deg"), "must be below wide_vfov_deg");
  if (!(l.zoom_ratio > 1.0)) throw SceneError(lens.path_of("zoom_ratio"), "must be > 1");
  lens.finish();
  return drivers::default_zoom_table(l, native.first, native.second);
}

SimCamera parse_camera(const json& doc, const std::string& w, const Scene& s) {
  f::Object c(doc, w);
  SimCamera cam;
  cam.id = c.string("id");
  if (cam.id.empty()) throw SceneError(c.path_of("id"), "must not be empty");
  std::string protocol = "onvif";
  c.read_string("protocol", protocol);
  if (protocol == "vapix") {
    cam.protocol = Protocol::kVapix;
  } else if (protocol == "isapi") {
    cam.protocol = Protocol::kIsapi;
  } else if (protocol != "onvif") {
    throw SceneError(c.path_of("protocol"), "must be \"onvif\", \"vapix\" or \"isapi\"");
  }
  if (const json* options = c.find("protocol_options")) {
    if (cam.protocol == Protocol::kOnvif)
      throw SceneError(c.path_of("protocol_options"), "only for \"vapix\" and \"isapi\"");
    if (!options->is_object()) throw SceneError(c.path_of("protocol_options"), "must be an object");
    cam.protocol_options = *options;
  }
  if (c.has("absolute")) {
    if (cam.protocol == Protocol::kOnvif)
      throw SceneError(c.path_of("absolute"), "only for \"vapix\" and \"isapi\"");
    f::Object a = c.object("absolute");
    a.read_boolean("pan", cam.absolute_pan);
    a.read_boolean("tilt", cam.absolute_tilt);
    a.read_boolean("zoom", cam.absolute_zoom);
    a.finish();
    if (!cam.absolute_pan && !cam.absolute_tilt && !cam.absolute_zoom)
      throw SceneError(c.path_of("absolute"), "a PTZ camera moves at least one axis");
  }
  cam.cal.position = c.vec3("position");
  if (!(cam.cal.position.array() > s.room_min.array()).all() ||
      !(cam.cal.position.array() < s.room_max.array()).all()) {
    throw SceneError(c.path_of("position"),
                     "must lie strictly inside the environment (the renderer looks out from it)");
  }
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    if (coverage::contains(s.obstacles[k], cam.cal.position)) {
      throw SceneError(c.path_of("position"), "inside " + f::index("environment.obstacles", k) +
                                                  " (a camera must stand outside every obstacle)");
    }
  }
  cam.direction = c.vec3("direction");
  if (!(cam.direction.norm() > 0.0)) throw SceneError(c.path_of("direction"), "must not be zero");
  cam.direction.normalize();
  cam.half_angle = c.number("half_angle_deg") * kDeg;
  if (!(cam.half_angle > 0.0) || !(cam.half_angle < std::numbers::pi / 2)) {
    throw SceneError(c.path_of("half_angle_deg"), "must be in (0, 90)");
  }
  cam.cal.mount = c.has("mount") ? drivers::rotation_from_json(c.at("mount"), c.path_of("mount"))
                                 : Eigen::Matrix3d::Identity();

  std::string space = "generic";
  c.read_string("pan_tilt_space", space);
  if (space == "generic") {
    cam.pan_tilt_space = kGenericPanTiltSpace;
  } else if (space == "degrees") {
    cam.pan_tilt_space = kDegreesPanTiltSpace;
  } else {
    throw SceneError(c.path_of("pan_tilt_space"), "must be \"generic\" or \"degrees\"");
  }
  cam.zoom_space = kGenericZoomSpace;
  cam.cal.pan = axis(c, "pan", cam.pan_speed);
  cam.cal.tilt = axis(c, "tilt", cam.tilt_speed);
  if (space == "degrees") {
    for (const auto* a : {&cam.cal.pan, &cam.cal.tilt}) {
      if (std::abs(std::abs(a->native_per_radian()) * kDeg - 1.0) > 1e-9) {
        throw SceneError(c.path_of("pan_tilt_space"),
                         "\"degrees\" needs native ranges that are the angles");
      }
    }
  }

  f::Object zoom = c.object("zoom");
  const Eigen::VectorXd native = f::vector(zoom.at("native"), zoom.path_of("native"), 2);
  if (!(native[0] < native[1]))
    throw SceneError(zoom.path_of("native"), "must be [min, max] with min < max");
  cam.zoom_speed = zoom.positive("speed_native_s");
  cam.cal.zoom = zoom_table(c, zoom, {native[0], native[1]});
  zoom.finish();
  if (auto e = drivers::validate(cam.cal)) throw SceneError(w, *e);

  f::Object image = c.object("image");
  cam.width = image_size(image, "width");
  cam.height = image_size(image, "height");
  image.finish();
  f::Object cred = c.object("credentials");
  cam.user = cred.string("user");
  cam.password = cred.string("password");
  if (cam.user.empty()) throw SceneError(cred.path_of("user"), "must not be empty");
  cred.finish();
  c.read_number("clock_offset_s", cam.clock_offset_s);
  cam.device = {"ptzcov", "camsim PTZ", "camsim-0.1", "CAMSIM-" + cam.id};
  if (c.has("device")) {
    f::Object dev = c.object("device");
    dev.read_string("manufacturer", cam.device.manufacturer);
    dev.read_string("model", cam.device.model);
    dev.read_string("firmware", cam.device.firmware);
    dev.read_string("serial", cam.device.serial);
    dev.finish();
  }
  // A scene camera is also a scenario camera (ptzcov simulate --scene): those fields are the
  // scenario parser's to check.
  for (const char* scenario_field : {"R", "kappa", "sigma", "lambda", "limits"})
    (void)c.find(scenario_field);
  c.finish();
  // The vendor interfaces report angles in fixed units: the scene's native ranges must be them.
  if (cam.protocol == Protocol::kVapix) check_vapix_camera(cam, w);
  if (cam.protocol == Protocol::kIsapi) check_isapi_camera(cam, w);
  cam.initial = drivers::to_native(cam.cal, cam.direction, cam.half_angle);
  return cam;
}

}  // namespace

const char* to_string(Protocol protocol) noexcept {
  switch (protocol) {
    case Protocol::kOnvif:
      return "onvif";
    case Protocol::kVapix:
      return "vapix";
    case Protocol::kIsapi:
      return "isapi";
  }
  return "onvif";
}

Tag parse_tag(const json& doc, const std::string& w) {
  f::Object t(doc, w);
  Tag tag;
  t.read_string("family", tag.family);
  if (tag.family != "tag36h11") throw SceneError(t.path_of("family"), "only tag36h11 is supported");
  const json& id = t.at("id");
  if (!id.is_number_integer() || id.get<long long>() < 0 || id.get<long long>() >= 587) {
    throw SceneError(t.path_of("id"), "must be an integer in 0..586 (tag36h11)");
  }
  tag.id = static_cast<int>(id.get<long long>());
  tag.size = t.positive("size_m");
  tag.position = t.vec3("position");
  tag.rotation = t.has("rotation")
                     ? drivers::rotation_from_json(t.at("rotation"), t.path_of("rotation"))
                     : Eigen::Matrix3d::Identity();
  t.finish();
  return tag;
}

Scene parse_scene(const json& j) {
  f::Object root(j, "");
  Scene s;
  parse_environment(root, s);
  const json& cams = root.at("cameras");
  if (!cams.is_array() || cams.empty()) throw SceneError("cameras", "must be a non-empty array");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const std::string w = f::index("cameras", i);
    s.cameras.push_back(parse_camera(cams[i], w, s));
    if (!ids.insert(s.cameras.back().id).second) throw SceneError(w + ".id", "duplicate id");
  }
  if (const json* tags = root.find("tags")) {
    f::array(*tags, "tags");
    for (std::size_t i = 0; i < tags->size(); ++i)
      s.tags.push_back(parse_tag((*tags)[i], f::index("tags", i)));
  }
  // Other top-level members (a comment) are not refused, as in a scenario file.
  return s;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, "cannot open");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_scene(f::parse(buf.str(), path));
}

}  // namespace ptzcov::camsim
