// The shared tag set: copy, change and swap under one mutex; readers keep the list they took.
#include "ptzcov/camsim/tag_set.hpp"

#include <algorithm>

namespace ptzcov::camsim {

TagSet::TagSet(std::vector<Tag> tags)
    : tags_(std::make_shared<const std::vector<Tag>>(std::move(tags))) {}

std::shared_ptr<const std::vector<Tag>> TagSet::snapshot() const {
  std::lock_guard lock(mutex_);
  return tags_;
}

bool TagSet::put(const Tag& tag) {
  std::lock_guard lock(mutex_);
  auto next = std::make_shared<std::vector<Tag>>();
  bool replaced = false;
  for (const Tag& t : *tags_) {
    if (t.id != tag.id) {
      next->push_back(t);
    } else if (!replaced) {
      next->push_back(tag);
      replaced = true;
    }
  }
  if (!replaced) next->push_back(tag);
  tags_ = std::move(next);
  return replaced;
}

bool TagSet::erase(int id) {
  std::lock_guard lock(mutex_);
  auto next = std::make_shared<std::vector<Tag>>(*tags_);
  if (std::erase_if(*next, [id](const Tag& t) { return t.id == id; }) == 0) return false;
  tags_ = std::move(next);
  return true;
}

nlohmann::json to_json(const Tag& tag) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    rows.push_back({tag.rotation(r, 0), tag.rotation(r, 1), tag.rotation(r, 2)});
  const auto& p = tag.position;
  return {{"family", tag.family},
          {"id", tag.id},
          {"size_m", tag.size},
          {"position", {p.x(), p.y(), p.z()}},
          {"rotation", {{"matrix", rows}}}};
}

}  // namespace ptzcov::camsim
