// ptzcov camsim: serves a scene's simulated ONVIF PTZ cameras on loopback ports.
#include <charconv>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <arpa/inet.h>

#include "commands.hpp"
#include "ptzcov/camsim/ptzcovd_config.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/camsim/server.hpp"

namespace ptzcov::cli {

namespace {

constexpr const char* kUsage =
    "usage: ptzcov camsim SCENE.json [--port-base N] [--only ID[,ID]] [--bind 127.0.0.1]\n"
    "                     [--print-config [--no-tags]]\n"
    "\n"
    "Serves the scene's cameras over HTTP as ONVIF devices (device service at\n"
    "/onvif/device_service), or as Axis VAPIX or Hikvision ISAPI units for a camera whose\n"
    "\"protocol\" says so: camera i (from 0) on port N + i (default 8081). --only serves a\n"
    "subset on the same ports. --bind must be a loopback address. --print-config prints\n"
    "the ptzcovd configuration for these cameras and exits; for a scene with tags its\n"
    "density is the base alone and its \"tags\" section makes ptzcovd scan for them;\n"
    "with --no-tags it is the scene's whole density and ptzcovd looks for no tags.\n"
    "Stops on SIGINT/SIGTERM.\n"
    "Fault injection: POST/DELETE http://HOST:PORT/camsim/fault (drivers/camsim/README.md).\n";

// 127.0.0.0/8 or ::1: the simulator must never be reachable from another host.
bool is_loopback(const std::string& address, bool& v6) {
  unsigned char buf[16];
  v6 = false;
  if (inet_pton(AF_INET, address.c_str(), buf) == 1) return buf[0] == 127;
  v6 = true;
  static const unsigned char kLoop6[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  return inet_pton(AF_INET6, address.c_str(), buf) == 1 && std::memcmp(buf, kLoop6, 16) == 0;
}

int usage_error(const std::string& why) {
  std::fprintf(stderr, "ptzcov camsim: %s\n%s", why.c_str(), kUsage);
  return 2;
}

}  // namespace

int run_camsim(Args args) {
  std::string scene_path, bind = "127.0.0.1", only;
  int port_base = 8081;
  bool print_config = false;
  bool find_tags = true;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&](std::string_view flag) -> std::optional<std::string> {
      if (i + 1 >= args.size()) return std::nullopt;
      (void)flag;
      return std::string(args[++i]);
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--port-base") {
      const auto v = value(a);
      if (!v) return usage_error("--port-base needs a value");
      const auto r = std::from_chars(v->data(), v->data() + v->size(), port_base);
      if (r.ec != std::errc() || r.ptr != v->data() + v->size() || port_base < 1 ||
          port_base > 65535) {
        return usage_error("--port-base: must be an integer in 1..65535");
      }
    } else if (a == "--only") {
      const auto v = value(a);
      if (!v) return usage_error("--only needs a value");
      only = *v;
    } else if (a == "--bind") {
      const auto v = value(a);
      if (!v) return usage_error("--bind needs a value");
      bind = *v;
    } else if (a == "--print-config") {
      print_config = true;
    } else if (a == "--no-tags") {
      find_tags = false;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + std::string(a));
    } else if (scene_path.empty()) {
      scene_path = a;
    } else {
      return usage_error("one scene file only");
    }
  }
  if (scene_path.empty()) return usage_error("missing SCENE.json");
  bool v6 = false;
  if (!is_loopback(bind, v6)) return usage_error("--bind: must be a loopback address");

  camsim::Scene scene;
  try {
    scene = camsim::load_scene(scene_path);
  } catch (const camsim::SceneError& e) {
    std::fprintf(stderr, "ptzcov camsim: %s: %s\n", scene_path.c_str(), e.what());
    return 2;
  }
  if (port_base + static_cast<int>(scene.cameras.size()) - 1 > 65535) {
    return usage_error("--port-base: the last camera's port exceeds 65535");
  }
  std::vector<std::size_t> served;
  for (std::size_t start = 0; !only.empty() && start <= only.size();) {
    const std::size_t comma = std::min(only.find(',', start), only.size());
    const std::string id = only.substr(start, comma - start);
    std::size_t k = 0;
    while (k < scene.cameras.size() && scene.cameras[k].id != id) ++k;
    if (k == scene.cameras.size())
      return usage_error("--only: no camera '" + id + "' in the scene");
    served.push_back(k);
    start = comma + 1;
  }

  if (!find_tags && !print_config) return usage_error("--no-tags goes with --print-config");
  if (print_config) {
    const std::string host = v6 ? "[" + bind + "]" : bind;
    std::cout << camsim::ptzcovd_config(scene, host, port_base, served, find_tags).dump(2) << "\n";
    return 0;
  }
  try {
    camsim::Server::block_stop_signals();
    camsim::Server server(scene, {bind, port_base, served, 2, {}});
    server.start();
    for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
      if (server.device(i) == nullptr) continue;
      const auto& cam = scene.cameras[i];
      // Where its driver is pointed: the ONVIF device service, or a vendor camera's base address.
      std::printf("camsim: %s (%s) on http://%s:%d%s\n", cam.id.c_str(),
                  camsim::to_string(cam.protocol), bind.c_str(), server.port(i),
                  cam.protocol == camsim::Protocol::kOnvif ? "/onvif/device_service" : "");
    }
    std::printf("camsim: ready\n");
    std::fflush(stdout);
    server.wait_for_signal();
    server.stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptzcov camsim: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace ptzcov::cli
