// ControlLoop: the discrete-time law (24) closed on the cameras' measured state: read every
// camera, compute the targets on the site model, move, settle, report.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/site.hpp"
#include "ptzcov/daemon/camera_link.hpp"
#include "ptzcov/daemon/config.hpp"

namespace ptzcov::daemon {

struct CameraReport {
  std::string id;
  bool online = false;
  std::string last_error;
  std::optional<drivers::NativePose> native;  // measured
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double half_angle = 0.0;
  std::optional<drivers::NativePose> target_native;
  Eigen::Vector3d target_direction = Eigen::Vector3d::Zero();
  double target_half_angle = 0.0;
  double cell_mass = 0.0;
};

struct IterationReport {
  std::int64_t iteration = 0;
  double H = 0.0;          // at the measured pose
  bool converged = false;  // every target within tolerance of its camera's pose: nothing moved
  std::vector<CameraReport> cameras;
};

class ControlLoop {
 public:
  ControlLoop(DaemonConfig config, const CameraFactory& factory,
              coverage::EngineOptions engine = {});

  // One iteration. All camera I/O runs concurrently, each call under its deadline, so one slow
  // or dead camera costs at most its timeouts and never stalls the others. Offline cameras
  // leave the diagram (their cell goes to their neighbours) until they answer again.
  IterationReport step();

  void set_density(coverage::Density density);
  const DaemonConfig& config() const noexcept { return config_; }
  const coverage::Site& site() const noexcept { return site_; }

 private:
  DaemonConfig config_;
  coverage::Site site_;
  coverage::Engine engine_;
  std::vector<CameraLink> links_;
  std::int64_t iteration_ = 0;
};

}  // namespace ptzcov::daemon
