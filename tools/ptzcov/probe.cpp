// ptzcov probe: connects to one ONVIF camera and prints what the driver learned as JSON.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/onvif/onvif_camera.hpp"

namespace ptzcov::cli {
namespace {

constexpr const char* kUsage =
    "usage: ptzcov probe URL [--user U --password P] [--auth auto|digest] [--timeout S]\n"
    "                        [--profile TOKEN] [--verbose]\n"
    "\n"
    "Connects to the ONVIF device service at URL (e.g. "
    "http://127.0.0.1:8080/onvif/device_service)\n"
    "and prints {device, clock_offset_s, profiles, ptz, status, snapshot_uri} as JSON.\n"
    "  --user U --password P   credentials (WS-Security, or HTTP Digest when challenged)\n"
    "  --auth digest           never send a WS-Security token, only answer Digest challenges\n"
    "  --timeout S             deadline for the whole probe in seconds (default 10)\n"
    "  --profile TOKEN         media profile to use (default: first with PTZ)\n"
    "  --verbose               log the driver's messages to stderr\n"
    "Exit 0 on success (ptz and status are null for a camera without PTZ), 1 if a step fails,\n"
    "2 on bad arguments.\n";

nlohmann::json range(const drivers::Range& r) {
  if (!r.present()) return nullptr;
  return nlohmann::json::array({r.min, r.max});
}

}  // namespace

int run_probe(Args args) {
  onvif::OnvifConfig cfg;
  double timeout_s = 10.0;
  try {
    ArgReader reader(args, {"--user", "--password", "--timeout", "--profile", "--auth"},
                     {"--help", "-h", "--verbose"});
    if (reader.has("--help") || reader.has("-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (reader.positional().size() != 1) throw UsageError("expected one URL argument");
    cfg.device_url = reader.positional()[0];
    std::string error;
    if (!http::parse_url(cfg.device_url, error)) throw UsageError("URL: " + error);
    cfg.username = reader.value("--user").value_or("");
    cfg.password = reader.value("--password").value_or("");
    if (cfg.username.empty() && reader.value("--password")) {
      throw UsageError("--password: given without --user");
    }
    cfg.profile_token = reader.value("--profile").value_or("");
    const std::string auth = reader.value("--auth").value_or("auto");
    if (auth != "auto" && auth != "digest") {
      throw UsageError("--auth: must be auto or digest, got '" + auth + "'");
    }
    cfg.auth = auth == "digest" ? onvif::AuthPreference::kDigest : onvif::AuthPreference::kAuto;
    if (const auto t = reader.number("--timeout")) {
      if (*t <= 0 || *t > 3600) throw UsageError("--timeout: must be in (0, 3600] seconds");
      timeout_s = *t;
    }
    if (reader.has("--verbose")) {
      cfg.log = [](http::LogLevel, std::string_view m) {
        std::fprintf(stderr, "ptzcov probe: %.*s\n", static_cast<int>(m.size()), m.data());
      };
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "ptzcov probe: %s (see ptzcov probe --help)\n", e.what());
    return 2;
  }

  const auto deadline =
      drivers::Clock::now() + std::chrono::duration_cast<drivers::Clock::duration>(
                                  std::chrono::duration<double>(timeout_s));
  onvif::OnvifCamera cam(cfg);
  const drivers::Status s = cam.connect(deadline);
  const bool no_ptz = s.code == drivers::StatusCode::kUnsupported && !cam.profiles().empty();
  if (!s.ok() && !no_ptz) {
    std::fprintf(stderr, "ptzcov probe: %s failed (%s): %s\n", cam.failed_step().c_str(),
                 drivers::to_string(s.code), s.message.c_str());
    return 1;
  }

  nlohmann::json out;
  const auto& d = cam.device_info();
  out["device"] = {{"manufacturer", d.manufacturer},
                   {"model", d.model},
                   {"firmware", d.firmware},
                   {"serial", d.serial}};
  out["clock_offset_s"] = std::round(cam.clock_offset_s() * 1000.0) / 1000.0;
  out["profiles"] = nlohmann::json::array();
  for (const auto& p : cam.profiles()) {
    out["profiles"].push_back({{"token", p.token},
                               {"name", p.name},
                               {"ptz", p.ptz ? nlohmann::json(p.ptz->token) : nullptr}});
  }
  out["snapshot_uri"] =
      cam.snapshot_uri().empty() ? nlohmann::json(nullptr) : nlohmann::json(cam.snapshot_uri());
  if (no_ptz) {
    out["ptz"] = nullptr;
    out["status"] = nullptr;
    std::fprintf(stderr, "ptzcov probe: no PTZ: %s\n", s.message.c_str());
  } else {
    const auto& r = cam.ranges();
    out["ptz"] = {{"profile", cam.profile_token()}, {"pan_tilt_space", r.pan_tilt_space},
                  {"pan_range", range(r.pan)},      {"tilt_range", range(r.tilt)},
                  {"zoom_space", r.zoom_space},     {"zoom_range", range(r.zoom)}};
    drivers::PtzReading reading;
    const drivers::Status st = cam.read(reading, deadline);
    if (!st.ok()) {
      std::fprintf(stderr, "ptzcov probe: GetStatus failed (%s): %s\n", drivers::to_string(st.code),
                   st.message.c_str());
      return 1;
    }
    out["status"] = {{"pan", reading.pose.pan},
                     {"tilt", reading.pose.tilt},
                     {"zoom", reading.pose.zoom},
                     {"moving", reading.moving}};
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace ptzcov::cli
