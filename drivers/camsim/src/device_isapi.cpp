// The ISAPI personality of a simulated camera: a Hikvision PTZ dome as drivers/isapi sees it.
//
// Paths (channel n, 1 unless protocol_options.channel says otherwise; HTTP Digest on all):
//   GET /ISAPI/System/deviceInfo, GET /ISAPI/PTZCtrl/channels/n/capabilities,
//   GET /ISAPI/PTZCtrl/channels/n/status, PUT /ISAPI/PTZCtrl/channels/n/absolute,
//   PUT /ISAPI/PTZCtrl/channels/n/continuous (all-zero = stop; any other speed: notSupport),
//   GET /ISAPI/Streaming/channels/n01/picture (the current view, snapshot faults applied).
// Errors are ResponseStatus bodies as Hikvision firmware sends them: 400 with statusCode 5
// (badXmlFormat) or 6 (badXmlContent, badParameters), 403 methodNotAllowed, 404 notSupport.
//
// Units and signs are the driver's (ptzcov/isapi/isapi_camera.hpp): the scene's native pan is
// azimuth in tenths of a degree, 0..3600, clockwise (angle = -native/10 deg), tilt elevation in
// tenths, positive down (angle = -native/10 deg), zoom the ratio x 10. check_isapi_camera()
// refuses a scene whose maps differ, so such a camera needs no calibration.
//
// The seam: the motion model is linear in native units and knows nothing of wrapping. The
// device keeps an unwrapped azimuth in it: an absolute move goes to the target's equivalent
// (target + k * 3600) nearest the current unwrapped value, i.e. the short way round, and the
// status reports it wrapped into 0..3599. The renderer's map is linear and periodic in
// direction, so an unwrapped value renders correctly; /camsim/state shows it unwrapped. When
// every axis is at rest the model is rebased into 0..3600 so the value stays bounded.
//
// Faults: stuck_moving makes the reported azimuth alternate by one tenth on every status read
// (ISAPI has no move status: a position that never settles is how a stuck head shows);
// no_position answers a PTZStatus without AbsoluteHigh; soap_fault answers the named
// operations ("deviceInfo", "capabilities", "status", "absolute", "continuous"; all if none)
// with a ResponseStatus: its subcode is the subStatusCode (default badParameters for Sender,
// deviceError for Receiver), its reason the statusString, HTTP 400 (Sender) or 500.
//
// protocol_options: {"channel": 1..32, "namespace": "ver20" | "ver10" | "none" (the xmlns of
// every body: Hikvision firmwares differ; "none" as some OEM firmwares), "error_http_200": true
// (injected ResponseStatus errors come with HTTP 200, as some firmwares answer)}.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "personalities.hpp"
#include "ptzcov/camsim/device.hpp"

namespace ptzcov::camsim {

namespace {

constexpr double kTurn = 3600.0;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Options {
  int channel = 1;
  std::string xmlns = "http://www.hikvision.com/ver20/XMLSchema";
  bool error_http_200 = false;
};

Options options_of(const nlohmann::json& j) {
  Options o;
  if (j.contains("channel")) o.channel = j.at("channel").get<int>();
  if (j.contains("error_http_200")) o.error_http_200 = j.at("error_http_200").get<bool>();
  if (j.contains("namespace")) {
    const std::string ns = j.at("namespace").get<std::string>();
    o.xmlns = ns == "ver10"  ? "http://www.hikvision.com/ver10/XMLSchema"
              : ns == "none" ? ""
                             : o.xmlns;
  }
  return o;
}

std::string num(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e15) return std::to_string(static_cast<long long>(x));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string open_root(const char* name, const Options& o) {
  std::string s =
      std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<") + name + " version=\"2.0\"";
  if (!o.xmlns.empty()) s += " xmlns=\"" + o.xmlns + "\"";
  return s + ">\n";
}

std::string element(const char* name, const std::string& value) {
  return std::string("<") + name + ">" + value + "</" + name + ">\n";
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

HttpResponse xml(int status, std::string body) {
  return {status, "application/xml; charset=UTF-8", {}, std::move(body)};
}

HttpResponse response_status(int http, const Options& o, const std::string& url, int code,
                             std::string_view text, std::string_view sub) {
  return xml(http, open_root("ResponseStatus", o) + element("requestURL", xml_escape(url)) +
                       element("statusCode", std::to_string(code)) +
                       element("statusString", xml_escape(text)) +
                       element("subStatusCode", xml_escape(sub)) + "</ResponseStatus>\n");
}

std::optional<double> number(const soap::Element& e) {
  return e ? soap::finite_number(e.trimmed_text()) : std::nullopt;
}

soap::Element child_ci(const soap::Element& e, std::string_view local) {
  if (!e) return {};
  for (const soap::Element& c : e.children()) {
    if (soap::iequals(c.local_name(), local)) return c;
  }
  return {};
}

void require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw SceneError(field, reason);
}

// The map the driver assumes: angle = -native / 10 degrees.
bool isapi_map(const drivers::AxisMap& m) {
  const double k = kDeg / 10.0;
  return std::abs(m.angle_at_min + m.native_min * k) < 1e-9 &&
         std::abs(m.angle_at_max + m.native_max * k) < 1e-9;
}

}  // namespace

void check_isapi_camera(const SimCamera& cam, const std::string& where) {
  const auto& pan = cam.cal.pan;
  const auto& tilt = cam.cal.tilt;
  require(pan.native_min == 0.0 && pan.native_max == kTurn, where + ".pan.native",
          "an ISAPI azimuth is tenths of a degree over a full turn: must be [0, 3600]");
  require(isapi_map(pan), where + ".pan.angle_deg",
          "ISAPI azimuth grows clockwise seen from above: must be [0, -360] for native [0, 3600]");
  require(tilt.native_min >= -900.0 && tilt.native_max <= 900.0, where + ".tilt.native",
          "an ISAPI elevation is tenths of a degree within -900..900");
  require(isapi_map(tilt), where + ".tilt.angle_deg",
          "ISAPI elevation is tenths of a degree, positive below the horizon: must be "
          "[-native_min/10, -native_max/10]");
  require(cam.cal.zoom.native_min() == 10.0, where + ".zoom.native",
          "ISAPI absoluteZoom is the zoom ratio x 10: must start at 10 (1x)");
  require(cam.cal.zoom.native_max() > 10.0 && cam.cal.zoom.native_max() <= 10000.0,
          where + ".zoom.native", "must end above 10 and at most 10000 (1000x)");
  const std::string opts = where + ".protocol_options";
  for (const auto& [key, value] : cam.protocol_options.items()) {
    if (key == "channel") {
      require(
          value.is_number_integer() && value.get<long long>() >= 1 && value.get<long long>() <= 32,
          opts + ".channel", "must be an integer in 1..32");
    } else if (key == "namespace") {
      require(value.is_string() && (value == "ver20" || value == "ver10" || value == "none"),
              opts + ".namespace", "must be \"ver20\", \"ver10\" or \"none\"");
    } else if (key == "error_http_200") {
      require(value.is_boolean(), opts + ".error_http_200", "must be true or false");
    } else {
      throw SceneError(opts + "." + key,
                       "unknown option (known: channel, namespace, error_http_200)");
    }
  }
}

Delivery SimDevice::isapi(const HttpRequest& request, const Faults& faults) {
  const Options o = options_of(cam_.protocol_options);
  const std::string path = request.target.substr(0, request.target.find('?'));
  const std::string ch = std::to_string(o.channel);
  const std::string ptz = "/ISAPI/PTZCtrl/channels/" + ch;
  Delivery d;
  if (path == "/ISAPI/Streaming/channels/" + ch + "01/picture") {
    return snapshot(request, faults.snapshot);  // Digest and the method checked there
  }
  const auto* authz = request.header("Authorization");
  const auto outcome = authz ? auth_.check_digest(*authz, request.method, request.target,
                                                  std::chrono::steady_clock::now())
                             : AuthOutcome::kMissing;
  if (outcome != AuthOutcome::kOk) {
    d.response = response_status(401, o, path, 4, "Invalid Operation", "unAuthorized");
    for (auto& c :
         auth_.challenges(outcome == AuthOutcome::kStale, std::chrono::steady_clock::now())) {
      d.response.headers.emplace_back("WWW-Authenticate", std::move(c));
    }
    return d;
  }
  struct Route {
    std::string path, method, op;
  };
  const Route routes[] = {{"/ISAPI/System/deviceInfo", "GET", "deviceInfo"},
                          {ptz + "/capabilities", "GET", "capabilities"},
                          {ptz + "/status", "GET", "status"},
                          {ptz + "/absolute", "PUT", "absolute"},
                          {ptz + "/continuous", "PUT", "continuous"}};
  const Route* route = nullptr;
  for (const Route& r : routes) {
    if (r.path == path) route = &r;
  }
  if (!route) {
    d.response = response_status(404, o, path, 4, "Invalid Operation", "notSupport");
    return d;
  }
  if (request.method != route->method) {
    d.response = response_status(403, o, path, 4, "Invalid Operation", "methodNotAllowed");
    return d;
  }
  if (faults.applies_soap_fault(route->op)) {
    const bool sender = faults.soap_fault.code == "Sender";
    const std::string sub = !faults.soap_fault.subcode.empty() ? faults.soap_fault.subcode
                            : sender                           ? "badParameters"
                                                               : "deviceError";
    d.response = response_status(o.error_http_200 ? 200
                                 : sender         ? 400
                                                  : 500,
                                 o, path, sender ? 4 : 3, faults.soap_fault.reason, sub);
    return d;
  }
  const auto ok = [&] { return response_status(200, o, path, 1, "OK", "ok"); };
  const auto& c = cam_.cal;

  if (route->op == "deviceInfo") {
    const auto& dev = cam_.device;
    d.response = xml(
        200, open_root("DeviceInfo", o) + element("deviceName", xml_escape(cam_.id)) +
                 element("deviceDescription", "IPDome") + element("model", xml_escape(dev.model)) +
                 element("serialNumber", xml_escape(dev.serial)) +
                 element("firmwareVersion", xml_escape(dev.firmware)) +
                 element("deviceType", "IPDome") +
                 element("manufacturer", xml_escape(dev.manufacturer)) + "</DeviceInfo>\n");
    return d;
  }
  if (route->op == "capabilities") {
    auto range = [](const char* name, double lo, double hi) {
      return std::string("<") + name + "><Min>" + num(lo) + "</Min><Max>" + num(hi) + "</Max></" +
             name + ">\n";
    };
    std::string body = open_root("PTZChanelCap", o);
    if (cam_.absolute_pan || cam_.absolute_tilt) {
      // Both ranges belong to the one space; an axis the head cannot move absolutely is 0..0.
      body += "<AbsolutePanTiltPositionSpace>\n" +
              (cam_.absolute_pan ? range("XRange", c.pan.native_min, c.pan.native_max)
                                 : range("XRange", 0, 0)) +
              (cam_.absolute_tilt ? range("YRange", c.tilt.native_min, c.tilt.native_max)
                                  : range("YRange", 0, 0)) +
              "</AbsolutePanTiltPositionSpace>\n";
    }
    if (cam_.absolute_zoom) {
      body += "<AbsoluteZoomPositionSpace>\n" +
              range("ZRange", c.zoom.native_min(), c.zoom.native_max()) +
              "</AbsoluteZoomPositionSpace>\n";
    }
    body += "<ContinuousPanTiltSpace>\n" + range("XRange", -100, 100) + range("YRange", -100, 100) +
            "</ContinuousPanTiltSpace>\n<maxPresetNum>300</maxPresetNum>\n</PTZChanelCap>\n";
    d.response = xml(200, std::move(body));
    return d;
  }
  if (route->op == "status") {
    std::lock_guard lock(mutex_);
    const std::uint64_t n = position_queries_++;
    std::string body = open_root("PTZStatus", o);
    if (!faults_.no_position) {
      const auto p = motion_.position(now_());
      long az = std::lround(p.pan);
      if (faults_.stuck_moving) az += static_cast<long>(n % 2);
      az = ((az % 3600) + 3600) % 3600;
      body += "<AbsoluteHigh>\n" + element("elevation", std::to_string(std::lround(p.tilt))) +
              element("azimuth", std::to_string(az)) +
              element("absoluteZoom", std::to_string(std::lround(p.zoom))) + "</AbsoluteHigh>\n";
    }
    d.response = xml(200, body + "</PTZStatus>\n");
    return d;
  }

  // The two PUTs: a PTZData body.
  std::string error;
  const soap::Document doc = soap::Document::parse(request.body, error, {64u << 10});
  if (!doc || !soap::iequals(doc.root().local_name(), "PTZData")) {
    d.response = response_status(400, o, path, 5, "Invalid XML Format", "badXmlFormat");
    return d;
  }
  const soap::Element data = doc.root();
  if (route->op == "continuous") {
    const auto pan = number(child_ci(data, "pan")), tilt = number(child_ci(data, "tilt")),
               zoom = number(child_ci(data, "zoom"));
    if (!pan && !tilt && !zoom) {
      d.response = response_status(400, o, path, 6, "Invalid XML Content", "badXmlContent");
      return d;
    }
    if (pan.value_or(0) != 0 || tilt.value_or(0) != 0 || zoom.value_or(0) != 0) {
      d.response = response_status(403, o, path, 4, "Invalid Operation", "notSupport");
      return d;
    }
    std::lock_guard lock(mutex_);
    motion_.stop(now_(), true, true);
    d.response = ok();
    return d;
  }
  const soap::Element high = child_ci(data, "AbsoluteHigh");
  const auto el = number(child_ci(high, "elevation"));
  const auto az = number(child_ci(high, "azimuth"));
  const auto zm = number(child_ci(high, "absoluteZoom"));
  if (!high || !el || !az || !zm) {
    d.response = response_status(400, o, path, 6, "Invalid XML Content", "badXmlContent");
    return d;
  }
  if (*az < 0 || *az > kTurn || *el < c.tilt.native_min || *el > c.tilt.native_max ||
      *zm < c.zoom.native_min() || *zm > c.zoom.native_max()) {
    d.response = response_status(400, o, path, 6, "Invalid XML Content", "badParameters");
    return d;
  }
  std::lock_guard lock(mutex_);
  const double t = now_();
  drivers::NativePose cur = motion_.position(t);
  if (!motion_.pan_tilt_moving(t) && !motion_.zoom_moving(t)) {
    const double wrapped = cur.pan - kTurn * std::floor(cur.pan / kTurn);
    if (wrapped != cur.pan) {
      motion_ = drivers::Motion({wrapped, cur.tilt, cur.zoom},
                                {cam_.pan_speed, cam_.tilt_speed, cam_.zoom_speed});
      cur.pan = wrapped;
    }
  }
  drivers::MoveRequest move;
  if (cam_.absolute_pan) move.pan = cur.pan + std::remainder(*az - cur.pan, kTurn);
  if (cam_.absolute_tilt) move.tilt = *el;
  if (cam_.absolute_zoom) move.zoom = *zm;
  motion_.move_to(move, t);
  d.response = ok();
  return d;
}

}  // namespace ptzcov::camsim
