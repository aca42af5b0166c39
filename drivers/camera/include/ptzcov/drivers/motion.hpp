// Motion: a PTZ head that moves each axis at a finite speed towards its target, in sim time.
// Shared by the simulated ONVIF cameras (camsim) and the in-process fake driver, so both move
// alike.
#pragma once

#include <functional>

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

// Seconds on a monotonic simulation clock; tests may drive it by hand.
using SimClock = std::function<double()>;
// Seconds since the call, on the steady clock.
SimClock real_time_clock();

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
  Motion(const NativePose& initial, const Speeds& max_speeds);

  // Speed fractions in (0, 1] scale the axes' maximum speeds (ONVIF's generic speed space).
  void move_to(const MoveRequest& target, double now, double pan_tilt_fraction = 1.0,
               double zoom_fraction = 1.0);
  void stop(double now, bool pan_tilt, bool zoom);
  NativePose position(double now) const;
  bool pan_tilt_moving(double now) const;
  bool zoom_moving(double now) const;

 private:
  Speeds max_;
  AxisMotion pan_, tilt_, zoom_;
};

}  // namespace ptzcov::drivers
