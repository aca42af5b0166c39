// Parses and validates a camsim scene; every error names the field and the reason.
#include "ptzcov/camsim/scene.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "ptzcov/drivers/calibration_json.hpp"

namespace ptzcov::camsim {

namespace {

using drivers::CalibrationJsonError;
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw SceneError(where + ": " + why);
}

const json& member(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object()) fail(where, "must be an object");
  auto it = obj.find(key);
  if (it == obj.end()) fail(where + "." + key, "missing");
  return *it;
}

double positive(const json& obj, const char* key, const std::string& where) {
  const double x = drivers::json_number(obj, key, where);
  if (!(x > 0.0)) fail(where + "." + key, "must be > 0");
  return x;
}

std::string text(const json& obj, const char* key, const std::string& where,
                 const std::string& fallback, bool required = false) {
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) fail(where + "." + key, "missing");
    return fallback;
  }
  if (!it->is_string()) fail(where + "." + key, "must be a string");
  return it->get<std::string>();
}

int positive_int(const json& obj, const char* key, const std::string& where) {
  const auto& v = member(obj, key, where);
  if (!v.is_number_integer() || v.get<long long>() <= 0 || v.get<long long>() > 8192) {
    fail(where + "." + key, "must be an integer in 1..8192");
  }
  return static_cast<int>(v.get<long long>());
}

void parse_environment(const json& j, Scene& s) {
  s.environment = member(j, "environment", "");
  s.model = member(j, "model", "");
  s.density = member(j, "density", "");
  if (!s.model.is_object()) fail("model", "must be an object");
  if (!s.density.is_object()) fail("density", "must be an object");
  s.room_min = drivers::json_vec3(member(s.environment, "min", "environment"), "environment.min");
  s.room_max = drivers::json_vec3(member(s.environment, "max", "environment"), "environment.max");
  if (!(s.room_min.array() < s.room_max.array()).all()) {
    fail("environment.max", "must exceed environment.min on every axis");
  }
  const auto& res = member(s.environment, "resolution", "environment");
  if (!res.is_array() || res.size() != 3) fail("environment.resolution", "must be three integers");
  for (const auto& r : res) {
    if (!r.is_number_integer() || r.get<long long>() < 1) {
      fail("environment.resolution", "must be positive integers");
    }
  }
}

// The scene's per-axis objects are calibration axes plus a speed.
drivers::AxisMap axis(const json& cam, const char* key, const std::string& where, double& speed) {
  const std::string w = where + "." + key;
  const auto& a = member(cam, key, where);
  drivers::AxisMap m = drivers::axis_from_json(a, w);
  speed = positive(a, "speed_deg_s", w) * kDeg * std::abs(m.native_per_radian());
  return m;
}

SimCamera parse_camera(const json& c, const std::string& w, const Scene& s) {
  SimCamera cam;
  cam.id = text(c, "id", w, "", true);
  if (cam.id.empty()) fail(w + ".id", "must not be empty");
  cam.cal.position = drivers::json_vec3(member(c, "position", w), w + ".position");
  if (!(cam.cal.position.array() > s.room_min.array()).all() ||
      !(cam.cal.position.array() < s.room_max.array()).all()) {
    fail(w + ".position",
         "must lie strictly inside the environment (the renderer looks out from it)");
  }
  cam.direction = drivers::json_vec3(member(c, "direction", w), w + ".direction");
  if (!(cam.direction.norm() > 0.0)) fail(w + ".direction", "must not be zero");
  cam.direction.normalize();
  cam.half_angle = drivers::json_number(c, "half_angle_deg", w) * kDeg;
  if (!(cam.half_angle > 0.0) || !(cam.half_angle < std::numbers::pi / 2)) {
    fail(w + ".half_angle_deg", "must be in (0, 90)");
  }
  cam.cal.mount = c.contains("mount") ? drivers::rotation_from_json(c["mount"], w + ".mount")
                                      : Eigen::Matrix3d::Identity();

  const std::string space = text(c, "pan_tilt_space", w, "generic");
  if (space == "generic") {
    cam.pan_tilt_space = kGenericPanTiltSpace;
  } else if (space == "degrees") {
    cam.pan_tilt_space = kDegreesPanTiltSpace;
  } else {
    fail(w + ".pan_tilt_space", "must be \"generic\" or \"degrees\"");
  }
  cam.zoom_space = kGenericZoomSpace;
  cam.cal.pan = axis(c, "pan", w, cam.pan_speed);
  cam.cal.tilt = axis(c, "tilt", w, cam.tilt_speed);
  if (space == "degrees") {
    for (const auto* a : {&cam.cal.pan, &cam.cal.tilt}) {
      if (std::abs(std::abs(a->native_per_radian()) * kDeg - 1.0) > 1e-9) {
        fail(w + ".pan_tilt_space", "\"degrees\" needs native ranges that are the angles");
      }
    }
  }

  const std::string zw = w + ".zoom";
  const auto& zoom = member(c, "zoom", w);
  const auto [zlo, zhi] = [&] {
    const auto& n = member(zoom, "native", zw);
    if (!n.is_array() || n.size() != 2 || !n[0].is_number() || !n[1].is_number() ||
        !(n[0].get<double>() < n[1].get<double>())) {
      fail(zw + ".native", "must be [min, max] with min < max");
    }
    return std::pair{n[0].get<double>(), n[1].get<double>()};
  }();
  cam.zoom_speed = positive(zoom, "speed_native_s", zw);
  if (zoom.contains("table")) {
    cam.cal.zoom = drivers::zoom_table_from_json(zoom["table"], zw + ".table");
    if (cam.cal.zoom.native_min() != zlo || cam.cal.zoom.native_max() != zhi) {
      fail(zw + ".table", "must start at native min and end at native max");
    }
  } else {
    const std::string lw = w + ".lens";
    const auto& lens = member(c, "lens", w);
    const drivers::Lens l{positive(lens, "wide_vfov_deg", lw) * kDeg,
                          positive(lens, "tele_vfov_deg", lw) * kDeg,
                          positive(lens, "zoom_ratio", lw)};
    if (!(l.wide_vfov < std::numbers::pi)) fail(lw + ".wide_vfov_deg", "must be below 180");
    if (!(l.tele_vfov < l.wide_vfov)) fail(lw + ".tele_vfov_deg", "must be below wide_vfov_deg");
    if (!(l.zoom_ratio > 1.0)) fail(lw + ".zoom_ratio", "must be > 1");
    cam.cal.zoom = drivers::default_zoom_table(l, zlo, zhi);
  }
  if (auto e = drivers::validate(cam.cal)) fail(w, *e);

  const auto& image = member(c, "image", w);
  cam.width = positive_int(image, "width", w + ".image");
  cam.height = positive_int(image, "height", w + ".image");
  const auto& cred = member(c, "credentials", w);
  cam.user = text(cred, "user", w + ".credentials", "", true);
  cam.password = text(cred, "password", w + ".credentials", "", true);
  if (cam.user.empty()) fail(w + ".credentials.user", "must not be empty");
  if (c.contains("clock_offset_s"))
    cam.clock_offset_s = drivers::json_number(c, "clock_offset_s", w);
  const json dev = c.value("device", json::object());
  const std::string dw = w + ".device";
  cam.device.manufacturer = text(dev, "manufacturer", dw, "ptzcov");
  cam.device.model = text(dev, "model", dw, "camsim PTZ");
  cam.device.firmware = text(dev, "firmware", dw, "camsim-0.1");
  cam.device.serial = text(dev, "serial", dw, "CAMSIM-" + cam.id);
  cam.initial = drivers::to_native(cam.cal, cam.direction, cam.half_angle);
  return cam;
}

Tag parse_tag(const json& t, const std::string& w) {
  Tag tag;
  const std::string family = text(t, "family", w, "tag36h11");
  if (family != "tag36h11") fail(w + ".family", "only tag36h11 is supported");
  const auto& id = member(t, "id", w);
  if (!id.is_number_integer() || id.get<long long>() < 0 || id.get<long long>() >= 587) {
    fail(w + ".id", "must be an integer in 0..586 (tag36h11)");
  }
  tag.id = static_cast<int>(id.get<long long>());
  tag.size = positive(t, "size_m", w);
  tag.position = drivers::json_vec3(member(t, "position", w), w + ".position");
  tag.rotation = t.contains("rotation")
                     ? drivers::rotation_from_json(t["rotation"], w + ".rotation")
                     : Eigen::Matrix3d::Identity();
  return tag;
}

}  // namespace

Scene parse_scene(const json& j) {
  if (!j.is_object()) fail("(root)", "must be an object");
  Scene s;
  try {
    parse_environment(j, s);
    const auto& cams = member(j, "cameras", "");
    if (!cams.is_array() || cams.empty()) fail("cameras", "must be a non-empty array");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < cams.size(); ++i) {
      const std::string w = "cameras[" + std::to_string(i) + "]";
      s.cameras.push_back(parse_camera(cams[i], w, s));
      if (!ids.insert(s.cameras.back().id).second) fail(w + ".id", "duplicate id");
    }
    if (j.contains("tags")) {
      const auto& tags = j["tags"];
      if (!tags.is_array()) fail("tags", "must be an array");
      for (std::size_t i = 0; i < tags.size(); ++i) {
        s.tags.push_back(parse_tag(tags[i], "tags[" + std::to_string(i) + "]"));
      }
    }
  } catch (const CalibrationJsonError& e) {
    throw SceneError(e.what());
  }
  return s;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open");
  std::stringstream buf;
  buf << in.rdbuf();
  json j = json::parse(buf.str(), nullptr, false);
  if (j.is_discarded()) throw SceneError(path + ": not valid JSON");
  return parse_scene(j);
}

}  // namespace ptzcov::camsim
