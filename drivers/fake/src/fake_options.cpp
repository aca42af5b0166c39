// Parsing and defaults of the fake driver's options.
#include "ptzcov/fake/fake_options.hpp"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "ptzcov/drivers/calibration_json.hpp"

namespace ptzcov::fake {
namespace {

using drivers::CalibrationJsonError;
using nlohmann::json;

constexpr double kDefaultTurnRate = 90.0 * std::numbers::pi / 180.0;  // radians per second

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw CalibrationJsonError(where + ": " + why);
}

void reject_unknown(const json& obj, const std::string& where,
                    std::initializer_list<const char*> known) {
  if (!obj.is_object()) fail(where, "must be an object");
  for (const auto& [key, value] : obj.items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) fail(where + "." + key, "unknown field");
  }
}

Options::Axes axes(const json& obj, const std::string& where, bool positive) {
  reject_unknown(obj, where, {"pan", "tilt", "zoom"});
  Options::Axes a;
  for (auto [key, out] :
       {std::pair{"pan", &a.pan}, std::pair{"tilt", &a.tilt}, std::pair{"zoom", &a.zoom}}) {
    if (!obj.contains(key)) continue;
    const double x = drivers::json_number(obj, key, where);
    if (positive && !(x > 0.0)) fail(where + "." + key, "must be > 0");
    *out = x;
  }
  return a;
}

Options::Ranges ranges(const json& obj, const std::string& where) {
  reject_unknown(obj, where, {"pan", "tilt", "zoom"});
  Options::Ranges r;
  for (auto [key, out] :
       {std::pair{"pan", &r.pan}, std::pair{"tilt", &r.tilt}, std::pair{"zoom", &r.zoom}}) {
    if (!obj.contains(key)) continue;
    const json& v = obj[key];
    const std::string w = where + "." + key;
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
        !std::isfinite(v[0].get<double>()) || !std::isfinite(v[1].get<double>()) ||
        v[0].get<double>() > v[1].get<double>()) {
      fail(w, "must be [min, max] of finite numbers with min <= max ([x, x]: no such axis)");
    }
    *out = std::array{v[0].get<double>(), v[1].get<double>()};
  }
  return r;
}

drivers::Range range_or(const std::optional<std::array<double, 2>>& given, double lo, double hi) {
  return given ? drivers::Range{(*given)[0], (*given)[1]} : drivers::Range{lo, hi};
}

}  // namespace

Options options_from_json(const json& value, const std::string& where) {
  reject_unknown(value, where, {"speed", "initial", "ranges"});
  Options o;
  if (value.contains("speed")) o.speed = axes(value["speed"], where + ".speed", true);
  if (value.contains("initial")) o.initial = axes(value["initial"], where + ".initial", false);
  if (value.contains("ranges")) o.ranges = ranges(value["ranges"], where + ".ranges");
  return o;
}

Setup resolve(const Options& o, const drivers::Calibration& cal, const std::string& id,
              const std::string& where) {
  Setup s;
  s.ranges.pan_tilt_space = "fake:native";
  s.ranges.zoom_space = "fake:native";
  s.ranges.pan = range_or(o.ranges.pan, cal.pan.native_min, cal.pan.native_max);
  s.ranges.tilt = range_or(o.ranges.tilt, cal.tilt.native_min, cal.tilt.native_max);
  s.ranges.zoom = range_or(o.ranges.zoom, cal.zoom.native_min(), cal.zoom.native_max());
  if (!s.ranges.pan.present() && !s.ranges.tilt.present() && !s.ranges.zoom.present()) {
    fail(where + ".ranges", "advertise at least one axis (min < max)");
  }

  struct Axis {
    const char* name;
    const drivers::Range& range;
    const std::optional<double>& initial;
    double& out;
  };
  for (const Axis& a : {Axis{"pan", s.ranges.pan, o.initial.pan, s.initial.pan},
                        Axis{"tilt", s.ranges.tilt, o.initial.tilt, s.initial.tilt},
                        Axis{"zoom", s.ranges.zoom, o.initial.zoom, s.initial.zoom}}) {
    a.out = a.initial.value_or(0.5 * (a.range.min + a.range.max));
    if (a.initial && (*a.initial < a.range.min || *a.initial > a.range.max)) {
      fail(where + ".initial." + a.name, "must lie in the advertised range " +
                                             std::to_string(a.range.min) + ".." +
                                             std::to_string(a.range.max));
    }
  }

  s.speeds.pan = o.speed.pan.value_or(kDefaultTurnRate * std::abs(cal.pan.native_per_radian()));
  s.speeds.tilt = o.speed.tilt.value_or(kDefaultTurnRate * std::abs(cal.tilt.native_per_radian()));
  s.speeds.zoom = o.speed.zoom.value_or(0.5 * (cal.zoom.native_max() - cal.zoom.native_min()));
  s.device = {"ptzcov", "fake PTZ", "fake", "FAKE-" + id};
  return s;
}

}  // namespace ptzcov::fake
