// TagSet: the room's AprilTags as one set shared by every camera a camsim process serves, which
// admin calls change at run time (GET /camsim/tags, PUT and DELETE /camsim/tags/{id}).
//
// Changes swap in a new immutable list under the mutex, so a renderer holding a snapshot() draws
// one consistent set, however long it takes, while other threads move tags.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/camsim/scene.hpp"

namespace ptzcov::camsim {

class TagSet {
 public:
  explicit TagSet(std::vector<Tag> tags);

  std::shared_ptr<const std::vector<Tag>> snapshot() const;
  // Puts `tag` in place of every tag with its id (at the first one's place; scene files may
  // repeat an id) or appends it; true when it replaced one.
  bool put(const Tag& tag);
  // Removes every tag with that id; false when there was none.
  bool erase(int id);

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const std::vector<Tag>> tags_;
};

// A scene file's tag entry, the rotation as {"matrix": rows} so that parse_tag reads it back
// exactly.
nlohmann::json to_json(const Tag& tag);

}  // namespace ptzcov::camsim
