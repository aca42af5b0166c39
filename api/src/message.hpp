// Request and Response: the router's Beast-free view of one HTTP exchange, so that routing,
// auth and serialization compile (and are reasoned about) without the network layer.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ptzcov::api {

struct Request {
  std::string method;  // as sent, e.g. "GET"
  std::string target;  // path and query, undecoded
  std::string authorization;
  std::string content_type;
  std::string body;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  // Shared so that an already serialized document (GET /state) is sent without a copy.
  std::shared_ptr<const std::string> body;
  std::vector<std::pair<std::string, std::string>> headers;
  // The metrics label: the route template, "static" or "unmatched"; never the raw path, so
  // that the label set stays bounded whatever clients send.
  std::string_view route = "unmatched";
};

inline Response text_response(int status, std::string content_type, std::string body) {
  Response r;
  r.status = status;
  r.content_type = std::move(content_type);
  r.body = std::make_shared<const std::string>(std::move(body));
  return r;
}

}  // namespace ptzcov::api
