#include "router.hpp"

#include <algorithm>
#include <charconv>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "auth.hpp"
#include "errors.hpp"
#include "metrics.hpp"
#include "ptzcov/api/routes.hpp"
#include "ptzcov/daemon/log.hpp"
#include "ptzcov/daemon/service.hpp"
#include "ptzcov/fields/reader.hpp"
#include "render_queue.hpp"
#include "static_files.hpp"
#include "url.hpp"

namespace ptzcov::api {

using daemon::Role;
using nlohmann::json;

namespace {

constexpr int kDefaultPngWidth = 800;

struct Call {
  daemon::Service& service;
  const ServerStats& stats;
  RenderQueue& renders;
  std::int64_t max_raster_cells;
  std::string_view query;
  std::vector<std::string> params;  // the decoded {id} segments, in order
  json body;
  // For a handler that hands its work to the render queue: called, once, with the response.
  const Router::Reply* reply = nullptr;
  bool deferred = false;  // the handler did so; its return value is ignored
};

using Handler = Response (*)(Call&);

struct Route {
  RouteInfo info;
  Handler handler;
};

std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

Response json_response(int status, const json& j) {
  return text_response(status, "application/json", dump(j));
}

Response no_content() {
  Response r;
  r.status = 204;
  r.content_type.clear();
  r.body = std::make_shared<const std::string>();
  return r;
}

Response created(const json& j, std::string location) {
  Response r = json_response(201, j);
  if (!location.empty()) r.headers.emplace_back("Location", std::move(location));
  return r;
}

std::string id_of(const json& j) {
  const auto it = j.find("id");
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// ---- handlers --------------------------------------------------------------------------------

// Liveness for monitors and load balancers: the API answers, and the control loop is not hung
// (the same test as the systemd watchdog's).
Response health(Call& c) {
  using Loop = daemon::Service::LoopHealth;
  switch (c.service.loop_health()) {
    case Loop::kStalled:
      return json_response(503, {{"status", "stalled"},
                                 {"api", "v1"},
                                 {"loop", "stalled"},
                                 {"reason",
                                  "the control loop has shown no progress for longer than "
                                  "loop.stall_timeout_s"}});
    case Loop::kTurning:
      return json_response(200, {{"status", "ok"}, {"api", "v1"}, {"loop", "running"}});
    case Loop::kNotRunning:
      break;
  }
  return json_response(200, {{"status", "ok"}, {"api", "v1"}, {"loop", "not running"}});
}

Response get_state(Call& c) {
  Response r;
  r.body = c.service.state_text();
  if (!r.body) r.body = std::make_shared<const std::string>("{}");
  return r;
}

Response get_config(Call& c) {
  return json_response(200, c.service.config());
}
Response put_config(Call& c) {
  return json_response(200, c.service.put_config(c.body));
}
Response get_cameras(Call& c) {
  return json_response(200, c.service.cameras());
}

Response post_camera(Call& c) {
  const json cam = c.service.add_camera(c.body);
  const std::string id = id_of(cam);
  return created(cam, id.empty() ? std::string() : std::string(kApiPrefix) + "/cameras/" + id);
}

Response get_camera(Call& c) {
  return json_response(200, c.service.camera(c.params.at(0)));
}
Response put_camera(Call& c) {
  return json_response(200, c.service.put_camera(c.params.at(0), c.body));
}
Response delete_camera(Call& c) {
  c.service.delete_camera(c.params.at(0));
  return no_content();
}
Response get_density(Call& c) {
  return json_response(200, c.service.density());
}
Response put_density(Call& c) {
  return json_response(200, c.service.put_density(c.body));
}
Response post_gaussian(Call& c) {
  return created(c.service.add_gaussian(c.body), {});
}
Response delete_gaussian(Call& c) {
  c.service.delete_gaussian(c.params.at(0));
  return no_content();
}
Response post_event(Call& c) {
  return created(c.service.add_event(c.body), {});
}

Response get_obstacles(Call& c) {
  return json_response(200, c.service.obstacles());
}
Response put_obstacles(Call& c) {
  return json_response(200, c.service.put_obstacles(c.body));
}

Response get_tags(Call& c) {
  return json_response(200, c.service.tags());
}
Response get_scan(Call& c) {
  return json_response(200, c.service.scan());
}
// 202: the scan runs on the loop; GET /scan and the stream's "scan" messages follow it.
Response post_scan(Call& c) {
  Response r = json_response(202, c.service.start_scan());
  r.headers.emplace_back("Location", std::string(kApiPrefix) + "/scan");
  return r;
}
Response delete_scan(Call& c) {
  return json_response(200, c.service.cancel_scan());
}

Response pause(Call& c) {
  c.service.pause();
  return json_response(200, {{"paused", true}});
}
Response resume(Call& c) {
  c.service.resume();
  return json_response(200, {{"paused", false}});
}
Response step(Call& c) {
  c.service.step();
  return json_response(200, {{"paused", c.service.metrics().paused}});
}

std::int64_t integer_param(std::string_view query, std::string_view name, std::int64_t fallback,
                           std::string_view unit) {
  const auto text = query_param(query, name);
  if (!text) return fallback;
  std::int64_t value = 0;
  const auto r = std::from_chars(text->data(), text->data() + text->size(), value);
  if (r.ec != std::errc() || r.ptr != text->data() + text->size()) {
    throw daemon::invalid(std::string(name), "expected an integer number of " + std::string(unit));
  }
  return value;
}

Response busy(const RenderQueue::Refusal& refusal, std::size_t capacity) {
  Response r = error_response(503, "busy",
                              "the render queue is full (render_queue " + std::to_string(capacity) +
                                  " renders waiting); retry after " +
                                  std::to_string(refusal.retry_after_s) + " s");
  r.headers.emplace_back("Retry-After", std::to_string(refusal.retry_after_s));
  return r;
}

// Runs `work` on the render queue, which answers; identical requests (`key`) share one run.
Response defer(Call& c, std::string key, RenderQueue::Work work) {
  const Router::Reply& reply = *c.reply;
  if (const auto refusal = c.renders.submit(key, std::move(work), reply)) {
    return busy(*refusal, c.renders.capacity());
  }
  c.deferred = true;
  return {};
}

// Heavy: the raster and the picture are computed on the render queue, never on the handler
// pool, so that /health, /state and the writes do not wait behind them. A picture already drawn
// for the current publication is answered at once.
Response get_coverage(Call& c) {
  const std::string format = query_param(c.query, "format").value_or("json");
  if (format == "json") {
    const std::int64_t max_cells = integer_param(c.query, "max_cells", c.max_raster_cells, "cells");
    if (max_cells < 1 || max_cells > c.max_raster_cells) {
      throw daemon::invalid("max_cells", "expected 1 to " + std::to_string(c.max_raster_cells) +
                                             " cells (the server's raster limit)");
    }
    daemon::Service& service = c.service;
    return defer(c, "json:" + std::to_string(max_cells),
                 [&service, max_cells] { return json_response(200, service.coverage(max_cells)); });
  }
  if (format != "png") throw daemon::invalid("format", "format must be \"json\" or \"png\"");
  const std::int64_t wide = integer_param(c.query, "width", kDefaultPngWidth, "pixels");
  if (wide < 64 || wide > 4096) throw daemon::invalid("width", "expected 64 to 4096 pixels");
  const int width = static_cast<int>(wide);
  const auto png_response = [](std::shared_ptr<const std::string> png) {
    Response r;
    r.content_type = "image/png";
    r.body = std::move(png);
    return r;
  };
  if (auto png = c.service.cached_coverage_png(width)) return png_response(std::move(png));
  daemon::Service& service = c.service;
  return defer(c, "png:" + std::to_string(width), [&service, width, png_response] {
    return png_response(service.coverage_png(width));
  });
}

// An annotated snapshot is decoded, drawn on and encoded again: on the render queue, as the
// coverage picture, so that the handlers never wait behind it.
Response get_snapshot(Call& c) {
  const auto annotate = query_param(c.query, "annotate").value_or("0");
  if (annotate != "0" && annotate != "1") throw daemon::invalid("annotate", "expected 0 or 1");
  const auto jpeg = [](std::shared_ptr<const std::string> bytes) {
    Response r;
    r.content_type = "image/jpeg";
    r.body = std::move(bytes);
    return r;
  };
  if (annotate == "0") return jpeg(c.service.snapshot(c.params.at(0)));
  daemon::Service& service = c.service;
  return defer(c, "snapshot:" + c.params.at(0), [&service, id = c.params.at(0), jpeg] {
    return jpeg(service.snapshot(id, /*annotate=*/true));
  });
}

Response get_openapi(Call&) {
  static const auto doc = std::make_shared<const std::string>(openapi_document());
  Response r;
  r.body = doc;
  return r;
}

Response get_metrics(Call& c) {
  return text_response(200, std::string(kMetricsContentType),
                       c.stats.exposition(c.service.metrics(), c.renders.counts()));
}

// A plain GET of the stream: the upgrade itself is taken over by the HTTP session.
Response stream_without_upgrade(Call&) {
  Response r = error_response(426, "upgrade_required",
                              "this is a WebSocket endpoint: send an Upgrade: websocket request");
  r.headers.emplace_back("Upgrade", "websocket");
  return r;
}

// ---- the table -------------------------------------------------------------------------------

const std::vector<Route>& routes() {
  const auto p = [](std::string_view tail) { return std::string(kApiPrefix) + std::string(tail); };
  constexpr auto viewer = Role::kViewer, op = Role::kOperator, admin = Role::kAdmin;
  static const std::vector<Route> table{
      {{"GET", p("/health"), std::nullopt}, health},
      {{"GET", p("/state"), viewer}, get_state},
      {{"GET", p("/config"), viewer}, get_config},
      {{"PUT", p("/config"), admin, true}, put_config},
      {{"GET", p("/cameras"), viewer}, get_cameras},
      {{"POST", p("/cameras"), admin, true}, post_camera},
      {{"GET", p("/cameras/{id}"), viewer}, get_camera},
      {{"PUT", p("/cameras/{id}"), admin, true}, put_camera},
      {{"DELETE", p("/cameras/{id}"), admin}, delete_camera},
      {{"GET", p("/cameras/{id}/snapshot"), viewer}, get_snapshot},
      {{"GET", p("/density"), viewer}, get_density},
      {{"PUT", p("/density"), op, true}, put_density},
      {{"POST", p("/density/gaussians"), op, true}, post_gaussian},
      {{"DELETE", p("/density/gaussians/{id}"), op}, delete_gaussian},
      {{"POST", p("/events"), op, true}, post_event},
      {{"GET", p("/obstacles"), viewer}, get_obstacles},
      {{"PUT", p("/obstacles"), admin, true}, put_obstacles},
      {{"GET", p("/tags"), viewer}, get_tags},
      {{"GET", p("/scan"), viewer}, get_scan},
      {{"POST", p("/scan"), op}, post_scan},
      {{"DELETE", p("/scan"), op}, delete_scan},
      {{"POST", p("/control/pause"), op}, pause},
      {{"POST", p("/control/resume"), op}, resume},
      {{"POST", p("/control/step"), op}, step},
      {{"GET", p("/coverage"), viewer}, get_coverage},
      {{"GET", p("/openapi.json"), viewer}, get_openapi},
      {{"GET", p("/metrics"), viewer}, get_metrics},
      {{"GET", p("/stream"), viewer}, stream_without_upgrade},
  };
  return table;
}

// Whether `path` (split) matches `pattern` (split); fills the decoded {params}. A parameter
// must be a non-empty segment.
bool match(const std::vector<std::string_view>& pattern, const std::vector<std::string_view>& path,
           std::vector<std::string>& params) {
  if (pattern.size() != path.size()) return false;
  std::vector<std::string> found;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i].size() > 2 && pattern[i].front() == '{' && pattern[i].back() == '}') {
      auto decoded = percent_decode(path[i]);
      if (!decoded || decoded->empty()) return false;
      found.push_back(std::move(*decoded));
    } else if (pattern[i] != path[i]) {
      return false;
    }
  }
  params = std::move(found);
  return true;
}

bool is_json_type(std::string_view content_type) {
  const std::string_view media = content_type.substr(0, content_type.find(';'));
  std::string lower;
  for (const char ch : media) {
    if (ch == ' ' || ch == '\t') continue;
    lower += (ch >= 'A' && ch <= 'Z') ? static_cast<char>(ch - 'A' + 'a') : ch;
  }
  return lower == "application/json";
}

// The JSON path ("gaussians[0].weight", as the Service names fields) of the value the parser
// is at, kept up to date by a parse callback: a number beyond the double range (1e999) fails
// inside the parser, and the client should still learn which field it was.
class PathTracker {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start:
        frames_.push_back({false, 0, {}});
        break;
      case E::array_start:
        frames_.push_back({true, 0, {}});
        break;
      case E::key:
        if (!frames_.empty()) frames_.back().key = parsed.get<std::string>();
        break;
      case E::object_end:
      case E::array_end:
        if (!frames_.empty()) frames_.pop_back();
        [[fallthrough]];
      case E::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
    }
    return true;
  }

  std::string path() const {
    std::string out;
    for (const auto& f : frames_) {
      if (f.array) {
        out += "[" + std::to_string(f.index) + "]";
      } else if (!f.key.empty()) {
        out += (out.empty() ? "" : ".") + f.key;
      }
    }
    return out;
  }

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
  };
  std::vector<Frame> frames_;
};

std::string parse_error_message(const json::parse_error& e) {
  std::string_view what = e.what();  // "[json.exception.parse_error.101] parse error at ..."
  if (const auto bracket = what.find("] "); bracket != std::string_view::npos)
    what.remove_prefix(bracket + 2);
  return "malformed JSON: " + std::string(what);
}

}  // namespace

const std::vector<RouteInfo>& route_table() {
  static const std::vector<RouteInfo> table = [] {
    std::vector<RouteInfo> out;
    for (const auto& r : routes()) out.push_back(r.info);
    return out;
  }();
  return table;
}

void Router::handle(const Request& request, const Reply& reply) const noexcept {
  std::optional<Response> r;
  try {
    r = dispatch(request, reply);
  } catch (...) {
    try {
      r = response_for_current_exception(request.method + " " +
                                         std::string(split_target(request.target).path));
    } catch (...) {
      r = Response{500,
                   "application/json",
                   std::make_shared<const std::string>(
                       R"({"error":{"code":"internal","message":"internal error","field":""}})"),
                   {},
                   "unmatched"};
    }
  }
  if (r) reply(std::move(*r));
}

std::optional<Response> Router::dispatch(const Request& request, const Reply& reply) const {
  const Target target = split_target(request.target);
  const std::string_view path = target.path;
  const bool api = path == kApiPrefix || (path.size() > kApiPrefix.size() &&
                                          path.substr(0, kApiPrefix.size()) == kApiPrefix &&
                                          path[kApiPrefix.size()] == '/');
  if (!api && !(path == "/api" || path.substr(0, 5) == "/api/")) {
    if (request.method != "GET") {
      Response r = error_response(405, "method_not_allowed", "static files are read with GET");
      r.headers.emplace_back("Allow", "GET");
      r.route = "static";
      return r;
    }
    return serve_static(web_root_, path);
  }

  const auto segments = split_path(path);
  const Route* found = nullptr;
  std::vector<std::string> params;
  std::vector<std::string> allowed;
  std::string_view route_label = "unmatched";
  for (const auto& route : routes()) {
    std::vector<std::string> p;
    if (!match(split_path(route.info.path), segments, p)) continue;
    route_label = route.info.path;
    if (route.info.method == request.method) {
      found = &route;
      params = std::move(p);
      break;
    }
    allowed.push_back(route.info.method);
  }
  if (found == nullptr) {
    Response r;
    if (allowed.empty()) {
      r = error_response(404, "not_found", "no such route: " + std::string(path));
    } else {
      std::sort(allowed.begin(), allowed.end());
      std::string allow;
      for (const auto& m : allowed) allow += (allow.empty() ? "" : ", ") + m;
      r = error_response(405, "method_not_allowed",
                         request.method + " is not allowed here; allowed: " + allow);
      r.headers.emplace_back("Allow", allow);
      r.route = route_label;
    }
    return r;
  }

  const RouteInfo& info = found->info;
  bool deferred = false;
  Response r = [&]() -> Response {
    if (info.role) {
      if (auto refusal = authorize(service_, bearer_token(request.authorization), *info.role))
        return std::move(*refusal);
    }
    Call call{service_, stats_, renders_, max_raster_cells_, target.query, std::move(params), {}};
    // A response from the render queue comes later, on its thread: labelled like this one.
    const Reply labelled = [reply, route = std::string_view(info.path)](Response later) {
      later.route = route;
      reply(std::move(later));
    };
    call.reply = &labelled;
    if (info.json_body) {
      if (!is_json_type(request.content_type)) {
        return error_response(415, "unsupported_media_type",
                              "the body must be sent as Content-Type: application/json");
      }
      try {
        // Bounded before parsing: a deep body would overflow a handler's stack when copied.
        fields::check_depth(request.body, "(body)");
      } catch (const fields::FieldError& e) {
        return error_response(400, "invalid", "the body is " + e.reason());
      }
      auto tracker = std::make_shared<PathTracker>();
      try {
        call.body = json::parse(request.body,
                                [tracker](int depth, json::parse_event_t event, json& parsed) {
                                  return (*tracker)(depth, event, parsed);
                                });
      } catch (const json::parse_error& e) {
        return error_response(400, "malformed_json", parse_error_message(e));
      } catch (const json::out_of_range&) {
        // Well-formed JSON, but a number no double holds: a bad value, not bad syntax.
        return error_response(400, "invalid", "not a finite number", tracker->path());
      }
      if (!call.body.is_object()) {
        return error_response(400, "invalid", "the body must be a JSON object");
      }
    }
    try {
      Response answer = found->handler(call);
      if (call.deferred) deferred = true;
      return answer;
    } catch (...) {
      return response_for_current_exception(request.method + " " + info.path);
    }
  }();
  if (deferred) return std::nullopt;
  r.route = info.path;
  return r;
}

}  // namespace ptzcov::api
