// Router: matches a request to the route table, checks the token's role, the content type and
// the JSON body, calls the Service and serializes its answer. Static files for non-/api paths.
#pragma once

#include <string>

#include "message.hpp"

namespace ptzcov::daemon {
class Service;
}

namespace ptzcov::api {

class ServerStats;

class Router {
 public:
  Router(daemon::Service& service, std::string web_root, const ServerStats& stats)
      : service_(service), web_root_(std::move(web_root)), stats_(stats) {}

  // Never throws: every failure is an error response (see errors.hpp). May block on the Service
  // (writes are durable before they return): call it off the I/O threads.
  Response handle(const Request& request) const noexcept;

  daemon::Service& service() const noexcept { return service_; }

 private:
  Response dispatch(const Request& request) const;

  daemon::Service& service_;
  std::string web_root_;
  const ServerStats& stats_;
};

}  // namespace ptzcov::api
