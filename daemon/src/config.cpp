#include "ptzcov/daemon/config.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ptzcov/drivers/calibration_json.hpp"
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

void reject_unknown(const json& obj, const std::string& path,
                    std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : obj.items()) {
    bool ok = false;
    for (const auto k : known) ok = ok || key == k;
    if (!ok) throw ScenarioError(path + "." + key, "unknown field");
  }
}

const json& object_at(const json& doc, const std::string& key, const std::string& path) {
  const auto it = doc.find(key);
  if (it == doc.end()) throw ScenarioError(path, "missing");
  if (!it->is_object()) throw ScenarioError(path, "expected an object");
  return *it;
}

std::string string_field(const json& obj, const std::string& key, const std::string& path,
                         bool required) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) throw ScenarioError(path + "." + key, "missing");
    return {};
  }
  if (!it->is_string()) throw ScenarioError(path + "." + key, "expected a string");
  return it->get<std::string>();
}

// An optional positive number: unchanged when absent.
void positive_field(const json& obj, const std::string& key, const std::string& path, double& out) {
  const auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!it->is_number() || !std::isfinite(it->get<double>()) || !(it->get<double>() > 0.0)) {
    throw ScenarioError(path + "." + key, "expected a finite number > 0");
  }
  out = it->get<double>();
}

template <class Int>
void integer_field(const json& obj, const std::string& key, const std::string& path, Int& out,
                   std::int64_t lo, std::int64_t hi) {
  const auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!it->is_number_integer() || it->get<std::int64_t>() < lo || it->get<std::int64_t>() > hi) {
    throw ScenarioError(path + "." + key, "expected an integer in [" + std::to_string(lo) + ", " +
                                              std::to_string(hi) + "]");
  }
  out = static_cast<Int>(it->get<std::int64_t>());
}

LoopConfig parse_loop(const json& j) {
  const std::string p = "loop";
  if (!j.is_object()) throw ScenarioError(p, "expected an object");
  reject_unknown(j, p,
                 {"io_timeout_s", "settle_timeout_s", "settle_poll_s", "tolerance_deg",
                  "rest_poll_s", "retry_min_s", "retry_max_s", "stall_timeout_s"});
  LoopConfig l;
  positive_field(j, "io_timeout_s", p, l.io_timeout_s);
  positive_field(j, "settle_timeout_s", p, l.settle_timeout_s);
  positive_field(j, "settle_poll_s", p, l.settle_poll_s);
  positive_field(j, "tolerance_deg", p, l.tolerance_deg);
  positive_field(j, "rest_poll_s", p, l.rest_poll_s);
  positive_field(j, "retry_min_s", p, l.retry_min_s);
  positive_field(j, "retry_max_s", p, l.retry_max_s);
  positive_field(j, "stall_timeout_s", p, l.stall_timeout_s);
  if (l.retry_max_s < l.retry_min_s)
    throw ScenarioError("loop.retry_max_s", "must be >= retry_min_s");
  return l;
}

void parse_listen(const std::string& listen, ApiConfig& api) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw ScenarioError("api.listen", "expected HOST:PORT");
  int port = 0;
  const char* begin = listen.data() + colon + 1;
  const auto [end, ec] = std::from_chars(begin, listen.data() + listen.size(), port);
  if (ec != std::errc() || end != listen.data() + listen.size() || port < 1 || port > 65535) {
    throw ScenarioError("api.listen", "port must be an integer in 1..65535");
  }
  api.host = listen.substr(0, colon);
  api.port = port;
}

// The section's shape and types; the bounds are ApiConfig's own (ApiConfig::problems()).
ApiConfig parse_api(const json& j, Problems& problems) {
  const std::string p = "api";
  if (!j.is_object()) throw ScenarioError(p, "expected an object");
  reject_unknown(j, p,
                 {"listen", "max_body_bytes", "max_header_bytes", "max_connections",
                  "idle_timeout_s", "tls", "web_root"});
  constexpr std::int64_t kAnyInt = std::numeric_limits<std::int32_t>::max();
  ApiConfig a;
  if (j.contains("listen")) parse_listen(string_field(j, "listen", p, true), a);
  integer_field(j, "max_body_bytes", p, a.max_body_bytes, -kAnyInt, kAnyInt);
  integer_field(j, "max_header_bytes", p, a.max_header_bytes, -kAnyInt, kAnyInt);
  integer_field(j, "max_connections", p, a.max_connections, -kAnyInt, kAnyInt);
  positive_field(j, "idle_timeout_s", p, a.idle_timeout_s);
  a.web_root = string_field(j, "web_root", p, false);
  if (const auto it = j.find("tls"); it != j.end()) {
    if (!it->is_object()) throw ScenarioError("api.tls", "expected an object");
    reject_unknown(*it, "api.tls", {"certificate", "key"});
    a.tls_certificate = string_field(*it, "certificate", "api.tls", true);
    a.tls_key = string_field(*it, "key", "api.tls", true);
  }
  for (auto& problem : a.problems())
    problems.add(std::move(problem.field), std::move(problem.reason));
  return a;
}

CameraConfig parse_camera(const json& j, const std::string& p,
                          const coverage::SensingParams& defaults, Problems& problems) {
  CameraConfig cam;
  bool calibrated = false;
  cam.params = defaults;
  if (!j.is_object()) throw ScenarioError(p, "expected an object");
  problems.check([&] {
    reject_unknown(j, p,
                   {"id", "position", "driver", "url", "user", "password", "profile", "calibration",
                    "fake", "R", "kappa", "sigma", "lambda"});
  });
  problems.check([&] {
    cam.id = string_field(j, "id", p, true);
    if (cam.id.empty() || cam.id.size() > 64 ||
        cam.id.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
            std::string::npos) {
      throw ScenarioError(p + ".id", "must be 1-64 characters of [A-Za-z0-9_.-]");
    }
  });
  problems.check([&] {
    cam.driver = j.contains("driver") ? string_field(j, "driver", p, true) : "onvif";
    if (cam.driver != "onvif" && cam.driver != "fake") {
      throw ScenarioError(p + ".driver",
                          "unknown driver \"" + cam.driver + "\" (known: onvif, fake)");
    }
  });
  problems.check([&] {
    const bool in_process = cam.driver == "fake";  // no address, no credentials
    cam.url = string_field(j, "url", p, !in_process);
    if (in_process && cam.url.empty()) return;
    // The ONVIF driver has no TLS: an https:// URL would pass here and fail on every connect.
    if (cam.url.rfind("https://", 0) == 0) {
      throw ScenarioError(p + ".url",
                          "https:// is not supported: the ONVIF driver has no TLS to cameras; use "
                          "the camera's http:// address on the camera network");
    }
    if (cam.url.rfind("http://", 0) != 0) throw ScenarioError(p + ".url", "must be an http:// URL");
  });
  problems.check([&] { cam.user = string_field(j, "user", p, false); });
  problems.check([&] { cam.password = string_field(j, "password", p, false); });
  problems.check([&] { cam.profile = string_field(j, "profile", p, false); });
  problems.check([&] {
    positive_field(j, "R", p, cam.params.R);
    positive_field(j, "kappa", p, cam.params.kappa);
    positive_field(j, "sigma", p, cam.params.sigma);
    if (const auto it = j.find("lambda"); it != j.end()) {
      if (!it->is_number() || !(it->get<double>() >= 0.0) || !std::isfinite(it->get<double>())) {
        throw ScenarioError(p + ".lambda", "expected a finite number >= 0");
      }
      cam.params.lambda = it->get<double>();
    }
  });
  problems.check([&] {
    const auto pos = j.find("position");
    if (pos == j.end()) throw ScenarioError(p + ".position", "missing");
    const Eigen::Vector3d position = fields::vec3(*pos, p + ".position");
    const auto cal = j.find("calibration");
    if (cal == j.end()) throw ScenarioError(p + ".calibration", "missing");
    cam.calibration = drivers::calibration_from_json(*cal, position, p + ".calibration");
    calibrated = true;
  });
  problems.check([&] {
    const auto it = j.find("fake");
    if (it == j.end()) return;
    if (cam.driver != "fake") throw ScenarioError(p + ".fake", "only for \"driver\": \"fake\"");
    cam.fake = fake::options_from_json(*it, p + ".fake");
    // The rest needs the calibration (its ranges are the default advertised ones).
    if (calibrated) (void)fake::resolve(cam.fake, cam.calibration, cam.id, p + ".fake");
  });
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
  problems.check([&] {
    reject_unknown(doc, "(document)",
                   {"environment", "model", "density", "cameras", "loop", "api"});
  });
  std::optional<coverage::Grid> grid;
  coverage::Model model;
  coverage::SensingParams defaults;
  coverage::Density density;
  problems.check([&] {
    coverage::Grid parsed = scenario::parse_environment(
        object_at(doc, "environment", "environment"), "environment", max_cells);
    if (parsed.dim() != 3)
      throw ScenarioError("environment.min", "ptzcovd needs a 3-D environment");
    grid = std::move(parsed);  // only a 3-D grid is kept: the checks below index three axes
  });
  problems.check(
      [&] { model = scenario::parse_model(object_at(doc, "model", "model"), "model", defaults); });
  problems.check([&] {
    density = scenario::parse_density(object_at(doc, "density", "density"), "density", 3);
  });
  DaemonConfig config{grid.value_or(coverage::Grid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(),
                                                   Eigen::Vector3i::Ones())),
                      model,
                      defaults,
                      density,
                      {},
                      {},
                      {}};
  problems.check([&] {
    const auto it = doc.find("cameras");
    if (it == doc.end()) throw ScenarioError("cameras", "missing");
    if (!it->is_array()) throw ScenarioError("cameras", "expected an array");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string p = "cameras[" + std::to_string(i) + "]";
      problems.check([&] {
        CameraConfig cam = parse_camera((*it)[i], p, defaults, problems);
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
        config.cameras.push_back(std::move(cam));
      });
    }
  });
  if (const auto it = doc.find("loop"); it != doc.end())
    problems.check([&] { config.loop = parse_loop(*it); });
  if (const auto it = doc.find("api"); it != doc.end())
    problems.check([&] { config.api = parse_api(*it, problems); });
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
    doc = json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    throw ConfigError(
        std::vector<ConfigProblem>{{path, std::string("malformed JSON: ") + e.what()}});
  }
  return parse_config(doc, max_cells);
}

}  // namespace ptzcov::daemon
