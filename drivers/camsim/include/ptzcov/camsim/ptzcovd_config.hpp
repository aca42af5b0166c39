// The ptzcovd configuration that drives a scene's simulated cameras (camsim --print-config).
//
//   {"environment": ..., "model": ...,                        (the scene's, verbatim)
//    "density": ...,
//    "cameras": [{"id": "cam1", "position": [x, y, z], "driver": "onvif",
//                 "url": "http://127.0.0.1:8081/onvif/device_service",
//                 "user": "admin", "password": "...",
//                 "calibration": {mount, pan, tilt, zoom}}],  (calibration_json.hpp)
//   A camera of protocol "vapix" or "isapi" gets that driver, its base address as "url", and
//   only the calibration the camera does not report itself (the mount; for ISAPI the zoom too).
//    "tags": {...}}                                            (only for a scene with tags)
//
// A scene with tags is the paper's experiment: the daemon has to find the tags itself, so the
// density is the scene's with no Gaussians (its base alone) and "tags" (daemon::parse_tags) is
// set up to find them:
//   {"families": [the tags' families, each once, in the scene's order],
//    "size_m": S,                             (the tags' size; when sizes differ, the smallest:
//    "sizes": [{"family", "id", "size_m"}],    the fallback parse_tags needs, with every tag's
//                                              own size in "sizes", which is otherwise absent)
//    "density": {"weight": W, "sigma": S},    (the scene's Gaussian at a tag, the first tag's that
//                                              has one within 5 cm; else the paper's 10 and 0.8)
//    "scan": {"on_start": true}}
// A scene without tags, or `find_tags` false (`--print-config --no-tags`: the density is known,
// nothing is detected), keeps its density verbatim (base and Gaussians) and gets no "tags".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/camsim/scene.hpp"

namespace ptzcov::camsim {

// `served`: camera indices (camera i listens on port_base + i); empty = all.
nlohmann::json ptzcovd_config(const Scene& scene, const std::string& host, int port_base,
                              const std::vector<std::size_t>& served, bool find_tags = true);

// The "tags" section above for the scene's tags (an empty scene gives an empty object).
nlohmann::json tags_section(const Scene& scene);

}  // namespace ptzcov::camsim
