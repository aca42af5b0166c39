#include "ptzcov/daemon/config.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/density_limits.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/drivers/fixed_camera.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

std::string join_problems(const std::vector<ConfigProblem>& problems) {
  std::string text;
  for (const auto& p : problems) text += (text.empty() ? "" : "; ") + p.field + ": " + p.reason;
  return text;
}

// Runs one check; a failure becomes a problem and the next check still runs.
class Problems {
 public:
  void check(const std::function<void()>& f) {
    try {
      f();
    } catch (const fields::FieldError& e) {
      list_.push_back({e.field(), e.reason()});
    } catch (const std::invalid_argument& e) {
      list_.push_back({"(config)", e.what()});
    }
  }
  void add(std::string field, std::string reason) {
    list_.push_back({std::move(field), std::move(reason)});
  }
  bool empty() const noexcept { return list_.empty(); }
  std::vector<ConfigProblem>& list() noexcept { return list_; }

 private:
  std::vector<ConfigProblem> list_;
};

using scenario::ScenarioError;

// Some cell centre lies outside every box. Stops at the first free cell, which in a real site
// is one of the first few, so that checking a config on every write stays cheap.
bool leaves_a_cell(const coverage::Grid& grid, std::span<const coverage::Obstacle> boxes) {
  if (boxes.empty()) return true;
  const Eigen::VectorXi& n = grid.resolution();
  Eigen::VectorXd x(3);
  for (std::int64_t iz = 0; iz < n[2]; ++iz) {
    x[2] = grid.centre(2, iz);
    for (std::int64_t iy = 0; iy < n[1]; ++iy) {
      x[1] = grid.centre(1, iy);
      for (std::int64_t ix = 0; ix < n[0]; ++ix) {
        x[0] = grid.centre(0, ix);
        bool inside = false;
        for (const auto& box : boxes) {
          if (coverage::contains(box, x)) {
            inside = true;
            break;
          }
        }
        if (!inside) return true;
      }
    }
  }
  return false;
}

LoopConfig parse_loop(fields::Object j) {
  LoopConfig l;
  j.read_positive("io_timeout_s", l.io_timeout_s);
  j.read_positive("settle_timeout_s", l.settle_timeout_s);
  j.read_positive("settle_poll_s", l.settle_poll_s);
  j.read_positive("tolerance_deg", l.tolerance_deg);
  j.read_positive("rest_poll_s", l.rest_poll_s);
  j.read_positive("retry_min_s", l.retry_min_s);
  j.read_positive("retry_max_s", l.retry_max_s);
  j.read_positive("stall_timeout_s", l.stall_timeout_s);
  j.finish();
  if (l.retry_max_s < l.retry_min_s)
    throw ScenarioError(j.path_of("retry_max_s"), "must be >= retry_min_s");
  return l;
}

void parse_listen(const std::string& listen, const std::string& path, ApiConfig& api) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0) throw ScenarioError(path, "expected HOST:PORT");
  int port = 0;
  const char* begin = listen.data() + colon + 1;
  const auto [end, ec] = std::from_chars(begin, listen.data() + listen.size(), port);
  if (ec != std::errc() || end != listen.data() + listen.size() || port < 1 || port > 65535) {
    throw ScenarioError(path, "port must be an integer in 1..65535");
  }
  api.host = listen.substr(0, colon);
  api.port = port;
}

// The section's shape and types; the bounds are ApiConfig's own (ApiConfig::problems()).
ApiConfig parse_api(fields::Object j, Problems& problems) {
  constexpr std::int64_t kAnyInt = std::numeric_limits<std::int32_t>::max();
  ApiConfig a;
  if (const auto* listen = j.find("listen"))
    parse_listen(fields::string(*listen, j.path_of("listen")), j.path_of("listen"), a);
  j.read_integer("max_body_bytes", a.max_body_bytes, -kAnyInt, kAnyInt);
  j.read_integer("max_header_bytes", a.max_header_bytes, -kAnyInt, kAnyInt);
  j.read_integer("max_connections", a.max_connections, -kAnyInt, kAnyInt);
  j.read_integer("max_connections_per_peer", a.max_connections_per_peer, -kAnyInt, kAnyInt);
  j.read_positive("header_timeout_s", a.header_timeout_s);
  j.read_positive("idle_timeout_s", a.idle_timeout_s);
  j.read_string("web_root", a.web_root);
  if (j.has("tls")) {
    fields::Object tls = j.object("tls");
    a.tls_certificate = tls.string("certificate");
    a.tls_key = tls.string("key");
    tls.finish();
  }
  j.finish();
  for (auto& problem : a.problems())
    problems.add(std::move(problem.field), std::move(problem.reason));
  return a;
}

void check_camera_id(const std::string& id, const std::string& path) {
  if (id.empty() || id.size() > 64 ||
      id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
          std::string::npos) {
    throw ScenarioError(path, "must be 1-64 characters of [A-Za-z0-9_.-]");
  }
}

void check_camera_url(const std::string& url, const std::string& path) {
  // The ONVIF driver has no TLS: an https:// URL would pass here and fail on every connect.
  if (url.rfind("https://", 0) == 0) {
    throw ScenarioError(path,
                        "https:// is not supported: the camera drivers have no TLS; use "
                        "the camera's http:// address on the camera network");
  }
  if (url.rfind("http://", 0) != 0) throw ScenarioError(path, "must be an http:// URL");
}

// Each check reads one member first, so that a member whose value is refused is still known to
// finish() and is not reported a second time as unknown.
CameraConfig parse_camera(fields::Object j, const coverage::SensingParams& defaults,
                          Problems& problems) {
  CameraConfig cam;
  bool calibrated = false;
  cam.params = defaults;
  problems.check([&] {
    cam.id = j.string("id");
    check_camera_id(cam.id, j.path_of("id"));
  });
  problems.check([&] {
    j.read_string("driver", cam.driver);
    if (cam.driver != "onvif" && cam.driver != "vapix" && cam.driver != "isapi" &&
        cam.driver != "fixed" && cam.driver != "fake") {
      throw ScenarioError(j.path_of("driver"), "unknown driver \"" + cam.driver +
                                                   "\" (known: onvif, vapix, isapi, fixed, fake)");
    }
  });
  const bool fixed = cam.driver == "fixed";
  problems.check([&] {
    if (fixed) {
      // Nothing to talk to: an address or credentials would suggest otherwise.
      for (const char* key : {"url", "user", "password", "profile", "digest"}) {
        if (j.find(key)) throw ScenarioError(j.path_of(key), "not for \"driver\": \"fixed\"");
      }
      return;
    }
    const bool in_process = cam.driver == "fake";  // no address, no credentials
    if (in_process) {
      j.read_string("url", cam.url);
      if (cam.url.empty()) return;
    } else {
      cam.url = j.string("url");
    }
    check_camera_url(cam.url, j.path_of("url"));
  });
  problems.check([&] { j.read_string("user", cam.user); });
  problems.check([&] { j.read_string("password", cam.password); });
  problems.check([&] { j.read_string("profile", cam.profile); });
  problems.check([&] {
    if (!j.find("digest")) return;
    cam.digest = j.string("digest");
    if (cam.digest != "any" && cam.digest != "sha256") {
      throw ScenarioError(j.path_of("digest"),
                          "must be \"any\" (the strongest HTTP Digest the camera offers, MD5 "
                          "included) or \"sha256\" (only SHA-256 with qop=auth)");
    }
    if (cam.driver == "fake")
      throw ScenarioError(j.path_of("digest"),
                          "only for \"driver\": \"onvif\", \"vapix\" or \"isapi\"");
  });
  const bool vendor = cam.driver == "vapix" || cam.driver == "isapi";
  problems.check([&] {
    if (!j.find("basic_auth")) return;
    j.read_boolean("basic_auth", cam.basic_auth);
    if (!vendor)
      throw ScenarioError(j.path_of("basic_auth"),
                          "only for \"driver\": \"vapix\" or \"isapi\" (ONVIF cameras get "
                          "WS-Security or HTTP Digest)");
  });
  problems.check([&] {
    // VAPIX's word for the video channel is "camera", ISAPI's "channel": each driver its own.
    for (const auto& [key, driver] :
         {std::pair{"camera", "vapix"}, std::pair{"channel", "isapi"}}) {
      if (!j.find(key)) continue;
      if (cam.driver != driver)
        throw ScenarioError(j.path_of(key), std::string("only for \"driver\": \"") + driver + "\"");
      j.read_integer(key, cam.channel, 1, 64);
    }
  });
  problems.check([&] { j.read_positive("R", cam.params.R); });
  problems.check([&] { j.read_positive("kappa", cam.params.kappa); });
  problems.check([&] { j.read_positive("sigma", cam.params.sigma); });
  problems.check([&] { j.read_non_negative("lambda", cam.params.lambda); });
  problems.check([&] {
    const fields::Json* calibration = j.find("calibration");
    const Eigen::Vector3d position = j.vec3("position");
    if (fixed) {
      // Known whatever goes wrong below, so that none is reported a second time as unknown.
      (void)j.find("direction");
      (void)j.find("half_angle_deg");
      if (calibration)
        throw ScenarioError(j.path_of("calibration"),
                            "not for \"driver\": \"fixed\": give \"direction\" and "
                            "\"half_angle_deg\"");
      const Eigen::Vector3d direction = j.vec3("direction");
      const double half_angle = j.number("half_angle_deg");
      std::string error;
      const auto cal = drivers::fixed_calibration(position, direction,
                                                  half_angle * std::numbers::pi / 180.0, error);
      if (!cal) {
        const std::string key = error.substr(0, error.find(':'));
        throw ScenarioError(j.path_of(key), error.substr(error.find(':') + 2));
      }
      cam.calibration = *cal;
      calibrated = true;
      return;
    }
    for (const char* key : {"direction", "half_angle_deg"}) {
      if (j.find(key))
        throw ScenarioError(j.path_of(key),
                            "only for \"driver\": \"fixed\" (a PTZ camera's view is read from it)");
    }
    if (vendor) {
      // The vendor interfaces report angles: what the config leaves out comes from the camera.
      static const fields::Json kLevel = fields::Json::object();
      drivers::CalibrationSpec spec = drivers::calibration_spec_from_json(
          calibration ? *calibration : kLevel, position, j.path_of("calibration"));
      cam.calibration.position = spec.position;
      cam.calibration.mount = spec.mount;
      if (spec.complete()) {
        cam.calibration.pan = *spec.pan;
        cam.calibration.tilt = *spec.tilt;
        cam.calibration.zoom = *spec.zoom;
      } else {
        cam.partial = std::move(spec);
      }
      calibrated = true;
      return;
    }
    if (!calibration) throw ScenarioError(j.path_of("calibration"), "missing");
    cam.calibration =
        drivers::calibration_from_json(*calibration, position, j.path_of("calibration"));
    calibrated = true;
  });
  problems.check([&] {
    const fields::Json* options = j.find("fake");
    if (!options) return;
    if (cam.driver != "fake")
      throw ScenarioError(j.path_of("fake"), "only for \"driver\": \"fake\"");
    cam.fake = fake::options_from_json(*options, j.path_of("fake"));
    // The rest needs the calibration (its ranges are the default advertised ones).
    if (calibrated) (void)fake::resolve(cam.fake, cam.calibration, cam.id, j.path_of("fake"));
  });
  problems.check([&] { j.finish(); });
  return cam;
}

}  // namespace

std::vector<ConfigProblem> ApiConfig::problems() const {
  std::vector<ConfigProblem> out;
  const auto outside = [](std::int64_t v, std::int64_t lo, std::int64_t hi) {
    return v < lo || v > hi;
  };
  const auto range = [](std::int64_t lo, std::int64_t hi) {
    return "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
  if (outside(port, 0, 65535)) out.push_back({"api.listen", "port must be in 1..65535"});
  if (outside(max_body_bytes, kMinBodyBytes, kMaxBodyBytes))
    out.push_back({"api.max_body_bytes", range(kMinBodyBytes, kMaxBodyBytes)});
  if (outside(max_header_bytes, kMinHeaderBytes, kMaxHeaderBytes))
    out.push_back({"api.max_header_bytes", range(kMinHeaderBytes, kMaxHeaderBytes)});
  if (outside(max_connections, 1, kMaxConnections))
    out.push_back({"api.max_connections", range(1, kMaxConnections)});
  if (outside(max_connections_per_peer, 1, kMaxConnections))
    out.push_back({"api.max_connections_per_peer", range(1, kMaxConnections)});
  if (!(header_timeout_s > 0.0) || !std::isfinite(header_timeout_s))
    out.push_back({"api.header_timeout_s", "expected a finite number > 0"});
  if (!(idle_timeout_s > 0.0) || !std::isfinite(idle_timeout_s))
    out.push_back({"api.idle_timeout_s", "expected a finite number > 0"});
  if (tls_certificate.empty() != tls_key.empty())
    out.push_back({"api.tls", "certificate and key go together"});
  for (const auto& [field, path] :
       {std::pair{"api.tls.certificate", tls_certificate}, std::pair{"api.tls.key", tls_key}}) {
    std::error_code ec;
    if (!path.empty() && !std::filesystem::is_regular_file(path, ec))
      out.push_back({field, "no such file: " + path});
  }
  return out;
}

ConfigError::ConfigError(std::vector<ConfigProblem> problems)
    : std::runtime_error(join_problems(problems)), problems_(std::move(problems)) {}

DaemonConfig parse_config(const json& doc, std::int64_t max_cells) {
  Problems problems;
  if (!doc.is_object())
    throw ConfigError(std::vector<ConfigProblem>{{"(document)", "expected a JSON object"}});
  fields::Object top(doc, "");
  std::optional<coverage::Grid> grid;
  std::vector<coverage::Obstacle> obstacles;
  coverage::Model model;
  coverage::SensingParams defaults;
  coverage::Density density;
  problems.check([&] {
    scenario::Environment parsed =
        scenario::parse_environment(top.object("environment").json(), "environment", max_cells);
    if (parsed.grid.dim() != 3)
      throw ScenarioError("environment.min", "ptzcovd needs a 3-D environment");
    grid = std::move(parsed.grid);  // only a 3-D grid is kept: the checks below index three axes
    obstacles = std::move(parsed.obstacles);
  });
  problems.check(
      [&] { model = scenario::parse_model(top.object("model").json(), "model", defaults); });
  problems.check(
      [&] { density = scenario::parse_density(top.object("density").json(), "density", 3); });
  problems.check([&] {
    if (grid) DensityLimits::of(*grid).check(density, "density");
  });
  DaemonConfig config{grid.value_or(coverage::Grid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(),
                                                   Eigen::Vector3i::Ones())),
                      model,
                      defaults,
                      density,
                      {},
                      {},
                      {},
                      {},
                      std::move(obstacles)};
  problems.check([&] {
    if (config.obstacles.size() > DaemonConfig::kMaxObstacles)
      throw ScenarioError("environment.obstacles",
                          "at most " + std::to_string(DaemonConfig::kMaxObstacles) +
                              " boxes, got " + std::to_string(config.obstacles.size()));
    if (grid && !leaves_a_cell(*grid, config.obstacles))
      throw ScenarioError("environment.obstacles",
                          "cover every cell centre of the environment (nothing is left to cover)");
  });
  problems.check([&] {
    const fields::Json& cameras = fields::array(top.at("cameras"), "cameras");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      const std::string p = fields::index("cameras", i);
      problems.check([&] {
        CameraConfig cam = parse_camera(fields::Object(cameras[i], p), defaults, problems);
        if (!cam.id.empty() && !ids.insert(cam.id).second) {
          throw ScenarioError(p + ".id", "duplicate id \"" + cam.id + "\"");
        }
        if (grid) {
          const Eigen::Vector3d& x = cam.calibration.position;
          for (int d = 0; d < 3; ++d) {
            if (x[d] < grid->min()[d] || x[d] > grid->max()[d]) {
              throw ScenarioError(p + ".position", "outside the environment");
            }
          }
        }
        // The mount is where the camera stands in the site frame (calibration.position).
        for (std::size_t k = 0; k < config.obstacles.size(); ++k) {
          if (coverage::contains(config.obstacles[k], cam.calibration.position)) {
            throw ScenarioError(p + ".position",
                                "inside " + fields::index("environment.obstacles", k) +
                                    " (a camera must stand outside every obstacle)");
          }
        }
        config.cameras.push_back(std::move(cam));
      });
    }
  });
  if (top.has("loop")) problems.check([&] { config.loop = parse_loop(top.object("loop")); });
  if (top.has("api")) problems.check([&] { config.api = parse_api(top.object("api"), problems); });
  if (top.has("tags"))
    problems.check([&] { config.tags = parse_tags(top.object("tags").json(), "tags"); });
  if (top.has("log")) {
    problems.check([&] {
      fields::Object log = top.object("log");
      if (log.has("level")) {
        const std::string level = log.string("level");
        config.log_level = log_level_from_string(level);
        if (!config.log_level) {
          throw ScenarioError(log.path_of("level"),
                              "expected error, warning, info or debug, not \"" + level + "\"");
        }
      }
      log.finish();
    });
  }
  problems.check([&] { top.finish(); });
  if (!problems.empty()) throw ConfigError(std::move(problems.list()));
  return config;
}

DaemonConfig load_config_file(const std::string& path, std::int64_t max_cells) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(std::vector<ConfigProblem>{{path, "cannot read"}});
  std::stringstream text;
  text << in.rdbuf();
  json doc;
  try {
    doc = fields::parse(text.str(), path, /*comments=*/true);
  } catch (const fields::FieldError& e) {
    throw ConfigError(std::vector<ConfigProblem>{{e.field(), e.reason()}});
  }
  return parse_config(doc, max_cells);
}

}  // namespace ptzcov::daemon
