#include "ptzcov/drivers/move_check.hpp"

#include <cmath>
#include <string>

namespace ptzcov::drivers {

Status check_move(const MoveRequest& move, const PtzRanges& ranges, std::string_view op) {
  constexpr double kSlack = 1e-9;
  struct Axis {
    const std::optional<double>& value;
    const Range& range;
    const char* name;
  };
  const Axis axes[] = {{move.pan, ranges.pan, "pan"},
                       {move.tilt, ranges.tilt, "tilt"},
                       {move.zoom, ranges.zoom, "zoom"}};
  for (const auto& a : axes) {
    if (!a.value) continue;
    Status s;
    if (!a.range.present()) {
      s.code = StatusCode::kUnsupported;
      s.message = std::string(op) + ": the camera has no " + a.name + " axis";
      return s;
    }
    const double v = *a.value;
    if (!std::isfinite(v) || v < a.range.min - kSlack || v > a.range.max + kSlack) {
      s.code = StatusCode::kInvalidArgument;
      s.message = std::string(op) + ": " + a.name + " " + std::to_string(v) +
                  " is outside the advertised " + std::to_string(a.range.min) + ".." +
                  std::to_string(a.range.max);
      return s;
    }
  }
  return Status::Ok();
}

}  // namespace ptzcov::drivers
