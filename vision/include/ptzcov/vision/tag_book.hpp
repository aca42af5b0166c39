// TagBook: the tags the cameras have found, kept while the network runs: each tag's position
// fused from the cameras' latest sightings, moved when it is seen elsewhere, and forgotten only
// when cameras that should have seen it have looked and not seen it for a while.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/vision/fusion.hpp"
#include "ptzcov/vision/localise.hpp"
#include "ptzcov/vision/view.hpp"

namespace ptzcov::vision {

struct TagBookOptions {
  // A tag not seen by any look that should have seen it for this long is forgotten.
  double forget_after_s = 30.0;
  // A look "should see" a tag that would span this many pixels whole in its image.
  double min_tag_pixels = 20.0;
  FusionOptions fusion;
};

struct TrackedTag {
  std::string family;
  int id = 0;
  double size_m = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double uncertainty_m = 0.0;
  std::vector<std::string> seen_by;  // cameras whose latest sighting is in the fused position
  std::int64_t last_seen_ms = 0;
  std::int64_t missed_since_ms = -1;  // first look that should have seen it since, or -1
};

// Pure and single-threaded: the daemon feeds it its cameras' looks in time order.
class TagBook {
 public:
  explicit TagBook(TagBookOptions options = {});

  // One camera's snapshot at `time_ms`: the view it was taken in and the sightings in it (already
  // gated for quality). Each sighting replaces that camera's previous sighting of the tag. A tag
  // is fused from the latest sighting of every camera that agrees with the newest one, so a tag
  // seen at a new place moves there at once (cameras still holding the old place fall out of
  // seen_by until they look again). Every known tag this view should see but did not is missed.
  // Returns whether the book changed (a tag found, moved, or forgotten).
  bool observe(const std::string& camera, std::int64_t time_ms, const View& view,
               const std::vector<Sighting>& sightings);

  // Forgets the tags missed for forget_after_s by `now_ms`; returns whether any was.
  bool expire(std::int64_t now_ms);

  // Sorted by (family, id).
  std::vector<TrackedTag> tags() const;
  void clear() { tags_.clear(); }

 private:
  struct Camera {
    Sighting sighting;
    std::int64_t time_ms = 0;
  };
  struct Entry {
    TrackedTag tag;
    std::map<std::string, Camera> latest;  // by camera id
  };
  using Key = std::pair<std::string, int>;
  void refuse(Entry& entry) const;

  TagBookOptions options_;
  std::map<Key, Entry> tags_;
};

}  // namespace ptzcov::vision
