#include "ptzcov/daemon/config_book.hpp"

#include "ptzcov/daemon/service_error.hpp"
#include "ptzcov/daemon/state_document.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

constexpr std::size_t npos = static_cast<std::size_t>(-1);

json without_density(json doc) {
  if (doc.is_object()) doc.erase("density");
  return doc;
}

// "password_set" is what GET shows in place of the password: read-only, dropped on input.
json strip_read_only(json camera) {
  if (camera.is_object()) camera.erase("password_set");
  return camera;
}

// A camera given without a password keeps `old`'s when it reaches the same device.
void carry_password(json& camera, const json& old) {
  if (!camera.is_object() || camera.contains("password") || !camera.contains("id")) return;
  if (!old.is_object() || !old.contains("password")) return;
  if (old.value("id", json()) == camera["id"] &&
      old.value("url", json()) == camera.value("url", json())) {
    camera["password"] = old["password"];
  }
}

ServiceError refusal(const ConfigError& e, const std::string& camera_path) {
  std::string message;
  std::string first_field;
  for (const auto& p : e.problems()) {
    std::string f = p.field;
    if (!camera_path.empty() && f.rfind(camera_path, 0) == 0) {
      f = f.substr(camera_path.size());
      if (!f.empty() && f.front() == '.') f.erase(0, 1);
    }
    if (first_field.empty()) first_field = f;
    message += (message.empty() ? "" : "; ") + (f.empty() ? std::string() : f + ": ") + p.reason;
  }
  return invalid(first_field, message);
}

// "environment.obstacles..." as the PUT /obstacles body names it ("obstacles...").
std::string body_path(const std::string& path) {
  static const std::string kPrefix = "environment.";
  std::string out = path;
  for (std::size_t at = out.find(kPrefix + "obstacles"); at != std::string::npos;
       at = out.find(kPrefix + "obstacles", at)) {
    out.erase(at, kPrefix.size());
  }
  return out;
}

}  // namespace

ConfigBook::ConfigBook(const json& doc, std::int64_t max_cells)
    : ConfigBook(validated(without_density(doc), max_cells)) {}

ConfigBook ConfigBook::validated(json doc, std::int64_t max_cells, const std::string& camera_path) {
  if (!doc.is_object()) throw invalid("", "expected a JSON object");
  json with_density = doc;
  with_density["density"] = {{"base", 0.0}, {"gaussians", json::array()}};
  try {
    DaemonConfig config = parse_config(with_density, max_cells);
    return ConfigBook(std::move(doc), std::move(config), max_cells);
  } catch (const ConfigError& e) {
    throw refusal(e, camera_path);
  }
}

std::size_t ConfigBook::index_of(const std::string& id) const {
  const auto& list = config_.cameras;
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i].id == id) return i;
  return npos;
}

json ConfigBook::redacted() const {
  json doc = doc_;
  if (doc.contains("cameras"))
    for (auto& c : doc["cameras"]) c = redact_camera(c);
  return doc;
}

json ConfigBook::redacted_cameras() const {
  json list = json::array();
  for (const auto& c : doc_.value("cameras", json::array())) list.push_back(redact_camera(c));
  return {{"cameras", list}};
}

json ConfigBook::redacted_camera(const std::string& id) const {
  const std::size_t i = index_of(id);
  if (i == npos) throw not_found("no camera with id \"" + id + "\"");
  return redact_camera(doc_["cameras"][i]);
}

void ConfigBook::replace(const json& doc) {
  if (!doc.is_object()) throw invalid("", "expected a JSON object");
  json next = without_density(doc);
  if (const auto it = next.find("cameras"); it != next.end() && it->is_array()) {
    for (auto& c : *it) {
      c = strip_read_only(c);
      if (!c.is_object() || !c.contains("id") || !c["id"].is_string()) continue;
      if (const std::size_t i = index_of(c["id"].get<std::string>()); i != npos)
        carry_password(c, doc_["cameras"][i]);
    }
  }
  *this = validated(std::move(next), max_cells_);
}

json ConfigBook::add_camera(const json& camera) {
  if (!camera.is_object()) throw invalid("", "expected a JSON object");
  const json c = strip_read_only(camera);
  if (const auto it = c.find("id");
      it != c.end() && it->is_string() && index_of(it->get<std::string>()) != npos) {
    throw conflict("id", "a camera with id " + it->dump() + " exists");
  }
  json next = doc_;
  next["cameras"].push_back(c);
  const std::size_t index = next["cameras"].size() - 1;
  *this = validated(std::move(next), max_cells_, "cameras[" + std::to_string(index) + "]");
  return redact_camera(c);
}

json ConfigBook::put_camera(const std::string& id, const json& camera) {
  if (!camera.is_object()) throw invalid("", "expected a JSON object");
  const std::size_t index = index_of(id);
  if (index == npos) throw not_found("no camera with id \"" + id + "\"");
  json c = strip_read_only(camera);
  if (c.contains("id") && c["id"] != json(id)) {
    throw invalid("id", "differs from the camera in the path (\"" + id + "\")");
  }
  c["id"] = id;
  carry_password(c, doc_["cameras"][index]);
  json next = doc_;
  next["cameras"][index] = c;
  *this = validated(std::move(next), max_cells_, "cameras[" + std::to_string(index) + "]");
  return redact_camera(c);
}

void ConfigBook::remove_camera(const std::string& id) {
  const std::size_t index = index_of(id);
  if (index == npos) throw not_found("no camera with id \"" + id + "\"");
  json next = doc_;
  next["cameras"].erase(index);
  *this = validated(std::move(next), max_cells_);
}

void ConfigBook::replace_obstacles(const json& list) {
  if (!list.is_array()) throw invalid("obstacles", "expected an array of boxes");
  if (list.size() > DaemonConfig::kMaxObstacles) {
    throw invalid("obstacles", "at most " + std::to_string(DaemonConfig::kMaxObstacles) +
                                   " boxes, got " + std::to_string(list.size()));
  }
  json next = doc_;
  if (!next.contains("environment") || !next["environment"].is_object())
    throw invalid("environment", "the accepted configuration has no environment");
  next["environment"]["obstacles"] = list;
  json with_density = next;
  with_density["density"] = {{"base", 0.0}, {"gaussians", json::array()}};
  try {
    DaemonConfig config = parse_config(with_density, max_cells_);
    *this = ConfigBook(std::move(next), std::move(config), max_cells_);
  } catch (const ConfigError& e) {
    std::string message, first_field;
    for (const auto& p : e.problems()) {
      std::string field = body_path(p.field);
      std::string reason = body_path(p.reason);
      // "cameras[1].position: inside obstacles[0] (...)": the box in the body is at fault.
      const std::string inside = "inside obstacles[";
      if (field.rfind("cameras[", 0) == 0 && reason.rfind(inside, 0) == 0) {
        const std::size_t end = reason.find(']');
        const std::string box = reason.substr(7, end - 7 + 1);
        reason = "contains the camera at " + field + " (a camera must stand outside every box)";
        field = box;
      }
      if (first_field.empty()) first_field = field;
      message += (message.empty() ? "" : "; ") + field + ": " + reason;
    }
    throw invalid(first_field, message);
  }
}

json ConfigBook::obstacles() const {
  return {{"obstacles", obstacles_to_json(config_.obstacles)}};
}

}  // namespace ptzcov::daemon
