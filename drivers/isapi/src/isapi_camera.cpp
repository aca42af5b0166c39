// IsapiCamera: the connect sequence, PTZ commands and snapshots over http::AuthClient.
#include "ptzcov/isapi/isapi_camera.hpp"

#include <cmath>
#include <numbers>

#include "ptzcov/drivers/move_check.hpp"
#include "ptzcov/http/jpeg_reply.hpp"
#include "ptzcov/soap/xml.hpp"

namespace ptzcov::isapi {
using drivers::Status;
using drivers::StatusCode;
using http::LogLevel;

namespace {

constexpr double kRadPerTenth = std::numbers::pi / 1800.0;
constexpr const char* kXmlType = "application/xml; charset=UTF-8";
constexpr const char* kNs = "http://www.hikvision.com/ver20/XMLSchema";

// The shorter way round between two azimuths, in tenths.
double azimuth_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), kTenthsPerTurn);
  return std::min(d, kTenthsPerTurn - d);
}

long wrap_azimuth(double a) {
  const long t = std::lround(a);
  return ((t % 3600) + 3600) % 3600;
}

bool mentions_response_status(std::string_view body) {
  return body.substr(0, 400).find("ResponseStatus") != std::string_view::npos;
}

}  // namespace

Status status_from(const ResponseStatus& rs, std::string_view what, int http_status) {
  const std::string& sub = rs.sub_status_code;
  StatusCode code = StatusCode::kHttpError;
  if (soap::iequals(sub, "notSupport") || soap::iequals(sub, "methodNotAllowed") ||
      soap::iequals(sub, "notSupported")) {
    code = StatusCode::kUnsupported;
  } else if (soap::iequals(sub, "badParameters") || soap::iequals(sub, "badXmlContent") ||
             soap::iequals(sub, "badXmlFormat") || soap::iequals(sub, "invalidContent") ||
             rs.status_code == 5 || rs.status_code == 6) {
    code = StatusCode::kInvalidArgument;
  }
  Status s = Status::Failure(code,
                             std::string(what) + ": camera answered " + rs.describe() +
                                 (http_status ? " with HTTP " + std::to_string(http_status) : ""),
                             http_status);
  s.fault_code = std::to_string(rs.status_code);
  s.fault_subcode = sub;
  return s;
}

IsapiCamera::IsapiCamera(IsapiConfig config)
    : config_(std::move(config)),
      client_({config_.username, config_.password, config_.digest, config_.basic}, config_.log,
              config_.limits) {
  if (auto u = http::parse_url(config_.url, url_error_)) {
    base_ = *u;
    // Keep a path prefix (a reverse proxy's), without the query and the trailing slash.
    std::string t = base_.target.substr(0, base_.target.find('?'));
    while (!t.empty() && t.back() == '/') t.pop_back();
    base_.target = t;
  }
  ptz_ = "/ISAPI/PTZCtrl/channels/" + std::to_string(config_.channel);
}

http::Url IsapiCamera::path(const std::string& p) const {
  http::Url u = base_;
  u.target = base_.target + p;
  return u;
}

Status IsapiCamera::fail(std::string step, Status s) {
  failed_step_ = std::move(step);
  return s;
}

Status IsapiCamera::bad(std::string_view what, const std::string& error) const {
  Status s = Status::Failure(StatusCode::kBadResponse, std::string(what) + ": " + error);
  client_.log(LogLevel::kWarning, s.message);
  return s;
}

Status IsapiCamera::request(std::string_view what, const std::string& method, const std::string& p,
                            const std::string& body, http::HttpResponse& out,
                            drivers::Deadline deadline) {
  Status s = client_.send(what, path(p), method, body, body.empty() ? "" : kXmlType, out, deadline);
  if ((s.ok() || s.code == StatusCode::kHttpError) && mentions_response_status(out.body)) {
    ResponseStatus rs;
    std::string error;
    if (parse_response_status(out.body, rs, error) && !rs.ok()) {
      s = status_from(rs, what, out.status);
      client_.log(LogLevel::kWarning, s.message);
    }
  }
  return s;
}

Status IsapiCamera::put(std::string_view what, const std::string& p, const std::string& body,
                        drivers::Deadline deadline) {
  http::HttpResponse r;
  Status s = request(what, "PUT", p, body, r, deadline);
  if (!s.ok()) return s;
  if (soap::trim(r.body).empty()) return s;  // some firmwares answer a bare 200
  std::string error;
  const soap::Document doc = parse_xml(r.body, error);
  if (!doc) return bad(what, "HTTP " + std::to_string(r.status) + " with " + error);
  if (!is_response_status(doc.root())) {
    return bad(what, "HTTP " + std::to_string(r.status) + " with <" +
                         std::string(doc.root().local_name()) + ">, not a ResponseStatus");
  }
  ResponseStatus rs;
  if (!parse_response_status(doc.root(), rs, error)) return bad(what, error);
  return s;  // not OK was mapped by request()
}

Status IsapiCamera::connect(drivers::Deadline deadline) {
  connected_ = false;
  failed_step_.clear();
  last_.reset();
  target_.reset();
  if (base_.host.empty()) {
    return fail("configuration",
                Status::Failure(StatusCode::kInvalidArgument, "ISAPI url: " + url_error_));
  }
  if (config_.channel < 1) {
    return fail(
        "configuration",
        Status::Failure(StatusCode::kInvalidArgument,
                        "ISAPI channel " + std::to_string(config_.channel) + " must be >= 1"));
  }
  http::HttpResponse r;
  std::string error;

  // 1. Identity (and the Digest challenge, answered once for the session).
  Status s = request("deviceInfo", "GET", "/ISAPI/System/deviceInfo", "", r, deadline);
  if (!s.ok()) return fail("deviceInfo", s);
  if (!parse_device_info(r.body, device_, error))
    return fail("deviceInfo", bad("deviceInfo", error));

  // 2. The channel's absolute ranges, in the device's units.
  s = request("PTZ capabilities", "GET", ptz_ + "/capabilities", "", r, deadline);
  if (!s.ok()) return fail("capabilities", s);
  Capabilities caps;
  if (!parse_capabilities(r.body, caps, error))
    return fail("capabilities", bad("PTZ capabilities", error));
  caps_ = caps;
  ranges_ = {};
  if (caps.azimuth) {
    // A full turn, however the firmware writes it (0..3600, 0..3599): 0..3600, so it wraps.
    ranges_.pan = (caps.azimuth->min == 0.0 && caps.azimuth->max >= kTenthsPerTurn - 10.0)
                      ? drivers::Range{0.0, kTenthsPerTurn}
                      : *caps.azimuth;
  }
  if (caps.elevation) ranges_.tilt = *caps.elevation;
  if (caps.zoom) ranges_.zoom = *caps.zoom;
  // ISAPI's values are integers: tenths of a degree, the zoom ratio in tenths.
  ranges_.pan.step = ranges_.tilt.step = ranges_.zoom.step = 1.0;
  if (ranges_.pan.present() || ranges_.tilt.present())
    ranges_.pan_tilt_space = "isapi:AbsoluteHigh azimuth/elevation (tenths of a degree)";
  if (ranges_.zoom.present()) ranges_.zoom_space = "isapi:AbsoluteHigh absoluteZoom (ratio x 10)";
  if (!ranges_.pan.present() && !ranges_.tilt.present() && !ranges_.zoom.present()) {
    return fail("capabilities",
                Status::Failure(StatusCode::kUnsupported,
                                "PTZ capabilities: channel " + std::to_string(config_.channel) +
                                    " advertises no absolute position space (not a PTZ channel?)"));
  }
  snapshot_uri_ =
      path("/ISAPI/Streaming/channels/" + std::to_string(config_.channel) + "01/picture")
          .to_string();

  // 3. One status read proves the channel answers with a position.
  drivers::PtzReading reading;
  s = read(reading, deadline);
  if (!s.ok()) return fail("status", s);
  connected_ = true;
  client_.log(LogLevel::kInfo, "connected to " + device_.manufacturer + " " + device_.model +
                                   " over ISAPI, channel " + std::to_string(config_.channel) +
                                   ", auth " + client_.auth_in_use());
  return Status::Ok();
}

Status IsapiCamera::read(drivers::PtzReading& out, drivers::Deadline deadline) {
  if (ranges_.pan_tilt_space.empty() && ranges_.zoom_space.empty()) {
    return Status::Failure(StatusCode::kUnsupported, "PTZ status: not connected");
  }
  http::HttpResponse r;
  Status s = request("PTZ status", "GET", ptz_ + "/status", "", r, deadline);
  if (!s.ok()) return s;
  PtzStatus st;
  std::string error;
  if (!parse_status(r.body, st, error)) return bad("PTZ status", error);
  auto need = [&](const std::optional<double>& v, bool has, const char* name) {
    if (v || !has) return true;
    error = std::string("PTZStatus has no AbsoluteHigh/") + name + ", but the camera advertises it";
    return false;
  };
  if (!need(st.azimuth, ranges_.pan.present(), "azimuth") ||
      !need(st.elevation, ranges_.tilt.present(), "elevation") ||
      !need(st.zoom, ranges_.zoom.present(), "absoluteZoom")) {
    return bad("PTZ status", error);
  }
  drivers::NativePose p = out.pose;
  if (st.azimuth) p.pan = *st.azimuth;
  if (st.elevation) p.tilt = *st.elevation;
  if (st.zoom) p.zoom = *st.zoom;

  auto away = [](const drivers::NativePose& a, const drivers::NativePose& b, double tol) {
    return azimuth_distance(a.pan, b.pan) > tol || std::abs(a.tilt - b.tilt) > tol ||
           std::abs(a.zoom - b.zoom) > tol;
  };
  const bool changed = last_ && away(p, *last_, 0.5);  // integer tenths: any change is >= 1
  bool chasing = false;
  if (target_) {
    chasing = drivers::Clock::now() - target_sent_ < config_.move_timeout &&
              away(p, *target_, 1.0 + 1e-9);
    if (!chasing) target_.reset();  // arrived, or given up on
  }
  last_ = p;
  out.pose = p;
  out.moving = changed || chasing;
  return Status::Ok();
}

Status IsapiCamera::absolute_move(const drivers::MoveRequest& move, drivers::Deadline deadline) {
  if (ranges_.pan_tilt_space.empty() && ranges_.zoom_space.empty()) {
    return Status::Failure(StatusCode::kUnsupported, "absolute_move: not connected");
  }
  if (Status s = drivers::check_move(move, ranges_, "absolute_move"); !s.ok()) return s;
  if (!move.pan && !move.tilt && !move.zoom) return Status::Ok();
  // ISAPI's AbsoluteHigh wants all three values: hold the others where they are now.
  drivers::NativePose pose;
  if (!move.pan || !move.tilt || !move.zoom) {
    drivers::PtzReading now;
    now.pose = {0.0, 0.0, ranges_.zoom.present() ? ranges_.zoom.min : 10.0};
    if (Status s = read(now, deadline); !s.ok()) return s;
    pose = now.pose;
  }
  if (move.pan) pose.pan = *move.pan;
  if (move.tilt) pose.tilt = *move.tilt;
  if (move.zoom) pose.zoom = *move.zoom;
  const long az = wrap_azimuth(pose.pan);  // 3600 (a full turn) is sent as 0
  const long el = std::lround(pose.tilt);
  const long zm = std::lround(pose.zoom);
  const std::string body = std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?>") +
                           "<PTZData version=\"2.0\" xmlns=\"" + kNs + "\"><AbsoluteHigh>" +
                           "<elevation>" + std::to_string(el) + "</elevation>" + "<azimuth>" +
                           std::to_string(az) + "</azimuth>" + "<absoluteZoom>" +
                           std::to_string(zm) + "</absoluteZoom></AbsoluteHigh></PTZData>";
  Status s = put("absolute_move", ptz_ + "/absolute", body, deadline);
  if (!s.ok()) return s;
  target_ = drivers::NativePose{static_cast<double>(az), static_cast<double>(el),
                                static_cast<double>(zm)};
  target_sent_ = drivers::Clock::now();
  return s;
}

Status IsapiCamera::stop(drivers::Deadline deadline) {
  if (ranges_.pan_tilt_space.empty() && ranges_.zoom_space.empty()) {
    return Status::Failure(StatusCode::kUnsupported, "stop: not connected");
  }
  target_.reset();
  return put("stop", ptz_ + "/continuous",
             std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?><PTZData version=\"2.0\" "
                         "xmlns=\"") +
                 kNs + "\"><pan>0</pan><tilt>0</tilt><zoom>0</zoom></PTZData>",
             deadline);
}

Status IsapiCamera::snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline deadline) {
  if (snapshot_uri_.empty())
    return Status::Failure(StatusCode::kUnsupported, "snapshot: not connected");
  http::HttpResponse r;
  Status s = request("snapshot", "GET",
                     "/ISAPI/Streaming/channels/" + std::to_string(config_.channel) + "01/picture",
                     "", r, deadline);
  if (!s.ok()) return s;
  if (const std::string why = http::jpeg_problem(r); !why.empty()) return bad("snapshot", why);
  jpeg.assign(r.body.begin(), r.body.end());
  return Status::Ok();
}

drivers::DeviceAxes IsapiCamera::device_axes() const {
  drivers::DeviceAxes a;
  // Both angles are the negated device value: azimuth is clockwise, elevation positive down.
  auto map = [](const drivers::Range& r) {
    return drivers::AxisMap{r.min, r.max, -r.min * kRadPerTenth, -r.max * kRadPerTenth};
  };
  if (ranges_.pan.present()) a.pan = map(ranges_.pan);
  if (ranges_.tilt.present()) a.tilt = map(ranges_.tilt);
  return a;
}

}  // namespace ptzcov::isapi
