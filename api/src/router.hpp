// Router: matches a request to the route table, checks the token's role, the content type and
// the JSON body, calls the Service and serializes its answer. Static files for non-/api paths.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "message.hpp"

namespace ptzcov::daemon {
class Service;
}

namespace ptzcov::api {

class ServerStats;
class RenderQueue;

class Router {
 public:
  // Heavy work (/coverage's PNG and raster) goes to `renders`; a JSON raster has at most
  // `max_raster_cells` cells.
  Router(daemon::Service& service, std::string web_root, const ServerStats& stats,
         RenderQueue& renders, std::int64_t max_raster_cells)
      : service_(service),
        web_root_(std::move(web_root)),
        stats_(stats),
        renders_(renders),
        max_raster_cells_(max_raster_cells) {}

  using Reply = std::function<void(Response)>;
  // Calls `reply` exactly once with the response: before returning, or later from a render
  // thread when the request waits for a render. Never throws: every failure is an error
  // response (see errors.hpp). May block on the Service (writes are durable before they
  // return): call it off the I/O threads.
  void handle(const Request& request, const Reply& reply) const noexcept;

  daemon::Service& service() const noexcept { return service_; }

 private:
  // Null when the request was handed to the render queue (which then replies).
  std::optional<Response> dispatch(const Request& request, const Reply& reply) const;

  daemon::Service& service_;
  std::string web_root_;
  const ServerStats& stats_;
  RenderQueue& renders_;
  std::int64_t max_raster_cells_;
};

}  // namespace ptzcov::api
