// Reads and writes Calibration as JSON, naming the offending field on every error.
#include "ptzcov/drivers/calibration_json.hpp"

#include <cmath>
#include <numbers>

namespace ptzcov::drivers {

namespace {

namespace f = fields;
constexpr double kDeg = std::numbers::pi / 180.0;

std::pair<double, double> pair_of(const nlohmann::json& v, const std::string& where) {
  const Eigen::VectorXd p = f::vector(v, where, 2);
  return {p[0], p[1]};
}

}  // namespace

Eigen::Matrix3d rotation_from_json(const nlohmann::json& value, const std::string& where) {
  f::Object j(value, where);
  if (const nlohmann::json* m = j.find("matrix")) {
    const std::string w = j.path_of("matrix");
    if (!m->is_array() || m->size() != 3)
      throw f::FieldError(w, "must be three rows of three numbers");
    Eigen::Matrix3d r;
    for (std::size_t i = 0; i < 3; ++i)
      r.row(static_cast<Eigen::Index>(i)) = f::vec3((*m)[i], f::index(w, i));
    if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
        std::abs(r.determinant() - 1.0) > 1e-6) {
      throw f::FieldError(w, "must be a rotation (orthonormal, determinant +1)");
    }
    j.finish();
    return r;
  }
  double yaw = 0.0, pitch = 0.0, roll = 0.0;
  j.read_number("yaw_deg", yaw);
  j.read_number("pitch_deg", pitch);
  j.read_number("roll_deg", roll);
  j.finish();
  return rotation_ypr(yaw * kDeg, pitch * kDeg, roll * kDeg);
}

AxisMap axis_from_json(fields::Object& j) {
  AxisMap a;
  std::tie(a.native_min, a.native_max) = pair_of(j.at("native"), j.path_of("native"));
  if (!(a.native_min < a.native_max))
    throw f::FieldError(j.path_of("native"), "min must be below max");
  const auto [lo, hi] = pair_of(j.at("angle_deg"), j.path_of("angle_deg"));
  if (lo == hi) throw f::FieldError(j.path_of("angle_deg"), "the two ends must differ");
  a.angle_at_min = lo * kDeg;
  a.angle_at_max = hi * kDeg;
  return a;
}

ZoomTable zoom_table_from_json(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array() || value.size() < 2)
    throw f::FieldError(where, "must be an array of >= 2 [zoom, alpha_deg]");
  ZoomTable t;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const auto [z, a] = pair_of(value[i], f::index(where, i));
    t.points.emplace_back(z, a * kDeg);
  }
  return t;
}

Calibration calibration_from_json(const nlohmann::json& value, const Eigen::Vector3d& position,
                                  const std::string& where) {
  f::Object j(value, where);
  Calibration c;
  c.position = position;
  c.mount = rotation_from_json(j.at("mount"), j.path_of("mount"));
  for (auto [key, axis] : {std::pair{"pan", &c.pan}, std::pair{"tilt", &c.tilt}}) {
    f::Object a = j.object(key);
    *axis = axis_from_json(a);
    a.finish();
  }
  f::Object zoom = j.object("zoom");
  c.zoom = zoom_table_from_json(zoom.at("table"), zoom.path_of("table"));
  zoom.finish();
  j.finish();
  if (auto e = validate(c)) throw f::FieldError(where, *e);
  return c;
}

CalibrationSpec calibration_spec_from_json(const nlohmann::json& value,
                                           const Eigen::Vector3d& position,
                                           const std::string& where) {
  f::Object j(value, where);
  CalibrationSpec spec;
  spec.position = position;
  if (j.has("mount")) spec.mount = rotation_from_json(j.at("mount"), j.path_of("mount"));
  for (auto [key, axis] : {std::pair{"pan", &spec.pan}, std::pair{"tilt", &spec.tilt}}) {
    if (!j.has(key)) continue;
    f::Object a = j.object(key);
    *axis = axis_from_json(a);
    a.finish();
  }
  if (j.has("zoom")) {
    f::Object zoom = j.object("zoom");
    if (zoom.has("table")) {
      spec.zoom = zoom_table_from_json(zoom.at("table"), zoom.path_of("table"));
    } else {
      f::Object lens = zoom.object("lens");
      Lens l{lens.positive("wide_vfov_deg") * kDeg, lens.positive("tele_vfov_deg") * kDeg,
             lens.positive("zoom_ratio")};
      if (!(l.wide_vfov < std::numbers::pi))
        throw f::FieldError(lens.path_of("wide_vfov_deg"), "must be below 180");
      if (!(l.tele_vfov < l.wide_vfov))
        throw f::FieldError(lens.path_of("tele_vfov_deg"), "must be below wide_vfov_deg");
      if (!(l.zoom_ratio > 1.0)) throw f::FieldError(lens.path_of("zoom_ratio"), "must be > 1");
      lens.finish();
      spec.lens = l;
    }
    zoom.finish();
  }
  j.finish();
  // What is given must be valid on its own: check it with placeholders for the rest.
  Calibration probe;
  probe.position = spec.position;
  probe.mount = spec.mount;
  probe.pan = spec.pan.value_or(AxisMap{-1.0, 1.0, -std::numbers::pi, std::numbers::pi});
  probe.tilt = spec.tilt.value_or(AxisMap{-1.0, 1.0, -0.5 * std::numbers::pi, 0.0});
  probe.zoom = spec.zoom.value_or(ZoomTable{{{0.0, 0.2}, {1.0, 0.1}}});
  if (auto e = validate(probe)) throw f::FieldError(where, *e);
  return spec;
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
