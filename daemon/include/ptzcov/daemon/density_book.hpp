// DensityBook: the density the API edits: a base, named Gaussians, and events (Gaussians that
// expire), with the request validation and the persisted form.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ptzcov/coverage/density.hpp"
#include "ptzcov/daemon/density_limits.hpp"

namespace ptzcov::daemon {

struct DensityComponent {
  std::string id;  // "g<n>" for Gaussians, "e<n>" for events; or chosen by the client
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double sigma = 1.0;
  double weight = 1.0;
  // Events only: time to live as posted, and the wall-clock instant it ends (Unix ms).
  double ttl_s = 0.0;
  std::int64_t expires_at_ms = 0;
};

class DensityBook {
 public:
  static constexpr std::size_t kMaxComponents = 1000;  // Gaussians plus live events
  static constexpr double kMaxTtlSeconds = 366.0 * 24 * 3600;

  DensityBook() = default;
  explicit DensityBook(const coverage::Density& density);  // ids g1, g2, ...

  // The edits throw ServiceError (invalid naming the field, not_found, conflict) and leave the
  // book unchanged; what they add must lie within `limits` (the site's, DensityLimits::of; the
  // default bounds the weights only).
  // PUT /density: {"base", "gaussians": [{"mean", "sigma", "weight", "id"?}]}; events are kept
  // (an "events" member, as GET returns it, is ignored).
  void replace(const nlohmann::json& doc, const DensityLimits& limits = {});
  const DensityComponent& add_gaussian(const nlohmann::json& doc, const DensityLimits& limits = {});
  void remove_gaussian(const std::string& id);
  // {"position", "sigma", "weight", "ttl_s"}
  const DensityComponent& add_event(const nlohmann::json& doc, std::int64_t now_ms,
                                    const DensityLimits& limits = {});
  // Throws ServiceError invalid naming "base", "gaussians[i].sigma", "events[i].weight", ... for
  // the first component outside `limits` (a new site's, when the configuration changes).
  void check(const DensityLimits& limits) const;
  // Drops events that ended at or before now; returns whether any did.
  bool expire(std::int64_t now_ms);
  std::optional<std::int64_t> next_expiry_ms() const;

  coverage::Density effective() const;  // base + Gaussians + events
  nlohmann::json to_json() const;       // GET /density; also the persisted form
  // The persisted form back; throws std::invalid_argument when it is not one.
  static DensityBook from_json(const nlohmann::json& doc);

  double base() const noexcept { return base_; }
  const std::vector<DensityComponent>& gaussians() const noexcept { return gaussians_; }
  const std::vector<DensityComponent>& events() const noexcept { return events_; }

 private:
  std::string fresh_id(char prefix);
  bool id_taken(const std::string& id) const;

  double base_ = 0.0;
  std::vector<DensityComponent> gaussians_;
  std::vector<DensityComponent> events_;
  std::uint64_t next_id_ = 1;
};

nlohmann::json component_to_json(const DensityComponent& c, bool event);

}  // namespace ptzcov::daemon
