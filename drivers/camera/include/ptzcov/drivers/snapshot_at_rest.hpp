// snapshot_at_rest(): a snapshot whose pose is known, because the camera reported itself at rest,
// at the same pose, just before and just after it was taken. A snapshot taken while the head
// moves shows a pose nobody measured: localising a tag in it would put the tag in the wrong place.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

struct RestSnapshot {
  Status status;            // a failed call, as the driver said; ok otherwise
  bool at_rest = false;     // only then are `jpeg` and `pose` to be used
  std::string not_at_rest;  // why not, when status is ok and at_rest is false
  std::vector<std::uint8_t> jpeg;
  NativePose pose;  // the reading after the snapshot
};

// Read, snapshot, read, each under `deadline`. At rest: neither read reports MOVING (unless
// `trust_move_status` is false, for a camera whose MoveStatus is known to lie) and the two reads
// differ by at most `tolerance` native units on every axis.
RestSnapshot snapshot_at_rest(PtzCamera& camera, Deadline deadline, double tolerance = 1e-4,
                              bool trust_move_status = true);

}  // namespace ptzcov::drivers
