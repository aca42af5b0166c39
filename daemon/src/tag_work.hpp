// TagWork: the service's tag side: the finder for the configured "tags" section, the scan's
// request, progress and outcome, the cameras' snapshot problems, and the documents the API and
// the stream show of them. The loop thread drives it; requests and reads come from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/density.hpp"
#include "ptzcov/daemon/control_loop.hpp"
#include "ptzcov/daemon/tag_finder.hpp"
#include "ptzcov/daemon/tags_config.hpp"

namespace ptzcov::daemon {

// idle: none asked for yet; pending: asked for, waiting for the loop (paused, or finishing an
// iteration); scanning; done / cancelled: the last scan's outcome.
enum class ScanState { kIdle, kPending, kScanning, kDone, kCancelled };
const char* to_string(ScanState state) noexcept;

class TagWork {
 public:
  TagWork() = default;
  TagWork(const TagWork&) = delete;
  TagWork& operator=(const TagWork&) = delete;

  // ---- the loop thread ----
  // A changed section replaces the finder (a new, empty book: what was found under other
  // options is not kept) and requests a scan when the section says scan on start; no section
  // removes it. Returns whether anything changed.
  bool configure(const TagsConfig& tags);
  const TagsConfig& config() const noexcept { return config_; }
  bool scan_pending() const;
  // pending -> scanning, with the progress counters and the cancel flag reset.
  void begin_scan(std::int64_t now_ms);
  // scanning -> done, or cancelled when the flag was set; keeps the report's problems.
  void end_scan(const LookReport& report, std::int64_t now_ms);
  ScanProgress& progress() noexcept { return progress_; }
  const std::atomic<bool>& cancel_flag() const noexcept { return cancel_; }
  // A re-check's problems replace the cameras' earlier ones (a camera that gave a look now is
  // cleared).
  void note_look(const LookReport& report);
  // The paper's (33) components of the tags found (empty without a finder).
  std::vector<coverage::Gaussian> components(int dimensions) const;

  // ---- any thread ----
  std::shared_ptr<TagFinder> finder() const;  // null while no section is configured
  // POST /scan: pending (or still scanning); throws ServiceError kConflict without a section.
  nlohmann::json request_scan();
  // DELETE /scan: a pending request is dropped, a running scan is told to stop (its cameras
  // finish the view in hand).
  nlohmann::json cancel_scan();
  // {"state", "views_planned", "views_done", "tags_found", "requested_ms", "started_ms",
  //  "finished_ms", "problems": [{"camera", "reason"}]}
  nlohmann::json scan_document() const;
  std::int64_t scans() const;        // finished or cancelled since start
  nlohmann::json tags_list() const;  // [{"family", "id", "position", "uncertainty_m", ...}]
  // GET /density's "tags": [{"id": "<family>:<id>", "source": "tag", "mean", "sigma",
  // "weight"}].
  nlohmann::json density_components() const;
  // Why each camera's latest snapshot gave nothing: the loop's problems and the finder's
  // decoding errors. Cameras without a problem are absent.
  std::map<std::string, std::string> camera_problems() const;

 private:
  void note_snapshot_problems(const LookReport& report);  // under mutex_

  TagsConfig config_;  // the loop thread's

  mutable std::mutex mutex_;  // taken alone: everything below it
  std::shared_ptr<TagFinder> finder_;
  TagsConfig shown_;  // config_, for other threads
  ScanState state_ = ScanState::kIdle;
  std::int64_t requested_ms_ = 0, started_ms_ = 0, finished_ms_ = 0;
  int tags_found_ = 0;
  std::int64_t scans_ = 0;
  std::vector<LookProblem> scan_problems_;
  std::map<std::string, std::string> look_problems_;

  ScanProgress progress_;
  std::atomic<bool> cancel_{false};
};

}  // namespace ptzcov::daemon
