// Completing a configured calibration from the camera's own report.
#include "ptzcov/drivers/calibration_spec.hpp"

#include <cmath>
#include <numbers>

namespace ptzcov::drivers {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Half the vertical angle of view for a full horizontal angle `hfov_deg` at aspect w/h.
double half_vertical(double hfov_deg, double aspect) {
  return std::atan(std::tan(0.5 * hfov_deg * kDeg) / aspect);
}

std::optional<ZoomTable> zoom_from_field_angles(const DeviceAxes& device, const Range& zoom,
                                                std::string& error) {
  if (!device.hfov_deg_at_zoom_min || !device.hfov_deg_at_zoom_max) {
    error =
        "zoom: missing, and the camera reports no angle of view (give a \"table\" or a \"lens\")";
    return std::nullopt;
  }
  const double wide = *device.hfov_deg_at_zoom_min;
  const double tele = *device.hfov_deg_at_zoom_max;
  if (!(wide > 0.0) || !(wide < 180.0) || !(tele > 0.0) || !(tele < wide)) {
    error = "zoom: the camera reports field angles " + std::to_string(wide) + " (wide) and " +
            std::to_string(tele) +
            " (tele) degrees, not 0 < tele < wide < 180; give a \"table\" or a \"lens\"";
    return std::nullopt;
  }
  const double aspect = device.image_aspect.value_or(kDefaultImageAspect);
  const double aw = half_vertical(wide, aspect);
  const double at = half_vertical(tele, aspect);
  const Lens lens{2.0 * aw, 2.0 * at, std::tan(aw) / std::tan(at)};
  return default_zoom_table(lens, zoom.min, zoom.max);
}

}  // namespace

std::optional<Calibration> resolve_calibration(const CalibrationSpec& spec,
                                               const DeviceAxes& device,
                                               const PtzRanges& advertised, std::string& error) {
  Calibration c;
  c.position = spec.position;
  c.mount = spec.mount;
  const auto axis = [&](const std::optional<AxisMap>& given, const std::optional<AxisMap>& reported,
                        const Range& range, const char* name, AxisMap& out) {
    if (given) {
      out = *given;
    } else if (reported) {
      out = *reported;
    } else if (!range.present()) {
      out = kFixedAxis;  // it never moves: the drivers read it as 0, where the mount points
    } else {
      error = std::string(name) +
              ": missing, and the camera does not report this axis in degrees (give \"native\" "
              "and \"angle_deg\")";
      return false;
    }
    return true;
  };
  if (!axis(spec.pan, device.pan, advertised.pan, "pan", c.pan) ||
      !axis(spec.tilt, device.tilt, advertised.tilt, "tilt", c.tilt))
    return std::nullopt;
  if (spec.zoom) {
    c.zoom = *spec.zoom;
  } else if (spec.lens || device.hfov_deg_at_zoom_min || device.hfov_deg_at_zoom_max) {
    if (!advertised.zoom.present()) {
      error = "zoom: the camera advertises no absolute zoom range to lay the " +
              std::string(spec.lens ? "lens" : "field angles") +
              " over (give a \"table\" for a fixed lens)";
      return std::nullopt;
    }
    if (spec.lens) {
      c.zoom = default_zoom_table(*spec.lens, advertised.zoom.min, advertised.zoom.max);
    } else {
      auto table = zoom_from_field_angles(device, advertised.zoom, error);
      if (!table) return std::nullopt;
      c.zoom = std::move(*table);
    }
  } else {
    (void)zoom_from_field_angles(device, advertised.zoom, error);
    return std::nullopt;
  }
  if (auto e = validate(c)) {
    error = *e + " (from what the camera reports)";
    return std::nullopt;
  }
  return c;
}

CalibrationSpec spec_of(const Calibration& calibration) {
  CalibrationSpec s;
  s.position = calibration.position;
  s.mount = calibration.mount;
  s.pan = calibration.pan;
  s.tilt = calibration.tilt;
  s.zoom = calibration.zoom;
  return s;
}

}  // namespace ptzcov::drivers
