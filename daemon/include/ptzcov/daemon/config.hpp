// DaemonConfig: ptzcovd's configuration (JSON, comments allowed), validated with every problem
// reported by field.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/coverage/density.hpp"
#include "ptzcov/coverage/diagram.hpp"
#include "ptzcov/coverage/grid.hpp"
#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/daemon/log.hpp"
#include "ptzcov/daemon/tags_config.hpp"
#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/calibration_spec.hpp"
#include "ptzcov/fake/fake_options.hpp"

namespace ptzcov::daemon {

struct CameraConfig {
  std::string id;
  // "onvif"; "vapix" (Axis) or "isapi" (Hikvision), the vendors' HTTP interfaces; "fixed": a
  // camera that does not move, given by its "direction" and "half_angle_deg"; or "fake":
  // in-process, no url or credentials.
  std::string driver = "onvif";
  // onvif: the device service, e.g. http://127.0.0.1:8081/onvif/device_service; vapix and isapi:
  // the camera's base address, e.g. http://127.0.0.1:8082
  std::string url;
  std::string user;
  std::string password;     // never returned by the API
  std::string profile;      // media profile token; empty: the first with PTZ
  int channel = 1;          // vapix: the camera= index; isapi: the PTZ channel
  bool basic_auth = false;  // vapix, isapi: a camera offering only HTTP Basic gets the password
  // HTTP Digest answered: "any" (the strongest offered; MD5 too) or "sha256" (only SHA-256 with
  // qop=auth). Either way a weaker challenge than the camera offered before is refused.
  std::string digest = "any";
  fake::Options fake;  // the fake driver's device (fake_options.hpp)
  // Holds the position and mount. Complete unless `partial` is set: a vendor camera's config may
  // leave pan, tilt or zoom to what the camera reports, and the CameraLink completes `partial`
  // at connect (drivers::resolve_calibration); until then only position and mount are real.
  drivers::Calibration calibration;
  std::optional<drivers::CalibrationSpec> partial;
  coverage::SensingParams params;  // the model's unless the camera overrides R/kappa/sigma/lambda
};

struct LoopConfig {
  double io_timeout_s = 3.0;       // deadline of every camera call
  double settle_timeout_s = 20.0;  // longest wait for the cameras to reach their targets
  double settle_poll_s = 0.25;     // status polling while settling
  double tolerance_deg = 0.25;     // converged: every target within this of the measured pose
  double rest_poll_s = 2.0;        // at rest, how often the cameras are read back
  double retry_min_s = 1.0;        // backoff for an offline camera, doubling up to retry_max_s
  double retry_max_s = 30.0;
  // No sign of progress from the loop this long: it is hung (the watchdog stops being fed).
  // 0 (not configured): derived from the deadlines an iteration can spend (stall_limit_s()).
  double stall_timeout_s = 0.0;

  double stall_limit_s() const noexcept {
    return stall_timeout_s > 0.0 ? stall_timeout_s
                                 : settle_timeout_s + 4.0 * io_timeout_s + kComputeAllowanceS;
  }
  static constexpr double kComputeAllowanceS = 30.0;  // the core's share of one iteration
};

struct ConfigProblem {
  std::string field;  // JSON path, e.g. "cameras[1].url"
  std::string reason;
};

// The configuration's "api" section: the REST/WebSocket listener and its limits. The one
// definition of these options and of their bounds; api::ServerOptions extends it.
struct ApiConfig {
  std::string host = "127.0.0.1";
  int port = 8080;                           // 0 (not from a file): an ephemeral port
  std::int64_t max_body_bytes = 1 << 20;     // larger bodies: 413
  std::int64_t max_header_bytes = 16 << 10;  // larger request heads: 431
  int max_connections = 256;                 // beyond it new connections are refused at once
  // Beyond it a peer's new connections are refused at once (IPv6: per /64), so that one peer
  // cannot take every slot of max_connections; raise it behind a reverse proxy.
  int max_connections_per_peer = 32;
  // The request head (and the wait for it) must arrive within this; short, because a peer that
  // has not yet sent a head holds a slot without having shown a token.
  double header_timeout_s = 5.0;
  double idle_timeout_s = 30.0;  // the body after the head; a WebSocket's silent peer
  std::string tls_certificate;   // PEM paths; both or neither
  std::string tls_key;
  std::string web_root;  // the dashboard's files; empty: the installed default

  static constexpr std::int64_t kMinBodyBytes = 1024, kMaxBodyBytes = std::int64_t{1} << 30;
  static constexpr std::int64_t kMinHeaderBytes = 1024, kMaxHeaderBytes = std::int64_t{1} << 20;
  static constexpr int kMaxConnections = 100000;

  // Every value out of bounds, as fields of the "api" section ("api.max_body_bytes", ...).
  std::vector<ConfigProblem> problems() const;
};

struct DaemonConfig {
  coverage::Grid grid;
  coverage::Model model;
  coverage::SensingParams defaults;
  coverage::Density density;
  std::vector<CameraConfig> cameras;
  LoopConfig loop;
  ApiConfig api;
  TagsConfig tags;  // disabled without a "tags" section: the density is the operators' alone
  std::vector<coverage::Obstacle> obstacles;  // environment.obstacles
  // "log": {"level": "error" | "warning" | "info" | "debug"}; nothing: not given (ptzcovd's
  // --log-level wins over it; the default is info).
  std::optional<LogLevel> log_level;
  // More boxes would make every line-of-sight test, and a PUT /obstacles body, costlier than
  // a site needs: 256 covers the shelves and pillars of a large warehouse.
  static constexpr std::size_t kMaxObstacles = 256;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigProblem> problems);
  const std::vector<ConfigProblem>& problems() const noexcept { return problems_; }

 private:
  std::vector<ConfigProblem> problems_;
};

// Throws ConfigError listing every problem found (each section and camera is checked even
// when an earlier one failed).
DaemonConfig parse_config(const nlohmann::json& doc,
                          std::int64_t max_cells = coverage::Grid::kDefaultMaxCells);
// Reads and parses a file; // and /* */ comments are allowed.
DaemonConfig load_config_file(const std::string& path,
                              std::int64_t max_cells = coverage::Grid::kDefaultMaxCells);

}  // namespace ptzcov::daemon
