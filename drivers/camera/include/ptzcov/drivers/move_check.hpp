// check_move(): the one validation of a move request against the advertised ranges, shared by
// every driver (and the fake) so that they refuse the same moves with the same codes.
#pragma once

#include <string_view>

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

// The check every driver makes before moving: each requested axis is advertised (else
// kUnsupported) and its value finite and inside the advertised range, give or take 1e-9 for
// values printed back at full precision (else kInvalidArgument). `op` starts the message.
Status check_move(const MoveRequest& move, const PtzRanges& ranges, std::string_view op);

}  // namespace ptzcov::drivers
