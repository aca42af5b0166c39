// A small pool: each worker owns its detector (the library's is not reentrant); the book is
// shared under one mutex, held only to queue, to record an outcome or to read.
#include "ptzcov/daemon/tag_finder.hpp"

#include <algorithm>
#include <chrono>

#include "ptzcov/vision/localise.hpp"

namespace ptzcov::daemon {

namespace {

vision::TagBookOptions book_options(const TagsConfig& c) {
  vision::TagBookOptions o;
  o.forget_after_s = c.forget_after_s;
  o.min_tag_pixels = c.min_tag_pixels;
  return o;
}

}  // namespace

TagFinder::TagFinder(const TagsConfig& config) : config_(config), book_(book_options(config)) {
  for (int i = 0; i < std::max(1, config_.workers); ++i) {
    workers_.emplace_back([this] { work(); });
  }
}

TagFinder::~TagFinder() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

bool TagFinder::submit(Look look) {
  {
    std::lock_guard lock(mutex_);
    if (queue_.size() >= kMaxWaiting) {
      ++counts_.dropped;
      return false;
    }
    queue_.push_back(std::move(look));
  }
  wake_.notify_one();
  return true;
}

void TagFinder::drain() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return stopping_ || (queue_.empty() && busy_ == 0); });
}

void TagFinder::work() {
  vision::Detector detector(config_.detector);
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    Look look = std::move(queue_.front());
    queue_.pop_front();
    ++busy_;
    lock.unlock();
    process(detector, std::move(look));
    lock.lock();
    --busy_;
    if (queue_.empty() && busy_ == 0) idle_.notify_all();
  }
}

void TagFinder::process(vision::Detector& detector, Look look) {
  const auto started = std::chrono::steady_clock::now();
  LookOutcome outcome;
  outcome.time_ms = look.time_ms;
  const vision::DecodedImage image = vision::decode_gray(look.jpeg);
  std::vector<vision::Sighting> sightings;
  if (!image.ok()) {
    outcome.error = "snapshot: " + image.error;
  } else {
    outcome.width = image.gray.cols;
    outcome.height = image.gray.rows;
    for (const auto& d : detector.detect(image.gray)) {
      if (d.hamming > config_.max_hamming || d.decision_margin < config_.min_decision_margin)
        continue;
      const double size = config_.size_of(d.family, d.id);
      if (!(size > 0.0)) continue;
      sightings.push_back(
          vision::locate(d, size, look.calibration, look.pose, outcome.width, outcome.height));
      outcome.detections.push_back(d);
    }
  }
  outcome.jpeg = std::make_shared<const std::vector<std::uint8_t>>(std::move(look.jpeg));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::lock_guard lock(mutex_);
  ++counts_.looks;
  counts_.detect_seconds += seconds;
  if (!image.ok()) ++counts_.unusable;
  if (image.ok()) {
    const vision::View view{look.calibration, look.pose, outcome.width, outcome.height,
                            std::move(look.obstacles)};
    if (book_.observe(look.camera, look.time_ms, view, sightings)) ++revision_;
  }
  outcomes_[look.camera] = std::move(outcome);
}

std::vector<vision::TrackedTag> TagFinder::tags() const {
  std::lock_guard lock(mutex_);
  return book_.tags();
}

std::uint64_t TagFinder::revision() const {
  std::lock_guard lock(mutex_);
  return revision_;
}

std::vector<coverage::Gaussian> TagFinder::components(int dimensions) const {
  std::vector<coverage::Gaussian> out;
  for (const auto& t : tags()) {
    coverage::Gaussian g;
    g.mean = t.position.head(dimensions);
    g.sigma = config_.sigma;
    g.weight = config_.weight;
    out.push_back(std::move(g));
  }
  return out;
}

std::map<std::string, LookOutcome> TagFinder::outcomes() const {
  std::lock_guard lock(mutex_);
  return outcomes_;
}

std::int64_t TagFinder::dropped() const {
  std::lock_guard lock(mutex_);
  return counts_.dropped;
}

void TagFinder::forget(std::int64_t now_ms) {
  std::lock_guard lock(mutex_);
  if (book_.expire(now_ms)) ++revision_;
}

void TagFinder::clear() {
  std::lock_guard lock(mutex_);
  book_.clear();
  ++revision_;
}

FinderCounts TagFinder::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

}  // namespace ptzcov::daemon
