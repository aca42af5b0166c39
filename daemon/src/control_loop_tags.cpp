// The loop's tag work: snapshots at rest for the finder, at the current poses or along a scan.
#include <algorithm>
#include <mutex>

#include "concurrently.hpp"
#include "ptzcov/daemon/control_loop.hpp"
#include "ptzcov/vision/image.hpp"
#include "ptzcov/vision/scan_plan.hpp"

namespace ptzcov::daemon {
namespace {

constexpr int kFirstSnapshotAttempts = 3;

// Problems are collected per camera and joined in camera order, whatever order threads finish.
class Problems {
 public:
  explicit Problems(std::size_t n) : by_camera_(n) {}
  void add(std::size_t i, const std::string& id, const std::string& why, bool snapshot = false) {
    std::lock_guard lock(mutex_);
    by_camera_[i].push_back({id, why, snapshot});
  }
  std::vector<LookProblem> joined() const {
    std::vector<LookProblem> out;
    for (const auto& list : by_camera_) out.insert(out.end(), list.begin(), list.end());
    return out;
  }

 private:
  std::mutex mutex_;
  std::vector<std::vector<LookProblem>> by_camera_;
};

std::string snapshot_problem(const drivers::RestSnapshot& r) {
  if (!r.status.ok())
    return std::string(drivers::to_string(r.status.code)) + ": " + r.status.message;
  return r.not_at_rest;
}

}  // namespace

LookReport ControlLoop::look(TagFinder& finder, std::int64_t now_ms) {
  Problems problems(links_.size());
  std::atomic<int> submitted{0};
  for_each_concurrently(links_.size(), [&](std::size_t i) {
    CameraLink& link = links_[i];
    if (!link.online()) return;
    drivers::RestSnapshot r = link.snapshot_at_rest(config_.loop);
    if (!r.status.ok() || !r.at_rest) {
      problems.add(i, link.config().id, snapshot_problem(r), true);
      return;
    }
    if (finder.submit({link.config().id, link.calibration(), r.pose, std::move(r.jpeg), now_ms,
                       site_->obstacles()})) {
      ++submitted;
    } else {
      problems.add(i, link.config().id, "detection queue full: snapshot dropped");
    }
  });
  return {submitted.load(), problems.joined()};
}

LookReport ControlLoop::scan(TagFinder& finder, const TagsConfig& tags, ScanProgress& progress,
                             const std::atomic<bool>& cancel,
                             const std::function<std::int64_t()>& clock_ms,
                             const std::function<void()>& on_view) {
  Problems problems(links_.size());
  std::atomic<int> submitted{0};
  Eigen::Vector3d site_min = Eigen::Vector3d::Zero(), site_max = Eigen::Vector3d::Zero();
  site_min.head(std::min(3, config_.grid.dim())) =
      config_.grid.min().head(std::min(3, config_.grid.dim()));
  site_max.head(std::min(3, config_.grid.dim())) =
      config_.grid.max().head(std::min(3, config_.grid.dim()));
  for_each_concurrently(links_.size(), [&](std::size_t i) {
    CameraLink& link = links_[i];
    const std::string& id = link.config().id;
    // Connected and read first, so that a scan can run before the first iteration, and the
    // camera goes back where it was so that the law resumes as if the scan had not been.
    link.refresh(config_.loop, drivers::Clock::now());
    if (!link.online()) return;
    const bool has_home = link.reading().has_value();
    const drivers::NativePose home = has_home ? link.reading()->pose : drivers::NativePose{};
    const auto go_home = [&] {
      if (has_home && link.online())
        (void)link.move_and_settle({home.pan, home.tilt, home.zoom}, config_.loop, cancel_);
    };
    // Runs on this camera's thread: clock_ms is called from all of them at once.
    const auto queue = [&](drivers::RestSnapshot& r) {
      if (!r.status.ok() || !r.at_rest) {
        problems.add(i, id, snapshot_problem(r), true);
        return;
      }
      if (finder.submit({id, link.calibration(), r.pose, std::move(r.jpeg), clock_ms(),
                         site_->obstacles()})) {
        ++submitted;
      } else {
        problems.add(i, id, "detection queue full: snapshot dropped");
      }
    };
    // The first snapshot, where the camera is, tells the image size the plan needs; one that
    // fails (a slow render, a camera still turning) is retried before the camera is given up.
    drivers::RestSnapshot first;
    for (int attempt = 0; attempt < kFirstSnapshotAttempts && !cancel.load(); ++attempt) {
      first = link.snapshot_at_rest(config_.loop);
      if (first.status.ok() && first.at_rest) break;
    }
    if (cancel.load()) return;  // nothing moved yet
    vision::ImageInfo info;
    std::string error;
    if (first.status.ok() && !vision::read_image_info(first.jpeg, info, error)) {
      problems.add(i, id, "snapshot: " + error, true);
      return;
    }
    queue(first);
    if (info.width <= 0 || info.height <= 0) return;
    vision::ScanPlan plan;
    try {
      vision::ScanOptions options;
      options.tag_size_m = tags.smallest_size();
      options.min_tag_pixels = tags.min_tag_pixels;
      options.overlap = tags.scan_overlap;
      plan = vision::plan_scan(link.calibration(), site_min, site_max, info.width, info.height,
                               options);
    } catch (const std::invalid_argument& e) {
      problems.add(i, id, std::string("scan plan: ") + e.what());
      return;
    }
    if (!plan.note.empty()) problems.add(i, id, "scan plan: " + plan.note);
    progress.planned += static_cast<int>(plan.views.size());
    for (const auto& view : plan.views) {
      if (cancel.load()) break;
      if (!link.move_and_settle({view.pose.pan, view.pose.tilt, view.pose.zoom}, config_.loop,
                                cancel)) {
        problems.add(i, id, link.last_error());
        return;  // offline: its remaining views are not visited
      }
      if (cancel.load()) break;
      drivers::RestSnapshot r = link.snapshot_at_rest(config_.loop);
      queue(r);
      ++progress.done;
      if (on_view) on_view();
    }
    go_home();
  });
  return {submitted.load(), problems.joined()};
}

}  // namespace ptzcov::daemon
