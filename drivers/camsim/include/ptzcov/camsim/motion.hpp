// Motion: a PTZ head that moves each axis at a finite speed towards its target, in sim time.
#pragma once

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::camsim {

// One axis moving at constant speed from `from` (at time t0) to `to`; evaluated lazily.
struct AxisMotion {
  double from = 0.0;
  double to = 0.0;
  double t0 = 0.0;
  double speed = 1.0;  // native units per second, > 0

  double at(double t) const;
  bool moving(double t) const { return at(t) != to; }
  void retarget(double target, double t, double new_speed);
  void halt(double t);
};

class Motion {
 public:
  struct Speeds {
    double pan, tilt, zoom;  // native units per second at full speed
  };
  Motion(const drivers::NativePose& initial, const Speeds& max_speeds);

  // Speed fractions in (0, 1] scale the axes' maximum speeds (ONVIF's generic speed space).
  void move_to(const drivers::MoveRequest& target, double now, double pan_tilt_fraction,
               double zoom_fraction);
  void stop(double now, bool pan_tilt, bool zoom);
  drivers::NativePose position(double now) const;
  bool pan_tilt_moving(double now) const;
  bool zoom_moving(double now) const;

 private:
  Speeds max_;
  AxisMotion pan_, tilt_, zoom_;
};

}  // namespace ptzcov::camsim
