// Parsing and defaults of the fake driver's options.
#include "ptzcov/fake/fake_options.hpp"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "ptzcov/fields/reader.hpp"

namespace ptzcov::fake {
namespace {

namespace f = fields;
using nlohmann::json;

constexpr double kDefaultTurnRate = 90.0 * std::numbers::pi / 180.0;  // radians per second

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw f::FieldError(where, why);
}

Options::Axes axes(f::Object j, bool positive) {
  Options::Axes a;
  for (auto [key, out] :
       {std::pair{"pan", &a.pan}, std::pair{"tilt", &a.tilt}, std::pair{"zoom", &a.zoom}}) {
    if (const json* v = j.find(key))
      *out = positive ? f::positive(*v, j.path_of(key)) : f::number(*v, j.path_of(key));
  }
  j.finish();
  return a;
}

Options::Ranges ranges(f::Object j) {
  Options::Ranges r;
  for (auto [key, out] :
       {std::pair{"pan", &r.pan}, std::pair{"tilt", &r.tilt}, std::pair{"zoom", &r.zoom}}) {
    const json* v = j.find(key);
    if (!v) continue;
    const Eigen::VectorXd range = f::vector(*v, j.path_of(key), 2);
    if (range[0] > range[1])
      fail(j.path_of(key), "must be [min, max] with min <= max ([x, x]: no such axis)");
    *out = std::array{range[0], range[1]};
  }
  j.finish();
  return r;
}

drivers::Range range_or(const std::optional<std::array<double, 2>>& given, double lo, double hi) {
  return given ? drivers::Range{(*given)[0], (*given)[1]} : drivers::Range{lo, hi};
}

}  // namespace

Options options_from_json(const json& value, const std::string& where) {
  f::Object j(value, where);
  Options o;
  if (j.has("speed")) o.speed = axes(j.object("speed"), true);
  if (j.has("initial")) o.initial = axes(j.object("initial"), false);
  if (j.has("ranges")) o.ranges = ranges(j.object("ranges"));
  if (const json* v = j.find("hang")) {
    const std::string op = f::string(*v, j.path_of("hang"));
    o.hang = operation_named(op);
    if (!o.hang) {
      fail(j.path_of("hang"),
           "unknown operation \"" + op + "\" (known: connect, read, move, stop, snapshot)");
    }
  }
  j.finish();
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
  s.faults.hang = o.hang;
  return s;
}

}  // namespace ptzcov::fake
