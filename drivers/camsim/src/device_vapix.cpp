// The VAPIX personality of a simulated camera (placeholder until the vapix driver lands).
#include "personalities.hpp"
#include "ptzcov/camsim/device.hpp"

namespace ptzcov::camsim {

void check_vapix_camera(const SimCamera&, const std::string&) {}

Delivery SimDevice::vapix(const HttpRequest&, const Faults&) {
  Delivery d;
  d.response = {404, "text/plain", {}, "camsim: the VAPIX personality is not built yet\n"};
  return d;
}

}  // namespace ptzcov::camsim
