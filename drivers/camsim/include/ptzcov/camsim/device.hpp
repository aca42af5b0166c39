// SimDevice: one simulated ONVIF PTZ camera; turns HTTP requests into responses (no sockets).
//
// Paths: /onvif/device_service, /onvif/media_service, /onvif/ptz_service (every operation is
// accepted on each, as gSOAP cameras do), GET /onvif/snapshot (JPEG, HTTP Digest), and the
// unauthenticated control endpoints /camsim/fault (GET/POST/DELETE, see faults.hpp),
// GET /camsim/state (pose, move status, faults as JSON) and /camsim/tags (GET, and PUT/DELETE
// /camsim/tags/{id}: the room's tags, shared with the process's other cameras, tag_set.hpp).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "ptzcov/camsim/auth.hpp"
#include "ptzcov/camsim/faults.hpp"
#include "ptzcov/camsim/http_types.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/camsim/tag_set.hpp"
#include "ptzcov/drivers/motion.hpp"
#include "ptzcov/soap/xml.hpp"

namespace ptzcov::camsim {

using drivers::real_time_clock;
using drivers::SimClock;

class SimDevice {
 public:
  // `scene` must outlive the device; base_url is "http://127.0.0.1:PORT". `tags` is the set
  // the cameras of one room share; null gives the device a set of its own, the scene's tags.
  SimDevice(const Scene& scene, std::size_t index, std::string base_url, SimClock clock,
            std::shared_ptr<TagSet> tags = nullptr);

  Delivery handle(const HttpRequest& request);

  const SimCamera& camera() const { return cam_; }
  drivers::NativePose position() const;
  // The camera's own wall clock: true UTC plus the scene's clock offset.
  std::chrono::system_clock::time_point camera_clock() const;

 private:
  Delivery soap(const HttpRequest& request);
  // The vendor personalities (device_vapix.cpp, device_isapi.cpp): every path but /camsim/,
  // after the transport faults (silent, latency, http_status) are applied.
  Delivery vapix(const HttpRequest& request, const Faults& faults);
  Delivery isapi(const HttpRequest& request, const Faults& faults);
  Delivery snapshot(const HttpRequest& request, SnapshotFault fault);
  Delivery control(const HttpRequest& request);
  HttpResponse tags_control(const HttpRequest& request, const std::string& path);
  HttpResponse operation(std::string_view ns, std::string_view op, const soap::Element& request);
  HttpResponse absolute_move(const soap::Element& request);
  HttpResponse unauthorized(bool stale, std::string_view reason, int status);

  const Scene& scene_;
  const SimCamera& cam_;
  std::string base_url_;
  SimClock now_;
  Authenticator auth_;
  std::shared_ptr<TagSet> tags_;
  mutable std::mutex mutex_;  // guards motion_, faults_ and the personalities' memory below
  drivers::Motion motion_;
  Faults faults_;
  std::uint64_t position_queries_ = 0;  // for the personalities' stale-position quirks
  std::string last_position_answer_;    // VAPIX: the previous query=position body
};

}  // namespace ptzcov::camsim
