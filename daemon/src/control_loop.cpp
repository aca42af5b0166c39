#include "ptzcov/daemon/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "concurrently.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/camera_model.hpp"

namespace ptzcov::daemon {
namespace {

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

ControlLoop::ControlLoop(DaemonConfig config, const CameraFactory& factory,
                         coverage::EngineOptions engine)
    : config_(std::move(config)),
      site_(
          std::make_shared<const coverage::Site>(config_.grid, config_.density, config_.obstacles)),
      engine_(engine) {
  links_.reserve(config_.cameras.size());
  for (const auto& cam : config_.cameras) links_.emplace_back(cam, factory);
}

void ControlLoop::set_density(coverage::Density density) {
  site_ = std::make_shared<const coverage::Site>(config_.grid, density, config_.obstacles);
  config_.density = std::move(density);
}

void ControlLoop::reconfigure(DaemonConfig config, const CameraFactory& factory) {
  std::vector<CameraLink> links;
  links.reserve(config.cameras.size());
  for (const auto& cam : config.cameras) {
    const auto same = std::find_if(links_.begin(), links_.end(),
                                   [&](const CameraLink& l) { return l.same_connection(cam); });
    if (same != links_.end()) {
      links.push_back(std::move(*same));
      links.back().update_config(cam);
    } else {
      links.emplace_back(cam, factory);
    }
  }
  links_ = std::move(links);
  site_ = std::make_shared<const coverage::Site>(config.grid, config.density, config.obstacles);
  config_ = std::move(config);
}

IterationReport ControlLoop::step() {
  IterationReport report;
  report.iteration = ++iteration_;
  const auto now = drivers::Clock::now();
  const auto start = std::chrono::steady_clock::now();
  const auto finish = [&] {
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t i = 0; i < links_.size(); ++i) {
      report.cameras[i].io_errors = links_[i].io_errors();
      report.cameras[i].online = links_[i].online();
      report.cameras[i].last_error = links_[i].last_error();
      report.cameras[i].move_status_stuck = links_[i].move_status_stuck();
      report.cameras[i].unsettled = links_[i].unsettled();
      report.cameras[i].range_mismatches = links_[i].range_mismatches();
      report.cameras[i].status_changed =
          links_[i].take_transition() != CameraLink::Announced::kNothing;
    }
    return report;
  };
  for_each_concurrently(links_.size(),
                        [&](std::size_t i) { links_[i].refresh(config_.loop, now); });

  std::vector<std::size_t> online;
  std::vector<coverage::Camera> cameras;
  report.cameras.resize(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const CameraLink& link = links_[i];
    CameraReport& r = report.cameras[i];
    r.id = link.config().id;
    r.online = link.online();
    r.last_error = link.last_error();
    if (!link.online() || !link.reading()) continue;
    const auto& cal = link.calibration();  // cut to what the camera advertises
    const drivers::ModelPose pose = drivers::to_model(cal, link.reading()->pose);
    r.native = link.reading()->pose;
    r.direction = pose.v;
    r.half_angle = pose.alpha;
    cameras.push_back(drivers::model_camera(cal, pose, link.config().params, link.movable()));
    online.push_back(i);
    report.model_camera_ids.push_back(r.id);
  }
  report.model_cameras = cameras;
  if (cameras.empty()) return finish();

  const auto compute_start = std::chrono::steady_clock::now();
  const coverage::DiscreteStep law =
      coverage::discrete_step(engine_, *site_, config_.model, cameras);
  report.compute_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - compute_start).count();
  report.H = law.start.H;
  const double tolerance = config_.loop.tolerance_deg * std::numbers::pi / 180.0;
  report.converged = true;
  std::vector<drivers::MoveRequest> moves(online.size());
  for (std::size_t k = 0; k < online.size(); ++k) {
    CameraReport& r = report.cameras[online[k]];
    const auto& cal = links_[online[k]].calibration();
    const coverage::Camera& next = law.next[k];
    r.cell_mass = law.start.cells[k].mass;
    const drivers::NativePose target = links_[online[k]].reachable(
        drivers::to_native(cal, next.direction, next.half_angle, r.native));
    const drivers::ModelPose reached = drivers::to_model(cal, target);
    r.target_native = target;
    r.target_direction = reached.v;
    r.target_half_angle = reached.alpha;
    if (angle_between(reached.v, r.direction) > tolerance ||
        std::abs(reached.alpha - r.half_angle) > tolerance) {
      report.converged = false;
    }
    moves[k] = {target.pan, target.tilt, target.zoom};
  }
  if (!report.converged) {
    for_each_concurrently(online.size(), [&](std::size_t k) {
      links_[online[k]].move_and_settle(moves[k], config_.loop, cancel_);
    });
  }
  return finish();
}

}  // namespace ptzcov::daemon
