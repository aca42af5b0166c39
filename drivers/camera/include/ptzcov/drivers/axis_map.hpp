// AxisMap: one linear camera axis, native value <-> angle in radians (see calibration.hpp).
#pragma once

#include <algorithm>

namespace ptzcov::drivers {

// One linear axis: native value <-> angle (radians).
struct AxisMap {
  double native_min = -1.0;
  double native_max = 1.0;
  double angle_at_min = 0.0;
  double angle_at_max = 0.0;

  double to_angle(double native) const;
  double to_native(double angle) const;
  double angle_lo() const { return std::min(angle_at_min, angle_at_max); }
  double angle_hi() const { return std::max(angle_at_min, angle_at_max); }
  // Native units per radian (signed), for converting speeds.
  double native_per_radian() const {
    return (native_max - native_min) / (angle_at_max - angle_at_min);
  }
};

}  // namespace ptzcov::drivers
