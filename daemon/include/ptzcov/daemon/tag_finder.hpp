// TagFinder: ptzcovd's detection workers and its tag book. Snapshots taken at rest go in; tags in
// the site frame, and the density components they add, come out. Detection runs on threads of
// its own, so neither the control loop's camera I/O nor the API ever waits for it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ptzcov/coverage/density.hpp"
#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/daemon/tags_config.hpp"
#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/image.hpp"
#include "ptzcov/vision/tag_book.hpp"

namespace ptzcov::daemon {

// One snapshot of one camera, with the pose it was taken at (measured, at rest).
struct Look {
  std::string camera;
  drivers::Calibration calibration;
  drivers::NativePose pose;
  std::vector<std::uint8_t> jpeg;
  std::int64_t time_ms = 0;  // Unix ms
  // The site's boxes when the look was taken: a tag one hides from the camera is no miss.
  std::vector<coverage::Obstacle> obstacles;
};

// What a camera's latest look gave: the detections kept for the annotated snapshot, or why the
// snapshot could not be used.
struct LookOutcome {
  std::int64_t time_ms = 0;
  std::string error;  // empty when the image was decoded
  int width = 0, height = 0;
  std::vector<vision::Detection> detections;  // those that passed the quality gates
  std::shared_ptr<const std::vector<std::uint8_t>> jpeg;
};

// What the finder has done since it was made, for /metrics.
struct FinderCounts {
  std::int64_t looks = 0;       // processed
  std::int64_t dropped = 0;     // refused by a full queue
  std::int64_t unusable = 0;    // snapshots that did not decode
  double detect_seconds = 0.0;  // decoding, detection and localisation, summed over the workers
};

class TagFinder {
 public:
  static constexpr std::size_t kMaxWaiting = 32;

  explicit TagFinder(const TagsConfig& config);
  ~TagFinder();  // finishes the look in hand, drops the waiting ones
  TagFinder(const TagFinder&) = delete;
  TagFinder& operator=(const TagFinder&) = delete;

  // Queues a look; false when kMaxWaiting looks wait already (it is then dropped and counted).
  bool submit(Look look);
  // Returns once no look waits and none is in hand (so every look submitted before is in the
  // book).
  void drain();

  std::vector<vision::TrackedTag> tags() const;
  // Counts the book's changes (a tag found, moved, forgotten): what to rebuild the density on.
  std::uint64_t revision() const;
  // The paper's (33) components: weight * exp(-|x - a|^2 / (2 sigma^2)) at every tag a, in the
  // site's first `dimensions` coordinates (2 or 3).
  std::vector<coverage::Gaussian> components(int dimensions) const;
  std::map<std::string, LookOutcome> outcomes() const;  // by camera
  std::int64_t dropped() const;
  FinderCounts counts() const;
  void forget(std::int64_t now_ms);  // the book's expiry; bumps revision() when a tag goes
  void clear();

 private:
  void work();
  void process(vision::Detector& detector, Look look);

  TagsConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Look> queue_;
  int busy_ = 0;  // looks in a worker's hand
  bool stopping_ = false;
  FinderCounts counts_;
  vision::TagBook book_;
  std::uint64_t revision_ = 0;
  std::map<std::string, LookOutcome> outcomes_;
  std::vector<std::thread> workers_;
};

}  // namespace ptzcov::daemon
