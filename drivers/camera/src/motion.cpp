// Constant-speed axis motion: position is a pure function of time, so no ticking thread.
#include "ptzcov/drivers/motion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ptzcov::drivers {

SimClock real_time_clock() {
  const auto start = std::chrono::steady_clock::now();
  return [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
}

double AxisMotion::at(double t) const {
  const double distance = to - from;
  const double travelled = speed * std::max(0.0, t - t0);
  if (travelled >= std::abs(distance)) return to;
  return from + std::copysign(travelled, distance);
}

void AxisMotion::retarget(double target, double t, double new_speed) {
  from = at(t);
  to = target;
  t0 = t;
  speed = new_speed;
}

void AxisMotion::halt(double t) {
  retarget(at(t), t, speed);
}

Motion::Motion(const NativePose& initial, const Speeds& max_speeds) : max_(max_speeds) {
  pan_ = {initial.pan, initial.pan, 0.0, max_.pan};
  tilt_ = {initial.tilt, initial.tilt, 0.0, max_.tilt};
  zoom_ = {initial.zoom, initial.zoom, 0.0, max_.zoom};
}

void Motion::move_to(const MoveRequest& target, double now, double pan_tilt_fraction,
                     double zoom_fraction) {
  const double pt = std::clamp(pan_tilt_fraction, 1e-3, 1.0);
  const double z = std::clamp(zoom_fraction, 1e-3, 1.0);
  if (target.pan) pan_.retarget(*target.pan, now, max_.pan * pt);
  if (target.tilt) tilt_.retarget(*target.tilt, now, max_.tilt * pt);
  if (target.zoom) zoom_.retarget(*target.zoom, now, max_.zoom * z);
}

void Motion::stop(double now, bool pan_tilt, bool zoom) {
  if (pan_tilt) {
    pan_.halt(now);
    tilt_.halt(now);
  }
  if (zoom) zoom_.halt(now);
}

NativePose Motion::position(double now) const {
  return {pan_.at(now), tilt_.at(now), zoom_.at(now)};
}

bool Motion::pan_tilt_moving(double now) const {
  return pan_.moving(now) || tilt_.moving(now);
}
bool Motion::zoom_moving(double now) const {
  return zoom_.moving(now);
}

}  // namespace ptzcov::drivers
