// AcceptedState: what ptzcovd runs on: the configuration file's content, or the API's accepted
// changes to it, and how those are persisted in and restored from the state directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/config_book.hpp"
#include "ptzcov/daemon/density_book.hpp"
#include "ptzcov/daemon/log.hpp"
#include "ptzcov/daemon/state_store.hpp"

namespace ptzcov::daemon {

struct AcceptedState {
  ConfigBook config;
  DensityBook density;
  // Fingerprints of the file's configuration part and of its density that the state derives
  // from: accepted changes made against another file content do not outlive that file.
  std::string config_source;
  std::string density_source;
  std::int64_t config_revision = 1;
  std::int64_t density_revision = 1;
};

// The document in the state directory: both parts in one, so that one accepted change (a
// PUT /config with a density, say) is one atomic save, never half on disk.
inline constexpr const char* kAcceptedDocument = "accepted";
// Where versions before it kept the two parts apart: read when there is no "accepted" document,
// removed once it is saved.
inline constexpr const char* kLegacyConfigDocument = "config";
inline constexpr const char* kLegacyDensityDocument = "density";

// The file's own state (revision 1; its Gaussians as g1, g2, ...). Throws ConfigError.
AcceptedState accepted_from_file(const nlohmann::json& file_doc, std::int64_t max_cells);

// What a restore found, for the log: each line with its level.
struct RestoreReport {
  std::vector<std::pair<LogLevel, std::string>> notes;
  bool config_restored = false;
  bool density_restored = false;
  // Saved state that exists but could not be used (corrupt, or content this version refuses),
  // each reason naming the file; empty when everything found was restored or deliberately
  // superseded by an edited config file.
  std::vector<std::string> unrestorable;
  // The files behind `unrestorable`, to be kept aside as evidence (StateStore::set_aside).
  std::vector<std::filesystem::path> unusable_files;
};

// The file's state, with the state directory's accepted changes in place of its parts when they
// were made against the same file content (when the file changed since, the file wins). A
// missing, corrupt or unusable saved document leaves the file's part (said in the report).
// Events that ended by `now_ms` are dropped. Throws ConfigError when the file itself is bad.
AcceptedState restore_accepted(const StateStore& store, const nlohmann::json& file_doc,
                               std::int64_t max_cells, std::int64_t now_ms, RestoreReport& report);

// The persisted document: {"config": {"source", "revision", "config"},
//                          "density": {"source", "revision", "density"}}.
nlohmann::json accepted_record(const AcceptedState& state);
nlohmann::json config_record(const AcceptedState& state);
nlohmann::json density_record(const AcceptedState& state);

// A stable fingerprint of a document's content (FNV-1a 64 of its serialization, hex).
std::string fingerprint(const nlohmann::json& doc);

}  // namespace ptzcov::daemon
