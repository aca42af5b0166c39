// Reads and writes Calibration as JSON, naming the offending field on every error.
#include "ptzcov/drivers/calibration_json.hpp"

#include <cmath>
#include <numbers>

namespace ptzcov::drivers {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw CalibrationJsonError(where + ": " + why);
}

std::string join(const std::string& where, const char* key) {
  return where.empty() ? std::string(key) : where + "." + key;
}

const nlohmann::json& member(const nlohmann::json& obj, const char* key, const std::string& where) {
  if (!obj.is_object()) fail(where, "must be an object");
  auto it = obj.find(key);
  if (it == obj.end()) fail(join(where, key), "missing");
  return *it;
}

double number(const nlohmann::json& v, const std::string& where) {
  if (!v.is_number()) fail(where, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(where, "must be finite");
  return x;
}

std::pair<double, double> pair_of(const nlohmann::json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2) fail(where, "must be an array of two numbers");
  return {number(v[0], where + "[0]"), number(v[1], where + "[1]")};
}

}  // namespace

double json_number(const nlohmann::json& obj, const char* key, const std::string& where) {
  return number(member(obj, key, where), join(where, key));
}

Eigen::Vector3d json_vec3(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) fail(where, "must be an array of three numbers");
  return {number(value[0], where + "[0]"), number(value[1], where + "[1]"),
          number(value[2], where + "[2]")};
}

Eigen::Matrix3d rotation_from_json(const nlohmann::json& value, const std::string& where) {
  if (!value.is_object()) fail(where, "must be an object");
  if (value.contains("matrix")) {
    const auto& m = value["matrix"];
    const std::string w = join(where, "matrix");
    if (!m.is_array() || m.size() != 3) fail(w, "must be three rows of three numbers");
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) {
      r.row(i) = json_vec3(m[static_cast<std::size_t>(i)], w + "[" + std::to_string(i) + "]");
    }
    if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
        std::abs(r.determinant() - 1.0) > 1e-6) {
      fail(w, "must be a rotation (orthonormal, determinant +1)");
    }
    return r;
  }
  auto angle = [&](const char* key) {
    return value.contains(key) ? json_number(value, key, where) * kDeg : 0.0;
  };
  return rotation_ypr(angle("yaw_deg"), angle("pitch_deg"), angle("roll_deg"));
}

AxisMap axis_from_json(const nlohmann::json& value, const std::string& where) {
  AxisMap a;
  std::tie(a.native_min, a.native_max) =
      pair_of(member(value, "native", where), join(where, "native"));
  if (!(a.native_min < a.native_max)) fail(join(where, "native"), "min must be below max");
  const auto [lo, hi] = pair_of(member(value, "angle_deg", where), join(where, "angle_deg"));
  if (lo == hi) fail(join(where, "angle_deg"), "the two ends must differ");
  a.angle_at_min = lo * kDeg;
  a.angle_at_max = hi * kDeg;
  return a;
}

ZoomTable zoom_table_from_json(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array() || value.size() < 2)
    fail(where, "must be an array of >= 2 [zoom, alpha_deg]");
  ZoomTable t;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const auto [z, a] = pair_of(value[i], where + "[" + std::to_string(i) + "]");
    t.points.emplace_back(z, a * kDeg);
  }
  return t;
}

Calibration calibration_from_json(const nlohmann::json& value, const Eigen::Vector3d& position,
                                  const std::string& where) {
  Calibration c;
  c.position = position;
  c.mount = rotation_from_json(member(value, "mount", where), join(where, "mount"));
  c.pan = axis_from_json(member(value, "pan", where), join(where, "pan"));
  c.tilt = axis_from_json(member(value, "tilt", where), join(where, "tilt"));
  const auto& zoom = member(value, "zoom", where);
  c.zoom = zoom_table_from_json(member(zoom, "table", join(where, "zoom")),
                                join(join(where, "zoom"), "table"));
  if (auto e = validate(c)) fail(where, *e);
  return c;
}

nlohmann::json calibration_to_json(const Calibration& cal) {
  nlohmann::json m = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    m.push_back({cal.mount(i, 0), cal.mount(i, 1), cal.mount(i, 2)});
  }
  auto axis = [](const AxisMap& a) {
    return nlohmann::json{{"native", {a.native_min, a.native_max}},
                          {"angle_deg", {a.angle_at_min / kDeg, a.angle_at_max / kDeg}}};
  };
  nlohmann::json table = nlohmann::json::array();
  for (const auto& [z, a] : cal.zoom.points) table.push_back({z, a / kDeg});
  return {{"mount", {{"matrix", m}}},
          {"pan", axis(cal.pan)},
          {"tilt", axis(cal.tilt)},
          {"zoom", {{"table", table}}}};
}

}  // namespace ptzcov::drivers
