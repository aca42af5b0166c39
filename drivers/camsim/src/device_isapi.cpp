// The ISAPI personality of a simulated camera (placeholder until the isapi driver lands).
#include "personalities.hpp"
#include "ptzcov/camsim/device.hpp"

namespace ptzcov::camsim {

void check_isapi_camera(const SimCamera&, const std::string&) {}

Delivery SimDevice::isapi(const HttpRequest&, const Faults&) {
  Delivery d;
  d.response = {404, "text/plain", {}, "camsim: the ISAPI personality is not built yet\n"};
  return d;
}

}  // namespace ptzcov::camsim
