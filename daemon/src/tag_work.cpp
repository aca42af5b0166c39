// The scan's state machine and the tag documents; the finder does the detecting.
#include "tag_work.hpp"

#include "ptzcov/daemon/service_error.hpp"
#include "ptzcov/daemon/state_document.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

const char* to_string(ScanState state) noexcept {
  switch (state) {
    case ScanState::kIdle:
      return "idle";
    case ScanState::kPending:
      return "pending";
    case ScanState::kScanning:
      return "scanning";
    case ScanState::kDone:
      return "done";
    case ScanState::kCancelled:
      return "cancelled";
  }
  return "idle";
}

bool TagWork::configure(const TagsConfig& tags) {
  if (tags == config_) return false;
  config_ = tags;
  // Built outside the lock: the old finder's workers are joined when the last reader lets go.
  std::shared_ptr<TagFinder> next = tags.enabled ? std::make_shared<TagFinder>(tags) : nullptr;
  std::lock_guard lock(mutex_);
  finder_ = std::move(next);
  shown_ = tags;
  look_problems_.clear();
  if (!tags.enabled) {
    state_ = ScanState::kIdle;
    cancel_.store(true);
  } else if (tags.scan_on_start && state_ != ScanState::kScanning) {
    state_ = ScanState::kPending;
    requested_ms_ = unix_ms_now();
  }
  return true;
}

bool TagWork::scan_pending() const {
  std::lock_guard lock(mutex_);
  return state_ == ScanState::kPending && finder_ != nullptr;
}

void TagWork::begin_scan(std::int64_t now_ms) {
  progress_.planned.store(0);
  progress_.done.store(0);
  cancel_.store(false);
  std::lock_guard lock(mutex_);
  state_ = ScanState::kScanning;
  started_ms_ = now_ms;
  finished_ms_ = 0;
  scan_problems_.clear();
}

void TagWork::end_scan(const LookReport& report, std::int64_t now_ms) {
  const auto found = finder() ? finder()->tags().size() : 0u;
  std::lock_guard lock(mutex_);
  // A request that came while scanning (after a cancel) stays pending.
  if (state_ == ScanState::kScanning)
    state_ = cancel_.load() ? ScanState::kCancelled : ScanState::kDone;
  finished_ms_ = now_ms;
  ++scans_;
  tags_found_ = static_cast<int>(found);
  scan_problems_ = report.problems;
  note_snapshot_problems(report);
}

void TagWork::note_look(const LookReport& report) {
  std::lock_guard lock(mutex_);
  note_snapshot_problems(report);
}

void TagWork::note_snapshot_problems(const LookReport& report) {
  look_problems_.clear();
  for (const auto& p : report.problems)
    if (p.snapshot) look_problems_[p.camera] = p.reason;
}

std::vector<coverage::Gaussian> TagWork::components(int dimensions) const {
  const auto f = finder();
  return f ? f->components(dimensions) : std::vector<coverage::Gaussian>{};
}

std::shared_ptr<TagFinder> TagWork::finder() const {
  std::lock_guard lock(mutex_);
  return finder_;
}

json TagWork::request_scan() {
  {
    std::lock_guard lock(mutex_);
    if (!finder_) {
      throw conflict("tags", "no tags are configured: add a \"tags\" section to the configuration");
    }
    if (state_ != ScanState::kScanning || cancel_.load()) {
      state_ = ScanState::kPending;
      requested_ms_ = unix_ms_now();
    }
  }
  return scan_document();
}

json TagWork::cancel_scan() {
  {
    std::lock_guard lock(mutex_);
    if (state_ == ScanState::kPending) state_ = ScanState::kCancelled;
    if (state_ == ScanState::kScanning) cancel_.store(true);
  }
  return scan_document();
}

json TagWork::scan_document() const {
  std::lock_guard lock(mutex_);
  json problems = json::array();
  for (const auto& p : scan_problems_)
    problems.push_back({{"camera", p.camera}, {"reason", p.reason}});
  const bool running = state_ == ScanState::kScanning;
  return {
      {"state", to_string(state_)},
      {"cancelling", running && cancel_.load()},
      {"views_planned", progress_.planned.load()},
      {"views_done", progress_.done.load()},
      {"tags_found", running && finder_ ? static_cast<int>(finder_->tags().size()) : tags_found_},
      {"requested_ms", requested_ms_},
      {"started_ms", started_ms_},
      {"finished_ms", finished_ms_},
      {"problems", std::move(problems)}};
}

std::int64_t TagWork::scans() const {
  std::lock_guard lock(mutex_);
  return scans_;
}

json TagWork::tags_list() const {
  json list = json::array();
  const auto f = finder();
  if (!f) return list;
  for (const auto& t : f->tags()) {
    list.push_back({{"family", t.family},
                    {"id", t.id},
                    {"size_m", t.size_m},
                    {"position", vec(t.position)},
                    {"uncertainty_m", t.uncertainty_m},
                    {"seen_by", t.seen_by},
                    {"last_seen_ms", t.last_seen_ms}});
  }
  return list;
}

json TagWork::density_components() const {
  json list = json::array();
  const auto f = finder();
  if (!f) return list;
  TagsConfig shown;
  {
    std::lock_guard lock(mutex_);
    shown = shown_;
  }
  for (const auto& t : f->tags()) {
    list.push_back({{"id", t.family + ":" + std::to_string(t.id)},
                    {"source", "tag"},
                    {"mean", vec(t.position)},
                    {"sigma", shown.sigma},
                    {"weight", shown.weight}});
  }
  return list;
}

std::map<std::string, std::string> TagWork::camera_problems() const {
  std::map<std::string, std::string> out;
  const auto f = finder();
  if (f) {
    for (const auto& [camera, outcome] : f->outcomes())
      if (!outcome.error.empty()) out[camera] = outcome.error;
  }
  std::lock_guard lock(mutex_);
  for (const auto& [camera, reason] : look_problems_) out[camera] = reason;
  return out;
}

}  // namespace ptzcov::daemon
