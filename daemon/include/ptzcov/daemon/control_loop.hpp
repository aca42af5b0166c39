// ControlLoop: the discrete-time law (24) closed on the cameras' measured state: read every
// camera, compute the targets on the site model, move, settle, report.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/site.hpp"
#include "ptzcov/daemon/camera_link.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/daemon/tag_finder.hpp"
#include "ptzcov/daemon/tags_config.hpp"

namespace ptzcov::daemon {

struct CameraReport {
  std::string id;
  bool online = false;
  // This report is the first to show the camera online, or offline for the reason in last_error
  // (CameraLink::take_transition): what the log and the stream's "camera" messages announce.
  bool status_changed = false;
  std::string last_error;
  std::optional<drivers::NativePose> native;  // measured
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double half_angle = 0.0;
  std::optional<drivers::NativePose> target_native;
  Eigen::Vector3d target_direction = Eigen::Vector3d::Zero();
  double target_half_angle = 0.0;
  double cell_mass = 0.0;
  std::int64_t io_errors = 0;  // the camera's failed calls so far
  // The settle rule's state (camera_link.hpp): MoveStatus proved stuck (rest judged by position
  // alone), or still moving at the last settle deadline (its moves are not waited for).
  bool move_status_stuck = false;
  bool unsettled = false;
  // Where its calibration asks for more than the camera advertises (targets are kept inside).
  std::vector<std::string> range_mismatches;
};

struct IterationReport {
  std::int64_t iteration = 0;  // 1 for the first
  double H = 0.0;              // at the measured pose
  bool converged = false;      // every target within tolerance of its camera's pose: nothing moved
  std::vector<CameraReport> cameras;  // in configuration order, online or not
  // The online cameras at their measured poses, as the core saw them (for the raster).
  std::vector<coverage::Camera> model_cameras;
  std::vector<std::string> model_camera_ids;
  double compute_seconds = 0.0;  // in the coverage core
  double seconds = 0.0;          // the whole iteration, I/O and settling included
};

// A camera's snapshot that gave the finder nothing, and why.
struct LookProblem {
  std::string camera;
  std::string reason;
  bool snapshot = false;  // the snapshot itself failed or was unusable (else: the plan, the queue)
};

// What a round of snapshots for tag detection did.
struct LookReport {
  int submitted = 0;                  // looks queued on the finder
  std::vector<LookProblem> problems;  // in camera order
};

// A scan's progress, read from any thread while it runs.
struct ScanProgress {
  std::atomic<int> planned{0};  // views planned so far (each camera adds its plan when made)
  std::atomic<int> done{0};     // views visited
};

class ControlLoop {
 public:
  ControlLoop(DaemonConfig config, const CameraFactory& factory,
              coverage::EngineOptions engine = {});

  // One iteration. All camera I/O runs concurrently, each call under its deadline, so one slow
  // or dead camera costs at most its timeouts and never stalls the others. Offline cameras
  // leave the diagram (their cell goes to their neighbours) until they answer again.
  IterationReport step();

  // Re-check: every online camera takes a snapshot at rest at its current pose, queued on
  // `finder`. Returns without waiting for the detections.
  LookReport look(TagFinder& finder, std::int64_t now_ms);
  // Scan: every camera, concurrently, is read (connected if need be: a scan may come first),
  // visits the views vision::plan_scan gives for it over the site's floor (the image size is its
  // first snapshot's), queuing a snapshot at rest at each, until all are visited or `cancel` is
  // set, and goes back to the pose it was read at. `clock_ms` stamps the looks (Unix ms) and
  // `on_view` is told of each view visited; both are called from every camera's thread at once.
  LookReport scan(TagFinder& finder, const TagsConfig& tags, ScanProgress& progress,
                  const std::atomic<bool>& cancel, const std::function<std::int64_t()>& clock_ms,
                  const std::function<void()>& on_view = {});

  void set_density(coverage::Density density);
  // A new configuration: cameras reached the same way keep their connection and state, the
  // others are connected anew; the iteration count goes on.
  void reconfigure(DaemonConfig config, const CameraFactory& factory);
  // Ends a settle wait early (shutdown); camera calls already under way finish within their
  // I/O deadline. The flag stays set.
  void cancel() noexcept { cancel_.store(true); }

  const DaemonConfig& config() const noexcept { return config_; }
  const coverage::Site& site() const noexcept { return *site_; }
  std::shared_ptr<const coverage::Site> shared_site() const noexcept { return site_; }

 private:
  DaemonConfig config_;
  std::shared_ptr<const coverage::Site> site_;
  coverage::Engine engine_;
  std::vector<CameraLink> links_;
  std::int64_t iteration_ = 0;
  std::atomic<bool> cancel_{false};
};

}  // namespace ptzcov::daemon
