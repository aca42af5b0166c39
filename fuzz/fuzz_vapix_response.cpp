// Fuzzes the VAPIX body parsers (param.cgi listings, ptz.cgi positions, error bodies) with the
// invariants the driver relies on when a parse succeeds.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "ptzcov/vapix/parsers.hpp"

using namespace ptzcov::vapix;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  std::string error;
  (void)error_body(body);
  PtzParams p;
  if (parse_ptz_params(body, 1, p, error)) {
    for (const auto* r : {&p.pan, &p.tilt, &p.zoom}) {
      if (r->present() && !(std::isfinite(r->min) && std::isfinite(r->max))) __builtin_trap();
    }
    if (p.zoom.present() && (p.zoom.min < kZoomMin || p.zoom.max > kZoomMax)) __builtin_trap();
    if (p.field_angle_wide_deg &&
        !(*p.field_angle_wide_deg >= *p.field_angle_tele_deg && *p.field_angle_tele_deg > 0.0))
      __builtin_trap();
  } else if (error.empty()) {
    __builtin_trap();  // every refusal says why
  }
  Position pos;
  if (parse_position(body, pos, error)) {
    if (!pos.pan && !pos.tilt && !pos.zoom) __builtin_trap();
    for (const auto* v : {&pos.pan, &pos.tilt, &pos.zoom})
      if (*v && !std::isfinite(**v)) __builtin_trap();
    ptzcov::drivers::PtzRanges ranges;
    ranges.pan = {-180, 180};
    ranges.zoom = {1, 9999};
    ptzcov::drivers::NativePose pose;
    if (position_in_ranges(pos, ranges, pose, error) &&
        (pose.pan < -180.001 || pose.pan > 180.001 || pose.zoom < 0.99 || pose.zoom > 9999.01))
      __builtin_trap();
  } else if (error.empty()) {
    __builtin_trap();
  }
  return 0;
}
