// Camera factory: the driver for a configured camera, picked by its "driver" field.
#pragma once

#include <functional>
#include <memory>

#include "ptzcov/daemon/config.hpp"
#include "ptzcov/drivers/motion.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::daemon {

using CameraFactory = std::function<std::unique_ptr<drivers::PtzCamera>(const CameraConfig&)>;

// "onvif", "vapix", "isapi", "fixed" or "fake" (what parse_config accepts), the drivers' log lines
// in the daemon's log prefixed with the camera's id; throws std::invalid_argument for anything
// else.
std::unique_ptr<drivers::PtzCamera> make_camera(const CameraConfig& config);

// The ONVIF driver; its log lines go to the daemon's log, prefixed with the camera's id.
std::unique_ptr<drivers::PtzCamera> make_onvif_camera(const CameraConfig& config);

// The in-process fake camera that config.fake describes, moving on `clock`.
std::unique_ptr<drivers::PtzCamera> make_fake_camera(
    const CameraConfig& config, drivers::SimClock clock = drivers::real_time_clock());

}  // namespace ptzcov::daemon
