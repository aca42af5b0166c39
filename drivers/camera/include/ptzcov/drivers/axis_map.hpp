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

// Native 0 <-> angle 0, one native unit per radian: the map of an axis that never moves (the
// drivers read it as 0), so the camera looks where its mount's pan 0 / tilt 0 does.
inline constexpr AxisMap kFixedAxis{-1.0, 1.0, -1.0, 1.0};

inline bool is_fixed_axis(const AxisMap& a) noexcept {
  return a.native_min == kFixedAxis.native_min && a.native_max == kFixedAxis.native_max &&
         a.angle_at_min == kFixedAxis.angle_at_min && a.angle_at_max == kFixedAxis.angle_at_max;
}

}  // namespace ptzcov::drivers
