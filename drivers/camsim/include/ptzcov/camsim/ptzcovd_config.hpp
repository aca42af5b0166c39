// The ptzcovd configuration that drives a scene's simulated cameras (camsim --print-config).
//
//   {"environment": ..., "model": ..., "density": ...,        (the scene's, verbatim)
//    "cameras": [{"id": "cam1", "position": [x, y, z], "driver": "onvif",
//                 "url": "http://127.0.0.1:8081/onvif/device_service",
//                 "user": "admin", "password": "...",
//                 "calibration": {mount, pan, tilt, zoom}}]}   (calibration_json.hpp)
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/camsim/scene.hpp"

namespace ptzcov::camsim {

// `served`: camera indices (camera i listens on port_base + i); empty = all.
nlohmann::json ptzcovd_config(const Scene& scene, const std::string& host, int port_base,
                              const std::vector<std::size_t>& served);

}  // namespace ptzcov::camsim
