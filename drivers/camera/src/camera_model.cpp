// Camera model: a calibration's limits and poses in the coverage core's types.
#include "ptzcov/drivers/camera_model.hpp"

#include <algorithm>
#include <numbers>
#include <variant>

#include "ptzcov/coverage/limits.hpp"

namespace ptzcov::drivers {

coverage::CameraLimits limits_of(const Calibration& cal) {
  coverage::CameraLimits limits;
  coverage::PanTiltLimit pt;
  pt.frame = cal.mount;  // columns: forward (pan 0), left, up (the pan axis)
  pt.pan_min = cal.pan.angle_lo();
  pt.pan_max = cal.pan.angle_hi();
  pt.tilt_min = std::max(cal.tilt.angle_lo(), -std::numbers::pi / 2);
  pt.tilt_max = std::min(cal.tilt.angle_hi(), std::numbers::pi / 2);
  limits.direction = pt;
  limits.alpha_min = cal.zoom.alpha_lo();
  limits.alpha_max = cal.zoom.alpha_hi();
  return limits;
}

coverage::Camera model_camera(const Calibration& cal, const ModelPose& pose,
                              const coverage::SensingParams& params) {
  coverage::Camera cam;
  cam.position = cal.position;
  cam.direction = pose.v.normalized();
  cam.half_angle = std::clamp(pose.alpha, 1e-6, std::numbers::pi / 2 - 1e-6);
  cam.params = params;
  cam.limits = limits_of(cal);
  cam.limits.alpha_min = std::min(cam.limits.alpha_min, cam.half_angle);
  cam.limits.alpha_max = std::max(cam.limits.alpha_max, cam.half_angle);
  return cam;
}

coverage::Camera model_camera(const Calibration& cal, const ModelPose& pose,
                              const coverage::SensingParams& params, const MovableAxes& movable) {
  coverage::Camera cam = model_camera(cal, pose, params);
  if (!movable.pan || !movable.tilt) {
    auto& pt = std::get<coverage::PanTiltLimit>(cam.limits.direction);
    const coverage::PanTilt at = coverage::to_pan_tilt(pt, cam.direction);
    if (!movable.pan) pt.pan_min = pt.pan_max = at.pan;
    if (!movable.tilt) pt.tilt_min = pt.tilt_max = at.tilt;
  }
  if (!movable.zoom) cam.limits.alpha_min = cam.limits.alpha_max = cam.half_angle;
  return cam;
}

}  // namespace ptzcov::drivers
