// One simulated camera's request handling: routing, auth, fault injection, ONVIF operations.
#include "ptzcov/camsim/device.hpp"

#include <charconv>
#include <cmath>

#include "onvif_responses.hpp"
#include "ptzcov/camsim/bad_snapshot.hpp"
#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/soap_fault.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/wsse.hpp"

namespace ptzcov::camsim {

namespace {

namespace r = responses;
using soap::kAnyNs;

HttpResponse ok(std::string body_xml) {
  return {200, {}, {}, soap::build_envelope(body_xml)};
}

HttpResponse fault(std::string_view code, std::vector<std::string> subcodes, std::string_view why) {
  return {fault_http_status(code), {}, {}, onvif_fault(code, subcodes, why)};
}

HttpResponse invalid_arg(const char* sub, std::string_view why) {
  return fault("Sender", {"ter:InvalidArgVal", sub}, why);
}

HttpResponse plain(int status, std::string_view content_type, std::string body) {
  return {status, std::string(content_type), {}, std::move(body)};
}

std::optional<double> parse_double(const std::optional<std::string>& text) {
  return text ? soap::finite_number(*text) : std::nullopt;
}

std::string path_of(const std::string& target) {
  return target.substr(0, target.find('?'));
}

bool token_is(const soap::Element& request, const char* child, const char* expected) {
  return request.child(kAnyNs, child).trimmed_text() == expected;
}

}  // namespace

const std::string* HttpRequest::header(std::string_view name) const {
  for (const auto& [k, v] : headers) {
    if (soap::iequals(k, name)) return &v;
  }
  return nullptr;
}

SimDevice::SimDevice(const Scene& scene, std::size_t index, std::string base_url, SimClock clock,
                     std::shared_ptr<TagSet> tags)
    : scene_(scene),
      cam_(scene.cameras.at(index)),
      base_url_(std::move(base_url)),
      now_(std::move(clock)),
      auth_(cam_.user, cam_.password, "camsim-" + cam_.id),
      tags_(tags ? std::move(tags) : std::make_shared<TagSet>(scene.tags)),
      motion_(cam_.initial, {cam_.pan_speed, cam_.tilt_speed, cam_.zoom_speed}) {}

drivers::NativePose SimDevice::position() const {
  std::lock_guard lock(mutex_);
  return motion_.position(now_());
}

std::chrono::system_clock::time_point SimDevice::camera_clock() const {
  return std::chrono::system_clock::now() +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(
             std::chrono::duration<double>(cam_.clock_offset_s));
}

Delivery SimDevice::handle(const HttpRequest& request) {
  const std::string path = path_of(request.target);
  if (path.rfind("/camsim/", 0) == 0) return control(request);
  Faults faults;
  {
    std::lock_guard lock(mutex_);
    faults = faults_;
  }
  if (faults.silent) return {{}, {}, true};
  Delivery d;
  d.delay = std::chrono::milliseconds(faults.latency_ms);
  if (faults.http_status != 0) {
    d.response = plain(faults.http_status, "text/plain", "camsim: injected HTTP error\n");
    return d;
  }
  if (cam_.protocol != Protocol::kOnvif) {
    Delivery s =
        cam_.protocol == Protocol::kVapix ? vapix(request, faults) : isapi(request, faults);
    if (s.delay.count() == 0) s.delay = d.delay;
    return s;
  }
  if (path == r::kSnapshotPath) {
    Delivery s = snapshot(request, faults.snapshot);
    s.delay = d.delay;
    return s;
  }
  if (path != r::kDevicePath && path != r::kMediaPath && path != r::kPtzPath) {
    d.response = plain(404, "text/plain", "camsim: no such path\n");
    return d;
  }
  if (request.method != "POST") {
    d.response = plain(405, "text/plain", "camsim: ONVIF services take POST\n");
    d.response.headers.emplace_back("Allow", "POST");
    return d;
  }
  Delivery s = soap(request);
  s.delay = d.delay;
  return s;
}

HttpResponse SimDevice::unauthorized(bool stale, std::string_view reason, int status) {
  HttpResponse resp = fault("Sender", {"ter:NotAuthorized"}, reason);
  resp.status = status;
  if (status == 401) {
    for (auto& c : auth_.challenges(stale, std::chrono::steady_clock::now())) {
      resp.headers.emplace_back("WWW-Authenticate", std::move(c));
    }
  }
  return resp;
}

Delivery SimDevice::soap(const HttpRequest& request) {
  Delivery d;
  soap::SoapMessage msg = soap::parse_envelope(request.body, {64u << 10});
  if (msg.kind != soap::SoapKind::kBody || !msg.body_first) {
    d.response = fault("Sender", {"ter:WellFormed"},
                       msg.error.empty() ? "no operation in the SOAP Body" : msg.error);
    return d;
  }
  const std::string op(msg.body_first.local_name());
  const std::string ns(msg.body_first.ns());
  const bool pre_auth = op == "GetSystemDateAndTime";
  if (!pre_auth) {
    AuthOutcome outcome = AuthOutcome::kMissing;
    const bool has_wsse = msg.header && msg.header.descendant(soap::ns::kWsse, "Security");
    if (has_wsse) {
      std::string error;
      const auto token = soap::extract_username_token(msg.envelope, error);
      outcome = token ? auth_.check_wsse(*token, camera_clock()) : AuthOutcome::kMalformed;
      if (outcome != AuthOutcome::kOk) {
        d.response =
            unauthorized(false, std::string("Sender not Authorized: ") + to_string(outcome), 400);
        return d;
      }
    } else if (const auto* authz = request.header("Authorization")) {
      outcome = auth_.check_digest(*authz, request.method, request.target,
                                   std::chrono::steady_clock::now());
      if (outcome != AuthOutcome::kOk) {
        d.response = unauthorized(outcome == AuthOutcome::kStale,
                                  std::string("Sender not Authorized: ") + to_string(outcome), 401);
        return d;
      }
    } else {
      d.response = unauthorized(false, "Sender not Authorized: no credentials", 401);
      return d;
    }
  }
  {
    std::lock_guard lock(mutex_);
    if (faults_.applies_soap_fault(op)) {
      const auto& f = faults_.soap_fault;
      std::vector<std::string> subs;
      if (!f.subcode.empty()) subs.push_back(f.subcode);
      d.response = fault(f.code, subs, f.reason);
      return d;
    }
  }
  d.response = operation(ns, op, msg.body_first);
  return d;
}

HttpResponse SimDevice::operation(std::string_view ns, std::string_view op,
                                  const soap::Element& req) {
  const auto now = camera_clock();
  if (ns == soap::ns::kDevice) {
    if (op == "GetSystemDateAndTime") return ok(r::system_date_and_time(now));
    if (op == "GetCapabilities") return ok(r::capabilities(base_url_));
    if (op == "GetServices") {
      return ok(
          r::services(base_url_, req.child(kAnyNs, "IncludeCapability").trimmed_text() == "true"));
    }
    if (op == "GetDeviceInformation") return ok(r::device_information(cam_));
    if (op == "GetServiceCapabilities") return ok(r::device_service_capabilities());
  } else if (ns == soap::ns::kMedia) {
    if (op == "GetProfiles") return ok(r::profiles(cam_, false));
    if (op == "GetVideoSources") return ok(r::video_sources(cam_));
    if (op == "GetProfile" || op == "GetSnapshotUri") {
      if (!token_is(req, "ProfileToken", r::kProfile)) {
        return invalid_arg("ter:NoProfile", "no such profile");
      }
      return ok(op == "GetProfile" ? r::profiles(cam_, true) : r::snapshot_uri(base_url_));
    }
  } else if (ns == soap::ns::kPtz) {
    if (op == "GetConfigurations") return ok(r::ptz_configurations(cam_, false));
    if (op == "GetConfiguration") {
      if (!token_is(req, "PTZConfigurationToken", r::kPtzConfig)) {
        return invalid_arg("ter:NoConfig", "no such PTZ configuration");
      }
      return ok(r::ptz_configurations(cam_, true));
    }
    if (op == "GetConfigurationOptions") {
      if (!token_is(req, "ConfigurationToken", r::kPtzConfig)) {
        return invalid_arg("ter:NoConfig", "no such PTZ configuration");
      }
      return ok(r::ptz_configuration_options(cam_));
    }
    if (op == "GetNodes") return ok(r::ptz_nodes(cam_, false));
    if (op == "GetNode") {
      if (!token_is(req, "NodeToken", r::kNode)) return invalid_arg("ter:NoEntity", "no such node");
      return ok(r::ptz_nodes(cam_, true));
    }
    if (op == "GetServiceCapabilities") return ok(r::ptz_service_capabilities());
    if (op == "GetStatus") {
      if (!token_is(req, "ProfileToken", r::kProfile)) {
        return invalid_arg("ter:NoProfile", "no such profile");
      }
      std::lock_guard lock(mutex_);
      const double t = now_();
      const bool stuck = faults_.stuck_moving;
      return ok(r::ptz_status(
          cam_, faults_.no_position ? std::nullopt : std::optional(motion_.position(t)),
          stuck || motion_.pan_tilt_moving(t), stuck || motion_.zoom_moving(t), now));
    }
    if (op == "AbsoluteMove") return absolute_move(req);
    if (op == "Stop") {
      if (!token_is(req, "ProfileToken", r::kProfile)) {
        return invalid_arg("ter:NoProfile", "no such profile");
      }
      auto flag = [&](const char* name) {
        const auto e = req.child(kAnyNs, name);
        return !e || e.trimmed_text() != "false";
      };
      std::lock_guard lock(mutex_);
      motion_.stop(now_(), flag("PanTilt"), flag("Zoom"));
      return ok("<tptz:StopResponse/>");
    }
  }
  return fault("Receiver", {"ter:ActionNotSupported"},
               "camsim does not implement " + std::string(op));
}

HttpResponse SimDevice::absolute_move(const soap::Element& req) {
  if (!token_is(req, "ProfileToken", r::kProfile)) {
    return invalid_arg("ter:NoProfile", "no such profile");
  }
  const auto position = req.child(kAnyNs, "Position");
  if (!position) return invalid_arg("ter:InvalidPosition", "AbsoluteMove without a Position");
  drivers::MoveRequest move;
  const auto& c = cam_.cal;
  auto inside = [](double x, double lo, double hi) { return x >= lo && x <= hi; };
  if (const auto pt = position.child(kAnyNs, "PanTilt")) {
    if (const auto space = pt.attr("space"); space && *space != cam_.pan_tilt_space) {
      return invalid_arg("ter:SpaceNotSupported", "pan/tilt space not supported: " + *space);
    }
    move.pan = parse_double(pt.attr("x"));
    move.tilt = parse_double(pt.attr("y"));
    if (!move.pan || !move.tilt) {
      return invalid_arg("ter:InvalidPosition", "PanTilt needs numeric x and y");
    }
    if (!inside(*move.pan, c.pan.native_min, c.pan.native_max) ||
        !inside(*move.tilt, c.tilt.native_min, c.tilt.native_max)) {
      return invalid_arg("ter:InvalidPosition", "pan/tilt position out of range");
    }
  }
  if (const auto z = position.child(kAnyNs, "Zoom")) {
    if (const auto space = z.attr("space"); space && *space != cam_.zoom_space) {
      return invalid_arg("ter:SpaceNotSupported", "zoom space not supported: " + *space);
    }
    move.zoom = parse_double(z.attr("x"));
    if (!move.zoom) return invalid_arg("ter:InvalidPosition", "Zoom needs a numeric x");
    if (!inside(*move.zoom, c.zoom.native_min(), c.zoom.native_max())) {
      return invalid_arg("ter:InvalidPosition", "zoom position out of range");
    }
  }
  double pt_speed = 1.0, zoom_speed = 1.0;
  if (const auto speed = req.child(kAnyNs, "Speed")) {
    if (const auto pt = speed.child(kAnyNs, "PanTilt")) {
      const auto x = parse_double(pt.attr("x"));
      if (!x || !(*x > 0.0) || *x > 1.0)
        return invalid_arg("ter:InvalidSpeed", "speed out of (0, 1]");
      pt_speed = *x;
    }
    if (const auto z = speed.child(kAnyNs, "Zoom")) {
      const auto x = parse_double(z.attr("x"));
      if (!x || !(*x > 0.0) || *x > 1.0)
        return invalid_arg("ter:InvalidSpeed", "speed out of (0, 1]");
      zoom_speed = *x;
    }
  }
  std::lock_guard lock(mutex_);
  motion_.move_to(move, now_(), pt_speed, zoom_speed);
  return ok("<tptz:AbsoluteMoveResponse/>");
}

Delivery SimDevice::snapshot(const HttpRequest& request, SnapshotFault fault) {
  Delivery d;
  if (request.method != "GET") {
    d.response = plain(405, "text/plain", "camsim: snapshots take GET\n");
    return d;
  }
  const auto* authz = request.header("Authorization");
  const auto outcome = authz ? auth_.check_digest(*authz, request.method, request.target,
                                                  std::chrono::steady_clock::now())
                             : AuthOutcome::kMissing;
  if (outcome != AuthOutcome::kOk) {
    d.response = plain(401, "text/plain", std::string("camsim: ") + to_string(outcome) + "\n");
    for (auto& c :
         auth_.challenges(outcome == AuthOutcome::kStale, std::chrono::steady_clock::now())) {
      d.response.headers.emplace_back("WWW-Authenticate", std::move(c));
    }
    return d;
  }
  std::string jpeg;
  if (uses_view(fault)) {
    const auto bytes = encode_jpeg(render(scene_, *tags_->snapshot(), cam_, position()));
    jpeg.assign(bytes.begin(), bytes.end());
  }
  SnapshotBody body = snapshot_body(fault, std::move(jpeg));
  d.response = plain(200, body.content_type, std::move(body.bytes));
  return d;
}

Delivery SimDevice::control(const HttpRequest& request) {
  Delivery d;
  const std::string path = path_of(request.target);
  if (path == "/camsim/tags" || path.rfind("/camsim/tags/", 0) == 0) {
    d.response = tags_control(request, path);
    return d;
  }
  if (path == "/camsim/fault" && request.method == "POST") {
    try {
      const Faults faults = parse_faults(fields::parse(request.body, "(body)"));
      // The huge PNG takes a second or more to encode: here, where the test sets the fault,
      // rather than in the snapshot request, whose client has a deadline; and not under the
      // lock, which this camera's ONVIF requests wait for.
      if (faults.snapshot == SnapshotFault::kHuge) huge_png();
      std::lock_guard lock(mutex_);
      faults_ = faults;
      d.response = plain(200, "application/json", to_json(faults_).dump() + "\n");
    } catch (const FaultsError& e) {
      d.response =
          plain(400, "application/json", nlohmann::json{{"error", e.what()}}.dump() + "\n");
    }
    return d;
  }
  std::lock_guard lock(mutex_);
  if (path == "/camsim/state" && request.method == "GET") {
    const double t = now_();
    const auto p = motion_.position(t);
    nlohmann::json j = {{"id", cam_.id},
                        {"pan", p.pan},
                        {"tilt", p.tilt},
                        {"zoom", p.zoom},
                        {"pan_tilt_moving", motion_.pan_tilt_moving(t)},
                        {"zoom_moving", motion_.zoom_moving(t)},
                        {"faults", to_json(faults_)}};
    d.response = plain(200, "application/json", j.dump() + "\n");
  } else if (path == "/camsim/fault" && request.method == "GET") {
    d.response = plain(200, "application/json", to_json(faults_).dump() + "\n");
  } else if (path == "/camsim/fault" && request.method == "DELETE") {
    faults_ = {};
    d.response = plain(200, "application/json", "{}\n");
  } else {
    d.response = plain(404, "text/plain", "camsim: no such control endpoint\n");
  }
  return d;
}

// The room's tags, which every camera of this process shares: no device lock is needed.
HttpResponse SimDevice::tags_control(const HttpRequest& request, const std::string& path) {
  auto json_reply = [](int status, const nlohmann::json& j) {
    return plain(status, "application/json", j.dump() + "\n");
  };
  if (path == "/camsim/tags") {
    if (request.method != "GET")
      return plain(404, "text/plain", "camsim: no such control endpoint\n");
    nlohmann::json list = nlohmann::json::array();
    for (const Tag& t : *tags_->snapshot()) list.push_back(to_json(t));
    return json_reply(200, {{"tags", list}});
  }
  // /camsim/tags/{id}: a decimal id, else there is no such resource.
  const std::string_view digits =
      std::string_view(path).substr(std::string_view("/camsim/tags/").size());
  int id = -1;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (res.ec != std::errc() || res.ptr != digits.data() + digits.size() || id < 0 ||
      (request.method != "PUT" && request.method != "DELETE")) {
    return plain(404, "text/plain", "camsim: no such control endpoint\n");
  }
  if (request.method == "DELETE") {
    if (!tags_->erase(id))
      return plain(404, "text/plain", "camsim: no tag " + std::to_string(id) + "\n");
    return json_reply(200, nlohmann::json::object());
  }
  try {
    nlohmann::json body = fields::parse(request.body, "(body)");
    // The body is a scene file's tag entry; its id may be left out, the path names it.
    if (body.is_object() && !body.contains("id")) body["id"] = id;
    const Tag tag = parse_tag(body, "");
    if (tag.id != id) {
      throw fields::FieldError("id", "must equal the id in the path (" + std::to_string(id) + ")");
    }
    return json_reply(tags_->put(tag) ? 200 : 201, to_json(tag));
  } catch (const fields::FieldError& e) {
    return json_reply(400, {{"error", e.what()}});
  }
}

}  // namespace ptzcov::camsim
