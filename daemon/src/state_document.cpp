#include "ptzcov/daemon/state_document.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

double degrees(double radians) {
  return radians * 180.0 / std::numbers::pi;
}

json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

json native(const drivers::NativePose& p) {
  return {{"pan", p.pan}, {"tilt", p.tilt}, {"zoom", p.zoom}};
}

}  // namespace

std::int64_t unix_ms_now() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string utc_timestamp_now() {
  const std::int64_t ms = unix_ms_now();
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms % 1000));
  return buffer;
}

json redact_camera(const json& camera) {
  json c = camera;
  if (c.is_object()) {
    const bool set = c.contains("password") && c["password"].is_string() &&
                     !c["password"].get<std::string>().empty();
    c.erase("password");
    c["password_set"] = set;
  }
  return c;
}

json obstacles_to_json(const std::vector<coverage::Obstacle>& obstacles) {
  json boxes = json::array();
  for (const auto& box : obstacles) {
    json lo = json::array(), hi = json::array();
    for (Eigen::Index d = 0; d < box.min.size(); ++d) {
      lo.push_back(box.min[d]);
      hi.push_back(box.max[d]);
    }
    boxes.push_back({{"min", std::move(lo)}, {"max", std::move(hi)}});
  }
  return boxes;
}

json state_document(const DaemonConfig& config, const IterationReport* report,
                    const StateFlags& flags) {
  json doc;
  doc["iteration"] = report ? report->iteration : 0;
  doc["H"] = report && !report->model_cameras.empty() ? json(report->H) : json(nullptr);
  doc["converged"] = report ? report->converged : false;
  doc["paused"] = flags.paused;
  doc["updated_at"] = utc_timestamp_now();
  doc["iteration_seconds"] = report ? report->seconds : 0.0;
  doc["loop_error"] = flags.loop_error.empty() ? json(nullptr)
                                               : json{{"message", flags.loop_error},
                                                      {"failures", flags.loop_failures},
                                                      {"since", flags.loop_error_since}};
  doc["config_revision"] = flags.config_revision;
  doc["density_revision"] = flags.density_revision;
  doc["state_revision"] = flags.state_revision;
  json cameras = json::array();
  for (std::size_t i = 0; i < config.cameras.size(); ++i) {
    const CameraConfig& cfg = config.cameras[i];
    const CameraReport* r = report && i < report->cameras.size() && report->cameras[i].id == cfg.id
                                ? &report->cameras[i]
                                : nullptr;
    json c = {{"id", cfg.id}, {"position", vec(cfg.calibration.position)}};
    c["status"] = !r ? "unknown" : r->online ? "online" : "offline";
    const bool measured = r && r->native.has_value();
    c["direction"] = measured ? vec(r->direction) : json(nullptr);
    c["half_angle_deg"] = measured ? json(degrees(r->half_angle)) : json(nullptr);
    c["native"] = measured ? native(*r->native) : json(nullptr);
    if (r && r->target_native) {
      c["target"] = {{"direction", vec(r->target_direction)},
                     {"half_angle_deg", degrees(r->target_half_angle)},
                     {"native", native(*r->target_native)}};
    } else {
      c["target"] = nullptr;
    }
    c["cell_mass"] = r ? r->cell_mass : 0.0;
    c["last_error"] = r ? r->last_error : std::string{};
    c["io_errors"] = r ? r->io_errors : 0;
    // The settle rule's state (camera_link.hpp) and the calibration's overreach: why an online
    // camera may have a last_error.
    c["settle"] = !r                     ? "normal"
                  : r->unsettled         ? "unsettled"
                  : r->move_status_stuck ? "move_status_stuck"
                                         : "normal";
    c["range_mismatches"] = r ? r->range_mismatches : std::vector<std::string>{};
    cameras.push_back(std::move(c));
  }
  doc["cameras"] = std::move(cameras);
  // What the loop runs on (the accepted ones may be newer: GET /obstacles).
  doc["obstacles"] = obstacles_to_json(config.obstacles);
  return doc;
}

}  // namespace ptzcov::daemon
