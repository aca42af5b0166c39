// Writes the daemon's view of the simulated cameras: where to reach them and their calibration.
#include "ptzcov/camsim/ptzcovd_config.hpp"

#include <algorithm>

#include "ptzcov/drivers/calibration_json.hpp"

namespace ptzcov::camsim {

nlohmann::json ptzcovd_config(const Scene& scene, const std::string& host, int port_base,
                              const std::vector<std::size_t>& served) {
  nlohmann::json cameras = nlohmann::json::array();
  for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
    if (!served.empty() && std::find(served.begin(), served.end(), i) == served.end()) continue;
    const auto& c = scene.cameras[i];
    const auto& p = c.cal.position;
    cameras.push_back(
        {{"id", c.id},
         {"position", {p.x(), p.y(), p.z()}},
         {"driver", "onvif"},
         {"url", "http://" + host + ":" + std::to_string(port_base + static_cast<int>(i)) +
                     "/onvif/device_service"},
         {"user", c.user},
         {"password", c.password},
         {"calibration", drivers::calibration_to_json(c.cal)}});
  }
  return {{"environment", scene.environment},
          {"model", scene.model},
          {"density", scene.density},
          {"cameras", cameras}};
}

}  // namespace ptzcov::camsim
