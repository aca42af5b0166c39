#include "ptzcov/daemon/accepted_state.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "ptzcov/daemon/config.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

json without_density(json doc) {
  if (doc.is_object()) doc.erase("density");
  return doc;
}

// A document's revision, when it is a positive integer; else the first.
std::int64_t revision_of(const json& record) {
  const auto it = record.find("revision");
  if (it == record.end() || !it->is_number_integer() || it->get<std::int64_t>() < 1) return 1;
  return it->get<std::int64_t>();
}

bool derives_from(const json& record, const std::string& source) {
  const auto it = record.find("source");
  return it != record.end() && it->is_string() && it->get<std::string>() == source;
}

}  // namespace

std::string fingerprint(const json& doc) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : doc.dump()) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

AcceptedState accepted_from_file(const json& file_doc, std::int64_t max_cells) {
  // The file must be valid on its own: it is what a reload or a stale state falls back to.
  const DaemonConfig file_config = parse_config(file_doc, max_cells);
  const json config_part = without_density(file_doc);
  ConfigBook book(config_part, max_cells);
  return AcceptedState{.config = std::move(book),
                       .density = DensityBook(file_config.density),
                       .config_source = fingerprint(config_part),
                       .density_source = fingerprint(file_doc.at("density"))};
}

AcceptedState restore_accepted(const StateStore& store, const json& file_doc,
                               std::int64_t max_cells, std::int64_t now_ms, RestoreReport& report) {
  AcceptedState a = accepted_from_file(file_doc, max_cells);
  const auto note = [&](LogLevel level, std::string text) {
    report.notes.emplace_back(level, "state: " + std::move(text));
  };
  // A saved document read from the directory: bad files are unrestorable state (unless the
  // previous copy stood in for them), kept aside by the caller.
  const auto read = [&](const char* name) {
    StateStore::Loaded saved = store.load(name);
    if (!saved.problem.empty()) {
      if (saved.doc) {
        note(LogLevel::kError,
             saved.problem + "; restored the previous copy, " + saved.file.filename().string());
      } else {
        note(LogLevel::kError, saved.problem);
        report.unrestorable.push_back(saved.problem);
      }
    }
    report.unusable_files.insert(report.unusable_files.end(), saved.bad_files.begin(),
                                 saved.bad_files.end());
    return saved;
  };

  // One part's record: used when it derives from the same file content and is usable.
  const auto restore = [&](const json* record, const std::filesystem::path& file,
                           const std::string& source, const std::string& what,
                           const std::function<std::string(const json&)>& apply) {
    if (record == nullptr) return false;
    try {
      if (!record->is_object() || !record->contains("source"))
        throw std::invalid_argument("not a saved record (no \"source\")");
      if (!derives_from(*record, source)) {
        note(LogLevel::kWarning, "the config file changed (its " + what +
                                     ") since the API's changes were saved; the file wins");
        return false;
      }
      note(LogLevel::kInfo, what + " restored (" + apply(*record) + ")");
      return true;
    } catch (const std::exception& e) {
      const std::string problem =
          file.string() + ": the saved " + what + " is unusable, using the file's: " + e.what();
      note(LogLevel::kError, problem);
      report.unrestorable.push_back(problem);
      if (std::find(report.unusable_files.begin(), report.unusable_files.end(), file) ==
          report.unusable_files.end())
        report.unusable_files.push_back(file);
      return false;
    }
  };
  const auto member = [](const std::optional<json>& doc, const char* key) -> const json* {
    static const json kMissing;  // a document without the part: unusable, not absent
    if (!doc) return nullptr;
    const auto it = doc->find(key);
    return it == doc->end() ? &kMissing : &*it;
  };

  std::optional<json> config_doc, density_doc;
  std::filesystem::path config_file, density_file;
  StateStore::Loaded saved = read(kAcceptedDocument);
  if (saved.doc || !saved.bad_files.empty()) {
    config_doc = density_doc = std::move(saved.doc);
    config_file = density_file = saved.file;
  } else {
    // Saved by a version that kept the parts apart.
    StateStore::Loaded config = read(kLegacyConfigDocument);
    StateStore::Loaded density = read(kLegacyDensityDocument);
    if (config.doc) config_doc = json{{"config", std::move(*config.doc)}};
    if (density.doc) density_doc = json{{"density", std::move(*density.doc)}};
    config_file = config.file;
    density_file = density.file;
  }
  report.config_restored = restore(member(config_doc, "config"), config_file, a.config_source,
                                   "configuration", [&](const json& d) {
                                     a.config = ConfigBook(d.at("config"), max_cells);
                                     a.config_revision = revision_of(d);
                                     return "revision " + std::to_string(a.config_revision);
                                   });
  report.density_restored = restore(member(density_doc, "density"), density_file, a.density_source,
                                    "density", [&](const json& d) {
                                      a.density = DensityBook::from_json(d.at("density"));
                                      a.density_revision = revision_of(d);
                                      return "revision " + std::to_string(a.density_revision) +
                                             ", " + std::to_string(a.density.gaussians().size()) +
                                             " Gaussians, " +
                                             std::to_string(a.density.events().size()) + " events";
                                    });
  a.density.expire(now_ms);
  return a;
}

json accepted_record(const AcceptedState& s) {
  return {{"config", config_record(s)}, {"density", density_record(s)}};
}

json config_record(const AcceptedState& s) {
  return {{"source", s.config_source},
          {"revision", s.config_revision},
          {"config", s.config.document()}};
}

json density_record(const AcceptedState& s) {
  return {{"source", s.density_source},
          {"revision", s.density_revision},
          {"density", s.density.to_json()}};
}

}  // namespace ptzcov::daemon
