// ServerStats: the server's own counters (requests by method/route/status, latency histogram,
// connections, WebSocket clients and drops) and the /metrics page in the Prometheus text
// exposition format 0.0.4, together with the Service's loop metrics.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <tuple>

#include "ptzcov/daemon/service.hpp"
#include "render_queue.hpp"

namespace ptzcov::api {

inline constexpr std::string_view kMetricsContentType = "text/plain; version=0.0.4; charset=utf-8";

class ServerStats {
 public:
  std::atomic<int> connections{0};
  std::atomic<std::int64_t> connections_refused{0};
  std::atomic<int> websocket_clients{0};
  std::atomic<std::int64_t> websocket_dropped{0};

  // `route` is a route template, "static" or "unmatched" (see Response::route); methods outside
  // the standard few are counted as "OTHER", so the label set stays bounded.
  void record_request(std::string_view method, std::string_view route, int status, double seconds);

  std::string exposition(const daemon::ServiceMetrics& service, const RenderCounts& renders) const;

 private:
  static constexpr std::array<double, 12> kBuckets{0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                   0.1,   0.25,   0.5,   1.0,  2.5,   10.0};
  struct Histogram {
    std::array<std::int64_t, kBuckets.size()> counts{};  // per bucket, not cumulative
    double sum = 0.0;
    std::int64_t count = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::int64_t> requests_;
  std::map<std::string, Histogram> durations_;
};

}  // namespace ptzcov::api
