// StateStore: named JSON documents in ptzcovd's state directory, each written atomically with
// the previous good copy kept, and checked on load so that a torn or corrupt file is detected.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptzcov::daemon {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// On disk, <dir>/<name>.json is a header line "ptzcov-state 1 <bytes> <fnv1a64 hex>" followed by
// the JSON text; <name>.json.prev is the copy it replaced. A save is: write and fsync a
// temporary file, hard-link the current file to .prev, rename the temporary over the current
// one, fsync the directory. At every instant the current name holds a complete document, so a
// crash (kill -9, power loss after fsync) never loses an acknowledged save.
class StateStore {
 public:
  // Creates `dir` (mode 0700) when missing and takes its lock (an exclusive flock on dir/lock,
  // held until the store is destroyed), so that a second process on the same directory cannot
  // overwrite what this one acknowledged. Throws StoreError when it cannot, naming the holder's
  // pid when another process has the lock.
  explicit StateStore(std::filesystem::path dir);
  ~StateStore();
  StateStore(StateStore&& other) noexcept;
  StateStore& operator=(StateStore&&) = delete;
  StateStore(const StateStore&) = delete;
  StateStore& operator=(const StateStore&) = delete;

  const std::filesystem::path& dir() const noexcept { return dir_; }

  // Returns once the document is durable. Throws StoreError (naming the file and the reason)
  // and leaves the previous state untouched on any failure. `name` is [a-z0-9_-]+.
  void save(std::string_view name, const nlohmann::json& doc) const;

  // Deletes the document and its previous copy; returns whether there was any. Throws
  // StoreError when a file stays.
  bool remove(std::string_view name) const;

  struct Loaded {
    std::optional<nlohmann::json> doc;             // empty: no document (first start) or none valid
    std::filesystem::path file;                    // the one `doc` was read from
    bool from_backup = false;                      // the current file was bad; .prev was used
    std::string problem;                           // what was wrong with each bad file, naming it
    std::vector<std::filesystem::path> bad_files;  // present but unreadable or corrupt
  };
  // Never throws for a missing, truncated or corrupt file: that is reported in the result.
  Loaded load(std::string_view name) const;

  // Renames a file of the directory out of every document's way, to <file>.unusable-<UTC time>
  // (kept as evidence of what went wrong); returns the new path. Throws StoreError.
  std::filesystem::path set_aside(const std::filesystem::path& file) const;

 private:
  std::filesystem::path path_of(std::string_view name) const;
  std::filesystem::path dir_;
  int lock_fd_ = -1;
};

// The on-disk form of a document, and its check; exposed for tests.
std::string encode_state(const nlohmann::json& doc);
// The document, or std::nullopt with `problem` set.
std::optional<nlohmann::json> decode_state(const std::string& bytes, std::string& problem);

}  // namespace ptzcov::daemon
