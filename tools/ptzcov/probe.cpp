// ptzcov probe: connects to one camera over ONVIF, VAPIX or ISAPI and prints what the driver
// learned, the same JSON document for every driver, plus the calibration it would run on.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/drivers/calibration_spec.hpp"
#include "ptzcov/isapi/isapi_camera.hpp"
#include "ptzcov/onvif/onvif_camera.hpp"
#include "ptzcov/vapix/vapix_camera.hpp"

namespace ptzcov::cli {
namespace {

using nlohmann::json;

constexpr const char* kUsage =
    "usage: ptzcov probe URL [--driver onvif|vapix|isapi] [--user U --password P]\n"
    "                        [--digest any|sha256] [--timeout S] [--verbose]\n"
    "                        onvif: [--auth auto|digest] [--profile TOKEN]\n"
    "                        vapix, isapi: [--channel N] [--basic]\n"
    "\n"
    "Connects to one camera and prints, for every driver, {driver, device, auth, ptz, status,\n"
    "snapshot_uri, calibration} as JSON (ONVIF adds clock_offset_s and profiles). ptz has\n"
    "pan_range, tilt_range and zoom_range in the device's own units, null for an axis the\n"
    "camera cannot move absolutely; calibration is what the daemon would use with nothing\n"
    "configured but the mount: pan and tilt maps and the zoom as [native, half vertical angle of\n"
    "view in degrees] pairs, null where the camera does not report it (then \"missing\" says\n"
    "what the configuration must give).\n"
    "  URL                     onvif: the device service (http://127.0.0.1:8080/onvif/"
    "device_service);\n"
    "                          vapix, isapi: the camera's base address (http://127.0.0.1:8080)\n"
    "  --driver D              onvif (default), vapix (Axis) or isapi (Hikvision)\n"
    "  --user U --password P   credentials\n"
    "  --digest sha256         answer only SHA-256 Digest with qop=auth (default any)\n"
    "  --auth digest           onvif: never send a WS-Security token, only answer Digest\n"
    "  --profile TOKEN         onvif: media profile to use (default: first with PTZ)\n"
    "  --channel N             vapix: camera=N; isapi: PTZ channel N (default 1)\n"
    "  --basic                 vapix, isapi: send the password with HTTP Basic when the camera\n"
    "                          offers nothing else (in the clear: only on a trusted network)\n"
    "  --timeout S             deadline for the whole probe in seconds (default 10)\n"
    "  --verbose               log the driver's messages to stderr\n"
    "Exit 0 on success (ptz and status are null for an ONVIF camera without PTZ), 1 if a step\n"
    "fails, 2 on bad arguments.\n";

json range(const drivers::Range& r) {
  if (!r.present()) return nullptr;
  return json::array({r.min, r.max});
}

struct Options {
  std::string driver = "onvif";
  std::string url;
  std::string user;
  std::string password;
  http::DigestRequirement digest = http::DigestRequirement::kAny;
  onvif::AuthPreference auth = onvif::AuthPreference::kAuto;
  std::string profile;
  int channel = 1;
  bool basic = false;
  double timeout_s = 10.0;
  http::LogSink log;
};

Options parse(Args args, bool& help) {
  Options o;
  ArgReader reader(args,
                   {"--driver", "--user", "--password", "--timeout", "--profile", "--auth",
                    "--digest", "--channel"},
                   {"--help", "-h", "--verbose", "--basic"});
  help = reader.has("--help") || reader.has("-h");
  if (help) return o;
  if (reader.positional().size() != 1) throw UsageError("expected one URL argument");
  o.url = reader.positional()[0];
  std::string error;
  if (!http::parse_url(o.url, error)) throw UsageError("URL: " + error);
  o.driver = reader.value("--driver").value_or("onvif");
  if (o.driver != "onvif" && o.driver != "vapix" && o.driver != "isapi")
    throw UsageError("--driver: must be onvif, vapix or isapi, got '" + o.driver + "'");
  const bool onvif = o.driver == "onvif";
  o.user = reader.value("--user").value_or("");
  o.password = reader.value("--password").value_or("");
  if (o.user.empty() && reader.value("--password"))
    throw UsageError("--password: given without --user");
  const std::string digest = reader.value("--digest").value_or("any");
  if (digest != "any" && digest != "sha256")
    throw UsageError("--digest: must be any or sha256, got '" + digest + "'");
  o.digest = digest == "sha256" ? http::DigestRequirement::kSha256 : http::DigestRequirement::kAny;
  if (const auto auth = reader.value("--auth")) {
    if (!onvif) throw UsageError("--auth: only for --driver onvif (WS-Security is ONVIF's)");
    if (*auth != "auto" && *auth != "digest")
      throw UsageError("--auth: must be auto or digest, got '" + *auth + "'");
    o.auth = *auth == "digest" ? onvif::AuthPreference::kDigest : onvif::AuthPreference::kAuto;
  }
  if (const auto profile = reader.value("--profile")) {
    if (!onvif) throw UsageError("--profile: only for --driver onvif");
    o.profile = *profile;
  }
  if (const auto channel = reader.integer("--channel", 1, 64)) {
    if (onvif) throw UsageError("--channel: only for --driver vapix or isapi");
    o.channel = static_cast<int>(*channel);
  }
  if (reader.has("--basic")) {
    if (onvif) throw UsageError("--basic: only for --driver vapix or isapi");
    o.basic = true;
  }
  if (const auto t = reader.number("--timeout")) {
    if (*t <= 0 || *t > 3600) throw UsageError("--timeout: must be in (0, 3600] seconds");
    o.timeout_s = *t;
  }
  if (reader.has("--verbose")) {
    o.log = [](http::LogLevel, std::string_view m) {
      std::fprintf(stderr, "ptzcov probe: %.*s\n", static_cast<int>(m.size()), m.data());
    };
  }
  return o;
}

// What each driver knows beyond the interface: its step that failed, how it authenticated, its
// snapshot address, and (ONVIF) the clock and profiles.
struct Probed {
  std::unique_ptr<drivers::PtzCamera> camera;
  std::function<std::string()> failed_step;
  std::function<std::string()> auth;
  std::function<std::string()> snapshot_uri;
  std::function<void(json&)> extra;
};

// What the vendor drivers' configurations share (VapixConfig, IsapiConfig).
template <class Config>
Config vendor_config(const Options& o) {
  Config c;
  c.url = o.url;
  c.username = o.user;
  c.password = o.password;
  c.digest = o.digest;
  c.basic = o.basic ? http::BasicPolicy::kAllow : http::BasicPolicy::kRefuse;
  c.log = o.log;
  return c;
}

// VapixCamera and IsapiCamera have the same accessors.
template <class Camera>
Probed vendor_probe(std::unique_ptr<Camera> cam) {
  Probed p;
  auto* raw = cam.get();
  p.failed_step = [raw] { return raw->failed_step(); };
  p.auth = [raw] { return raw->auth_in_use(); };
  p.snapshot_uri = [raw] { return raw->snapshot_uri(); };
  p.camera = std::move(cam);
  return p;
}

Probed make(const Options& o) {
  Probed p;
  if (o.driver == "vapix") {
    auto c = vendor_config<vapix::VapixConfig>(o);
    c.camera = o.channel;
    p = vendor_probe(std::make_unique<vapix::VapixCamera>(std::move(c)));
  } else if (o.driver == "isapi") {
    auto c = vendor_config<isapi::IsapiConfig>(o);
    c.channel = o.channel;
    p = vendor_probe(std::make_unique<isapi::IsapiCamera>(std::move(c)));
  } else {
    onvif::OnvifConfig c;
    c.device_url = o.url;
    c.username = o.user;
    c.password = o.password;
    c.profile_token = o.profile;
    c.auth = o.auth;
    c.digest = o.digest;
    c.log = o.log;
    auto cam = std::make_unique<onvif::OnvifCamera>(std::move(c));
    auto* raw = cam.get();
    p.failed_step = [raw] { return raw->failed_step(); };
    p.auth = [raw] {
      const std::string digest = raw->digest_in_use();
      return std::string(onvif::to_string(raw->auth_mode())) +
             (digest.empty() ? "" : " (" + digest + ")");
    };
    p.snapshot_uri = [raw] { return raw->snapshot_uri(); };
    p.extra = [raw](json& out) {
      out["clock_offset_s"] = std::round(raw->clock_offset_s() * 1000.0) / 1000.0;
      out["profiles"] = json::array();
      for (const auto& prof : raw->profiles()) {
        out["profiles"].push_back({{"token", prof.token},
                                   {"name", prof.name},
                                   {"ptz", prof.ptz ? json(prof.ptz->token) : nullptr}});
      }
      if (out["ptz"].is_object()) {
        out["ptz"]["profile"] = raw->profile_token();
        out["ptz"]["pan_tilt_space"] = raw->ranges().pan_tilt_space;
        out["ptz"]["zoom_space"] = raw->ranges().zoom_space;
      }
    };
    p.camera = std::move(cam);
  }
  return p;
}

// What the daemon would run this camera on with only a level mount configured: each part the
// camera reports, null where it does not, and what the config must then give.
json calibration_of(const drivers::PtzCamera& cam) {
  const drivers::DeviceAxes axes = cam.device_axes();
  const auto axis = [](const std::optional<drivers::AxisMap>& a) -> json {
    if (!a) return nullptr;
    const double deg = 180.0 / std::numbers::pi;
    // + 0.0: an angle of -0 (a negated 0) prints as 0.
    return {{"native", {a->native_min, a->native_max}},
            {"angle_deg", {a->angle_at_min * deg + 0.0, a->angle_at_max * deg + 0.0}}};
  };
  json out = {{"pan", axis(axes.pan)}, {"tilt", axis(axes.tilt)}, {"zoom", nullptr}};
  std::string error;
  if (const auto whole = drivers::resolve_calibration({}, axes, cam.ranges(), error)) {
    out["zoom"] = drivers::calibration_to_json(*whole)["zoom"];
    return out;
  }
  out["missing"] = error;  // the first part the configuration must give
  // The zoom the camera's field angles give, even when pan or tilt is what is missing.
  drivers::CalibrationSpec placeholders;
  placeholders.pan = drivers::AxisMap{0.0, 1.0, -1.0, 1.0};
  placeholders.tilt = drivers::AxisMap{0.0, 1.0, -1.0, 0.0};
  std::string ignored;
  if (const auto z = drivers::resolve_calibration(placeholders, axes, cam.ranges(), ignored))
    out["zoom"] = drivers::calibration_to_json(*z)["zoom"];
  return out;
}

}  // namespace

int run_probe(Args args) {
  Options o;
  try {
    bool help = false;
    o = parse(std::move(args), help);
    if (help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "ptzcov probe: %s (see ptzcov probe --help)\n", e.what());
    return 2;
  }

  const auto deadline =
      drivers::Clock::now() + std::chrono::duration_cast<drivers::Clock::duration>(
                                  std::chrono::duration<double>(o.timeout_s));
  Probed p = make(o);
  drivers::PtzCamera& cam = *p.camera;
  const drivers::Status s = cam.connect(deadline);
  // An ONVIF camera without PTZ still has a device and profiles worth printing.
  const bool no_ptz = o.driver == "onvif" && s.code == drivers::StatusCode::kUnsupported &&
                      !cam.device_info().model.empty();
  if (!s.ok() && !no_ptz) {
    std::fprintf(stderr, "ptzcov probe: %s failed (%s): %s\n", p.failed_step().c_str(),
                 drivers::to_string(s.code), s.message.c_str());
    return 1;
  }

  json out;
  out["driver"] = o.driver;
  const auto& d = cam.device_info();
  out["device"] = {{"manufacturer", d.manufacturer},
                   {"model", d.model},
                   {"firmware", d.firmware},
                   {"serial", d.serial}};
  const std::string auth = p.auth();
  out["auth"] = auth.empty() ? json(nullptr) : json(auth);
  const std::string snapshot = p.snapshot_uri();
  out["snapshot_uri"] = snapshot.empty() ? json(nullptr) : json(snapshot);
  if (no_ptz) {
    out["ptz"] = nullptr;
    out["status"] = nullptr;
    out["calibration"] = nullptr;
    std::fprintf(stderr, "ptzcov probe: no PTZ: %s\n", s.message.c_str());
  } else {
    const auto& r = cam.ranges();
    out["ptz"] = {
        {"pan_range", range(r.pan)}, {"tilt_range", range(r.tilt)}, {"zoom_range", range(r.zoom)}};
    drivers::PtzReading reading;
    const drivers::Status st = cam.read(reading, deadline);
    if (!st.ok()) {
      std::fprintf(stderr, "ptzcov probe: reading the position failed (%s): %s\n",
                   drivers::to_string(st.code), st.message.c_str());
      return 1;
    }
    out["status"] = {{"pan", reading.pose.pan},
                     {"tilt", reading.pose.tilt},
                     {"zoom", reading.pose.zoom},
                     {"moving", reading.moving}};
    out["calibration"] = calibration_of(cam);
  }
  if (p.extra) p.extra(out);
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace ptzcov::cli
