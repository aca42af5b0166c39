// Latest sighting per camera and tag; the newest one anchors the fusion.
#include "ptzcov/vision/tag_book.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace ptzcov::vision {

namespace {

// Moves smaller than this are fusion's jitter, not news: they update the tag without being
// reported as a change (which would rebuild the density at every re-check).
constexpr double kReportedMoveM = 0.05;

}  // namespace

TagBook::TagBook(TagBookOptions options) : options_(options) {
  if (!(options_.forget_after_s > 0.0)) throw std::invalid_argument("forget_after_s: must be > 0");
  if (!(options_.min_tag_pixels > 0.0)) throw std::invalid_argument("min_tag_pixels: must be > 0");
}

void TagBook::refuse(Entry& e) const {
  if (e.latest.empty()) return;
  const auto newest =
      std::max_element(e.latest.begin(), e.latest.end(), [](const auto& a, const auto& b) {
        return a.second.time_ms != b.second.time_ms
                   ? a.second.time_ms < b.second.time_ms
                   : a.second.sighting.sigma_m > b.second.sighting.sigma_m;
      });
  const Sighting anchor = newest->second.sighting;
  // Sightings that disagree with the newest are of where the tag was: drop them.
  for (auto it = e.latest.begin(); it != e.latest.end();) {
    const Sighting& s = it->second.sighting;
    const double gate =
        std::max(options_.fusion.outlier_floor_m,
                 options_.fusion.outlier_sigmas * std::max(s.sigma_m, anchor.sigma_m));
    it = (s.position - anchor.position).norm() > gate ? e.latest.erase(it) : std::next(it);
  }
  std::vector<Observation> obs;
  std::vector<std::string> cameras;
  for (const auto& [camera, c] : e.latest) {
    obs.push_back({c.sighting.position, c.sighting.sigma_m});
    cameras.push_back(camera);
  }
  const Fused f = fuse(obs, options_.fusion);
  e.tag.position = f.position;
  e.tag.uncertainty_m = f.uncertainty_m;
  e.tag.seen_by.clear();
  for (std::size_t i : f.inliers) e.tag.seen_by.push_back(cameras[i]);
}

bool TagBook::observe(const std::string& camera, std::int64_t time_ms, const View& view,
                      const std::vector<Sighting>& sightings) {
  bool changed = false;
  std::set<Key> seen;
  for (const Sighting& s : sightings) {
    const Key key{s.family, s.id};
    if (!seen.insert(key).second) continue;  // a tag twice in one image: keep the first
    auto [it, found] = tags_.try_emplace(key);
    Entry& e = it->second;
    // Looks can arrive out of order from several detection workers: an older one is news of
    // nothing for its camera.
    if (const auto c = e.latest.find(camera); c != e.latest.end() && c->second.time_ms > time_ms) {
      continue;
    }
    const Eigen::Vector3d before = e.tag.position;
    e.tag.family = s.family;
    e.tag.id = s.id;
    e.tag.size_m = s.size_m;
    e.latest[camera] = {s, time_ms};
    refuse(e);
    e.tag.last_seen_ms = std::max(e.tag.last_seen_ms, time_ms);
    e.tag.missed_since_ms = -1;
    if (found || (e.tag.position - before).norm() > kReportedMoveM) changed = true;
  }
  for (auto& [key, e] : tags_) {
    if (seen.count(key) != 0) continue;
    if (!view.should_see(e.tag.position, e.tag.size_m, options_.min_tag_pixels)) continue;
    if (e.tag.missed_since_ms < 0) e.tag.missed_since_ms = time_ms;
    // This camera's own sighting is stale now; the others' still place the tag.
    if (e.latest.erase(camera) != 0 && !e.latest.empty()) {
      const Eigen::Vector3d before = e.tag.position;
      refuse(e);
      if ((e.tag.position - before).norm() > kReportedMoveM) changed = true;
    }
    e.tag.seen_by.erase(std::remove(e.tag.seen_by.begin(), e.tag.seen_by.end(), camera),
                        e.tag.seen_by.end());
  }
  return expire(time_ms) || changed;
}

bool TagBook::expire(std::int64_t now_ms) {
  const auto limit = static_cast<std::int64_t>(options_.forget_after_s * 1000.0);
  return std::erase_if(tags_, [&](const auto& kv) {
           const auto missed = kv.second.tag.missed_since_ms;
           return missed >= 0 && now_ms - missed >= limit;
         }) != 0;
}

std::vector<TrackedTag> TagBook::tags() const {
  std::vector<TrackedTag> out;
  out.reserve(tags_.size());
  for (const auto& [key, e] : tags_) out.push_back(e.tag);
  return out;
}

}  // namespace ptzcov::vision
