// Intersecting a calibration's native ranges with the camera's advertised ones.
#include "ptzcov/drivers/calibration_fit.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace ptzcov::drivers {
namespace {

// Ends printed back at full precision may differ from the calibration's in the last digits.
constexpr double kSlack = 1e-9;

std::string span(double lo, double hi) {
  std::ostringstream s;
  s << lo << ".." << hi;
  return s.str();
}

// The overlap of [lo, hi] with `advertised`, or nothing (reported in `mismatches`).
std::optional<Range> overlap(const char* axis, double lo, double hi, const Range& advertised,
                             std::vector<std::string>& mismatches, bool fixed = false) {
  const std::string calibrated = std::string(axis) + ": calibrated native " + span(lo, hi);
  if (!advertised.present()) {
    if (fixed) return std::nullopt;  // an axis that never moves, as the calibration says
    mismatches.push_back(calibrated + ", but the camera advertises no " + axis +
                         " axis: it is not moved");
    return std::nullopt;
  }
  Range r{std::max(lo, advertised.min), std::min(hi, advertised.max), advertised.step};
  if (r.step > 0.0) {
    // Ends on the device's grid, inside the overlap, so that a clamped target is one it takes.
    r.min = std::ceil(r.min / r.step - kSlack) * r.step;
    r.max = std::floor(r.max / r.step + kSlack) * r.step;
  }
  if (!r.present()) {
    mismatches.push_back(calibrated + " does not overlap the advertised " +
                         span(advertised.min, advertised.max) + ": " + axis + " is not moved");
    return std::nullopt;
  }
  if (lo < advertised.min - kSlack || hi > advertised.max + kSlack) {
    mismatches.push_back(calibrated + " exceeds the advertised " +
                         span(advertised.min, advertised.max) + ": targets kept within " +
                         span(r.min, r.max));
  }
  return r;
}

void restrict_axis(AxisMap& a, const Range& r) {
  const double angle_lo = a.to_angle(r.min);
  const double angle_hi = a.to_angle(r.max);
  a = {r.min, r.max, angle_lo, angle_hi};
}

void restrict_zoom(ZoomTable& t, const Range& r) {
  ZoomTable cut;
  cut.points.emplace_back(r.min, t.to_alpha(r.min));
  for (const auto& p : t.points) {
    if (p.first > r.min && p.first < r.max) cut.points.push_back(p);
  }
  cut.points.emplace_back(r.max, t.to_alpha(r.max));
  t = std::move(cut);
}

// Inside the range and, for a stepped axis, on its grid (the ends are on it: see overlap()).
double on_device(double v, const Range& r) {
  if (r.step > 0.0) v = std::round(v / r.step) * r.step;
  return std::clamp(v, r.min, r.max);
}

std::optional<double> clamped(const std::optional<double>& v, const Range& r) {
  if (!v || !r.present()) return std::nullopt;
  return on_device(*v, r);
}

}  // namespace

MoveRequest CalibrationFit::clamp(const MoveRequest& move) const {
  return {clamped(move.pan, pan), clamped(move.tilt, tilt), clamped(move.zoom, zoom)};
}

NativePose CalibrationFit::reachable(const NativePose& pose) const {
  NativePose out = pose;
  if (pan.present()) out.pan = on_device(pose.pan, pan);
  if (tilt.present()) out.tilt = on_device(pose.tilt, tilt);
  if (zoom.present()) out.zoom = on_device(pose.zoom, zoom);
  return out;
}

CalibrationFit fit_calibration(const Calibration& calibration, const PtzRanges& advertised) {
  CalibrationFit fit;
  fit.calibration = calibration;
  Calibration& c = fit.calibration;
  // A camera that advertises no axis at all is a fixed camera: none of its axes is missing.
  const bool fixed_camera =
      !advertised.pan.present() && !advertised.tilt.present() && !advertised.zoom.present();
  if (const auto r = overlap("pan", c.pan.native_min, c.pan.native_max, advertised.pan,
                             fit.mismatches, fixed_camera || is_fixed_axis(c.pan))) {
    restrict_axis(c.pan, *r);
    fit.pan = *r;
  }
  if (const auto r = overlap("tilt", c.tilt.native_min, c.tilt.native_max, advertised.tilt,
                             fit.mismatches, fixed_camera || is_fixed_axis(c.tilt))) {
    restrict_axis(c.tilt, *r);
    fit.tilt = *r;
  }
  if (const auto r = overlap("zoom", c.zoom.native_min(), c.zoom.native_max(), advertised.zoom,
                             fit.mismatches, fixed_camera)) {
    restrict_zoom(c.zoom, *r);
    fit.zoom = *r;
  }
  return fit;
}

}  // namespace ptzcov::drivers
