// ConfigBook: the accepted site configuration as the API edits it: the document (passwords kept,
// density not part of it) and the configuration parsed from it, always in agreement.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/grid.hpp"
#include "ptzcov/daemon/config.hpp"

namespace ptzcov::daemon {

class ConfigBook {
 public:
  // A configuration document without "density" (one is ignored); throws ServiceError (kInvalid
  // naming the first field at fault, every problem in the message).
  explicit ConfigBook(const nlohmann::json& doc,
                      std::int64_t max_cells = coverage::Grid::kDefaultMaxCells);

  const nlohmann::json& document() const noexcept { return doc_; }  // with passwords
  const DaemonConfig& config() const noexcept { return config_; }   // its density is empty

  // GET /config, GET /cameras ({"cameras": [...]}) and GET /cameras/{id}: passwords replaced by
  // "password_set". camera() throws ServiceError kNotFound.
  nlohmann::json redacted() const;
  nlohmann::json redacted_cameras() const;
  nlohmann::json redacted_camera(const std::string& id) const;

  // The edits validate the whole configuration they would make, throw ServiceError and leave the
  // book unchanged when it is bad. A camera may echo what GET returned ("password_set" is
  // dropped); a camera given without "password" keeps the stored one while its id and url are
  // unchanged. Single-camera edits name fields relative to the camera ("position", not
  // "cameras[2].position").
  void replace(const nlohmann::json& doc);                  // PUT /config ("density" ignored)
  nlohmann::json add_camera(const nlohmann::json& camera);  // kConflict on a taken id
  nlohmann::json put_camera(const std::string& id, const nlohmann::json& camera);
  void remove_camera(const std::string& id);
  // PUT /obstacles: `list` replaces environment.obstacles. Fields are named from the body
  // ("obstacles[2].max[1]"); a camera inside a box is the box's fault ("obstacles[2]").
  void replace_obstacles(const nlohmann::json& list);
  // GET /obstacles: {"obstacles": [{"min": [x, y, z], "max": [x, y, z]}, ...]}, as accepted.
  nlohmann::json obstacles() const;

 private:
  ConfigBook(nlohmann::json doc, DaemonConfig config, std::int64_t max_cells)
      : doc_(std::move(doc)), config_(std::move(config)), max_cells_(max_cells) {}
  // The book `doc` makes, or ServiceError with fields under `camera_path` made relative.
  static ConfigBook validated(nlohmann::json doc, std::int64_t max_cells,
                              const std::string& camera_path = {});
  std::size_t index_of(const std::string& id) const;  // npos when absent

  nlohmann::json doc_;
  DaemonConfig config_;
  std::int64_t max_cells_;
};

}  // namespace ptzcov::daemon
