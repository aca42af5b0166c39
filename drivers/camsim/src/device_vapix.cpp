// The VAPIX personality of a simulated camera: param.cgi, ptz.cgi and jpg/image.cgi as an Axis
// PTZ unit answers them, over the shared motion model and renderer.
//
// Units and signs follow drivers/vapix (vapix_camera.hpp): pan/tilt degrees, pan clockwise from
// above (the scene's pan angle_deg is its native range negated), tilt the elevation, zoom 1..9999,
// field angles in tenths of a degree of the horizontal view. Errors are VAPIX's: HTTP 200 with an
// "Error: ..." body (param.cgi: "# Error: ...").
//
// protocol_options:
//   "stale_position_polls": N  (0..10, default 0) during a move, after every two fresh answers to
//                              query=position the previous answer is repeated N times, as some
//                              firmwares' position caches do
//   "auth": "digest" | "basic" (default "digest") "basic" offers only HTTP Basic
// Faults: stuck_moving makes the answered position alternate by 0.01 degree (1 zoom step) so it
// never stops changing (VAPIX's only motion signal); no_position answers query=position with an
// empty 200 body.
#include <charconv>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "personalities.hpp"
#include "ptzcov/camsim/bad_snapshot.hpp"
#include "ptzcov/camsim/device.hpp"
#include "ptzcov/camsim/render.hpp"
#include "ptzcov/soap/crypto.hpp"

namespace ptzcov::camsim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kMaxStalePolls = 10;

struct VapixOptions {
  int stale_polls = 0;
  bool basic = false;
};

VapixOptions options_of(const SimCamera& cam) {
  VapixOptions o;
  const auto& j = cam.protocol_options;
  if (auto it = j.find("stale_position_polls"); it != j.end()) o.stale_polls = it->get<int>();
  if (auto it = j.find("auth"); it != j.end()) o.basic = it->get<std::string>() == "basic";
  return o;
}

HttpResponse text(int status, std::string body) {
  return {status, "text/plain", {}, std::move(body)};
}

HttpResponse vapix_error(std::string why) {
  return text(200, "Error: " + why + "\n");
}

std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string fixed4(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed, 4);
  std::string s(buf, r.ptr);
  return s == "-0.0000" ? "0.0000" : s;
}

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i] == '+' ? ' ' : s[i];
    }
  }
  return out;
}

// Query (or form body) parameters in order; a repeated key keeps its last value.
std::vector<std::pair<std::string, std::string>> parse_query(std::string_view q) {
  std::vector<std::pair<std::string, std::string>> out;
  while (!q.empty()) {
    const auto amp = q.find('&');
    const auto part = q.substr(0, amp);
    q = amp == std::string_view::npos ? std::string_view() : q.substr(amp + 1);
    if (part.empty()) continue;
    const auto eq = part.find('=');
    out.emplace_back(decode(part.substr(0, eq)),
                     eq == std::string_view::npos ? std::string() : decode(part.substr(eq + 1)));
  }
  return out;
}

std::optional<double> number(const std::string& s) {
  return soap::finite_number(s);
}

// Full horizontal angle of view, tenths of a degree, for half vertical angle alpha.
long field_angle_tenths(const SimCamera& cam, double alpha) {
  const double h = 2.0 * std::atan(std::tan(alpha) * cam.width / cam.height);
  return std::lround(h / kDeg * 10.0);
}

// Every parameter camsim lists, root.Brand, root.Properties and root.PTZ, as "key=value" lines.
std::vector<std::string> all_params(const SimCamera& cam) {
  const auto& d = cam.device;
  const auto& c = cam.cal;
  const auto tf = [](bool b) { return b ? "true" : "false"; };
  std::vector<std::string> p = {
      "root.Brand.Brand=" + d.manufacturer,
      "root.Brand.ProdFullName=" + d.manufacturer + " " + d.model,
      "root.Brand.ProdNbr=" + d.model,
      "root.Brand.ProdShortName=" + d.model,
      "root.Brand.ProdType=PTZ Network Camera",
      "root.Properties.Firmware.Version=" + d.firmware,
      "root.Properties.Image.Format=jpeg",
      "root.Properties.Image.Resolution=" + std::to_string(cam.width) + "x" +
          std::to_string(cam.height),
      "root.Properties.PTZ.PTZ=yes",
      "root.Properties.System.SerialNumber=" + d.serial,
      "root.PTZ.CameraDefault=1",
      "root.PTZ.NbrOfCameras=1",
      "root.PTZ.ImageSource.I0.PTZEnabled=true",
  };
  if (cam.absolute_pan) {
    p.push_back("root.PTZ.Limit.L1.MaxPan=" + num(c.pan.native_max));
    p.push_back("root.PTZ.Limit.L1.MinPan=" + num(c.pan.native_min));
  }
  if (cam.absolute_tilt) {
    p.push_back("root.PTZ.Limit.L1.MaxTilt=" + num(c.tilt.native_max));
    p.push_back("root.PTZ.Limit.L1.MinTilt=" + num(c.tilt.native_min));
  }
  if (cam.absolute_zoom) {
    p.push_back("root.PTZ.Limit.L1.MaxFieldAngle=" +
                std::to_string(field_angle_tenths(cam, c.zoom.to_alpha(c.zoom.native_min()))));
    p.push_back("root.PTZ.Limit.L1.MinFieldAngle=" +
                std::to_string(field_angle_tenths(cam, c.zoom.to_alpha(c.zoom.native_max()))));
    p.push_back("root.PTZ.Limit.L1.MaxZoom=" + num(c.zoom.native_max()));
    p.push_back("root.PTZ.Limit.L1.MinZoom=" + num(c.zoom.native_min()));
  }
  p.push_back(std::string("root.PTZ.Support.S1.AbsolutePan=") + tf(cam.absolute_pan));
  p.push_back(std::string("root.PTZ.Support.S1.AbsoluteTilt=") + tf(cam.absolute_tilt));
  p.push_back(std::string("root.PTZ.Support.S1.AbsoluteZoom=") + tf(cam.absolute_zoom));
  p.push_back(std::string("root.PTZ.Support.S1.ContinuousPan=") + tf(cam.absolute_pan));
  p.push_back(std::string("root.PTZ.Support.S1.ContinuousTilt=") + tf(cam.absolute_tilt));
  p.push_back(std::string("root.PTZ.Support.S1.ContinuousZoom=") + tf(cam.absolute_zoom));
  return p;
}

HttpResponse param_list(const SimCamera& cam, const std::string& groups) {
  const auto params = all_params(cam);
  std::string body;
  std::string_view rest = groups.empty() ? std::string_view("root") : std::string_view(groups);
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    std::string group(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    const std::string asked = group;
    if (group.rfind("root", 0) != 0) group = "root." + group;
    bool any = false;
    for (const auto& line : params) {
      if (line.rfind(group + ".", 0) == 0 || line.rfind(group + "=", 0) == 0) {
        body += line + "\n";
        any = true;
      }
    }
    if (!any) return text(200, "# Error: Error -1 getting param in group '" + asked + "'\n");
  }
  return text(200, body);
}

}  // namespace

void check_vapix_camera(const SimCamera& cam, const std::string& where) {
  const auto& c = cam.cal;
  for (double x : {c.pan.native_min, c.pan.native_max}) {
    if (std::abs(c.pan.to_angle(x) + x * kDeg) > 1e-9) {
      throw SceneError(where + ".pan.angle_deg",
                       "a VAPIX pan is degrees clockwise from above: angle_deg must be the native "
                       "range negated (native [-180, 180], angle_deg [180, -180])");
    }
  }
  for (double x : {c.tilt.native_min, c.tilt.native_max}) {
    if (std::abs(c.tilt.to_angle(x) - x * kDeg) > 1e-9) {
      throw SceneError(where + ".tilt.angle_deg",
                       "a VAPIX tilt is degrees of elevation: angle_deg must equal native");
    }
  }
  if (c.zoom.native_min() < 1.0 || c.zoom.native_max() > 9999.0) {
    throw SceneError(where + ".zoom.native", "a VAPIX zoom is within 1 .. 9999");
  }
  for (const auto& [key, value] : cam.protocol_options.items()) {
    const std::string path = where + ".protocol_options." + key;
    if (key == "stale_position_polls") {
      if (!value.is_number_integer() || value.get<long long>() < 0 ||
          value.get<long long>() > kMaxStalePolls)
        throw SceneError(path, "must be an integer in 0 .. " + std::to_string(kMaxStalePolls));
    } else if (key == "auth") {
      if (!value.is_string() || (value != "digest" && value != "basic"))
        throw SceneError(path, "must be \"digest\" or \"basic\"");
    } else {
      throw SceneError(path, "unknown VAPIX option (known: stale_position_polls, auth)");
    }
  }
}

Delivery SimDevice::vapix(const HttpRequest& request, const Faults& faults) {
  Delivery d;
  const VapixOptions opt = options_of(cam_);
  const auto q = request.target.find('?');
  const std::string path = request.target.substr(0, q);
  const bool known = path == "/axis-cgi/param.cgi" || path == "/axis-cgi/com/ptz.cgi" ||
                     path == "/axis-cgi/jpg/image.cgi";
  if (!known) {
    d.response = text(404, "camsim: no such VAPIX path\n");
    return d;
  }
  if (request.method != "GET" && request.method != "POST") {
    d.response = text(405, "camsim: VAPIX CGIs take GET or POST\n");
    return d;
  }
  // Authentication: Digest as the ONVIF paths (auth_), or Basic alone when the scene says so.
  const auto* authz = request.header("Authorization");
  const auto now = std::chrono::steady_clock::now();
  if (opt.basic) {
    bool ok = false;
    if (authz && authz->rfind("Basic ", 0) == 0) {
      const auto decoded = soap::base64_decode(authz->substr(6));
      ok = decoded && *decoded == cam_.user + ":" + cam_.password;
    }
    if (!ok) {
      d.response = text(401, "camsim: Basic credentials required\n");
      d.response.headers.emplace_back("WWW-Authenticate", "Basic realm=\"camsim-" + cam_.id + "\"");
      return d;
    }
  } else if (path != "/axis-cgi/jpg/image.cgi") {  // snapshot() checks Digest itself
    const auto outcome = authz ? auth_.check_digest(*authz, request.method, request.target, now)
                               : AuthOutcome::kMissing;
    if (outcome != AuthOutcome::kOk) {
      d.response = text(401, std::string("camsim: ") + to_string(outcome) + "\n");
      for (auto& c : auth_.challenges(outcome == AuthOutcome::kStale, now))
        d.response.headers.emplace_back("WWW-Authenticate", std::move(c));
      return d;
    }
  }

  if (path == "/axis-cgi/jpg/image.cgi") {
    if (!opt.basic) return snapshot(request, faults.snapshot);
    std::string jpeg;
    if (uses_view(faults.snapshot)) {
      const auto bytes = encode_jpeg(render(scene_, *tags_->snapshot(), cam_, position()));
      jpeg.assign(bytes.begin(), bytes.end());
    }
    SnapshotBody body = snapshot_body(faults.snapshot, std::move(jpeg));
    d.response = {200, body.content_type, {}, std::move(body.bytes)};
    return d;
  }

  const std::string query = request.method == "POST"
                                ? request.body
                                : (q == std::string::npos ? "" : request.target.substr(q + 1));
  const auto args = parse_query(query);
  std::map<std::string, std::string> kv(args.begin(), args.end());

  if (path == "/axis-cgi/param.cgi") {
    if (kv["action"] != "list") {
      d.response = text(200, "# Error: camsim lists parameters only (action=list)\n");
      return d;
    }
    d.response = param_list(cam_, kv["group"]);
    return d;
  }

  // ptz.cgi
  if (auto it = kv.find("camera"); it != kv.end() && it->second != "1") {
    d.response = vapix_error("camera " + it->second + " does not exist");
    return d;
  }
  kv.erase("camera");
  const auto& c = cam_.cal;
  if (auto it = kv.find("query"); it != kv.end()) {
    if (kv.size() != 1) {
      d.response = vapix_error("query cannot be combined with other commands");
      return d;
    }
    if (it->second == "limits") {
      std::string body;
      if (cam_.absolute_pan)
        body += "MinPan=" + num(c.pan.native_min) + "\nMaxPan=" + num(c.pan.native_max) + "\n";
      if (cam_.absolute_tilt)
        body += "MinTilt=" + num(c.tilt.native_min) + "\nMaxTilt=" + num(c.tilt.native_max) + "\n";
      if (cam_.absolute_zoom)
        body +=
            "MinZoom=" + num(c.zoom.native_min()) + "\nMaxZoom=" + num(c.zoom.native_max()) + "\n";
      d.response = text(200, body);
      return d;
    }
    if (it->second != "position") {
      d.response = vapix_error("camsim answers query=position and query=limits only");
      return d;
    }
    if (faults.no_position) {
      d.response = text(200, "");
      return d;
    }
    std::lock_guard lock(mutex_);
    const double t = now_();
    const std::uint64_t k = position_queries_++;
    const bool moving = motion_.pan_tilt_moving(t) || motion_.zoom_moving(t);
    if (opt.stale_polls > 0 && moving && k > 0 && !last_position_answer_.empty() &&
        k % static_cast<std::uint64_t>(opt.stale_polls + 2) >= 2) {
      d.response = text(200, last_position_answer_);
      return d;
    }
    auto p = motion_.position(t);
    if (faults.stuck_moving && k % 2 == 1) {
      auto nudge = [](double x, double step, double hi) {
        return x + step <= hi ? x + step : x - step;
      };
      p.pan = nudge(p.pan, 0.01, c.pan.native_max);
      p.tilt = nudge(p.tilt, 0.01, c.tilt.native_max);
      p.zoom = nudge(p.zoom, 1.0, c.zoom.native_max());
    }
    std::string body;
    if (cam_.absolute_pan) body += "pan=" + fixed4(p.pan) + "\n";
    if (cam_.absolute_tilt) body += "tilt=" + fixed4(p.tilt) + "\n";
    if (cam_.absolute_zoom) {
      const double z = std::clamp(std::round(p.zoom), std::ceil(c.zoom.native_min()),
                                  std::floor(c.zoom.native_max()));
      body += "zoom=" + std::to_string(static_cast<long>(z)) + "\n";
    }
    body += "autofocus=on\n";
    last_position_answer_ = body;
    d.response = text(200, body);
    return d;
  }

  // Commands: stop, zero continuous speeds (a stop), absolute pan/tilt/zoom.
  bool stop_pt = false, stop_zoom = false;
  drivers::MoveRequest move;
  for (const auto& [key, value] : kv) {
    if (key == "move") {
      if (value != "stop") {
        d.response = vapix_error("camsim simulates move=stop only, not move=" + value);
        return d;
      }
      stop_pt = stop_zoom = true;
    } else if (key == "continuouspantiltmove" || key == "continuouszoommove") {
      const bool zero = value == "0" || value == "0,0";
      if (!zero) {
        d.response = vapix_error("camsim simulates no continuous moves, only their stop (0)");
        return d;
      }
      (key == "continuouszoommove" ? stop_zoom : stop_pt) = true;
    } else if (key == "pan" || key == "tilt" || key == "zoom") {
      const bool absolute = key == "pan"    ? cam_.absolute_pan
                            : key == "tilt" ? cam_.absolute_tilt
                                            : cam_.absolute_zoom;
      if (!absolute) {
        d.response = vapix_error(key + " is not supported by this unit");
        return d;
      }
      const auto x = number(value);
      const double lo = key == "pan"    ? c.pan.native_min
                        : key == "tilt" ? c.tilt.native_min
                                        : c.zoom.native_min();
      const double hi = key == "pan"    ? c.pan.native_max
                        : key == "tilt" ? c.tilt.native_max
                                        : c.zoom.native_max();
      if (!x) {
        d.response = vapix_error(key + "=" + value + " is not a number");
        return d;
      }
      if (*x < lo || *x > hi) {
        d.response = vapix_error(key + "=" + value + " is outside " + num(lo) + " .. " + num(hi));
        return d;
      }
      (key == "pan" ? move.pan : key == "tilt" ? move.tilt : move.zoom) = *x;
    } else {
      d.response = vapix_error("camsim does not implement ptz.cgi " + key);
      return d;
    }
  }
  std::lock_guard lock(mutex_);
  const double t = now_();
  if (stop_pt || stop_zoom) motion_.stop(t, stop_pt, stop_zoom);
  if (move.pan || move.tilt || move.zoom) motion_.move_to(move, t);
  d.response = text(204, "");
  return d;
}

}  // namespace ptzcov::camsim
