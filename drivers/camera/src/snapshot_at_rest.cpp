// Three calls in a row; the second read is what brackets the image.
#include "ptzcov/drivers/snapshot_at_rest.hpp"

#include <cstdio>

#include "ptzcov/drivers/settle.hpp"

namespace ptzcov::drivers {

RestSnapshot snapshot_at_rest(PtzCamera& camera, Deadline deadline, double tolerance,
                              bool trust_move_status) {
  RestSnapshot out;
  PtzReading before, after;
  if (out.status = camera.read(before, deadline); !out.status.ok()) return out;
  if (trust_move_status && before.moving) {
    out.not_at_rest = "moving before the snapshot";
    return out;
  }
  if (out.status = camera.snapshot(out.jpeg, deadline); !out.status.ok()) return out;
  if (out.status = camera.read(after, deadline); !out.status.ok()) return out;
  out.pose = after.pose;
  if (trust_move_status && after.moving) {
    out.not_at_rest = "moving after the snapshot";
    return out;
  }
  if (const double change = pose_change(before.pose, after.pose); change > tolerance) {
    char text[96];
    std::snprintf(text, sizeof text, "moved by %.3g native units during the snapshot", change);
    out.not_at_rest = text;
    return out;
  }
  out.at_rest = true;
  return out;
}

}  // namespace ptzcov::drivers
