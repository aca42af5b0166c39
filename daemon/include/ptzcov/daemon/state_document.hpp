// The published state document (GET /state, the stream's messages) built from an iteration.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/config.hpp"
#include "ptzcov/daemon/control_loop.hpp"

namespace ptzcov::daemon {

struct StateFlags {
  bool paused = false;
  std::int64_t config_revision = 0;
  std::int64_t density_revision = 0;
  // Counts publications: a client holding states from several paths (stream, GET) keeps the
  // newest; it restarts with the process.
  std::int64_t state_revision = 0;
  // The last iteration failed (whatever threw): why, how many failed in a row, and since when
  // (UTC, as updated_at). Empty once an iteration succeeds.
  std::string loop_error;
  std::int64_t loop_failures = 0;
  std::string loop_error_since;
};

// {"iteration", "H", "converged", "paused", "updated_at", "iteration_seconds",
//  "config_revision", "density_revision", "state_revision", "cameras": [{"id", "status",
//  "position", "direction", "half_angle_deg", "native", "target", "cell_mass", "last_error",
//  "io_errors", "settle", "range_mismatches"}], "loop_error": null or {"message", "failures",
//  "since"}, "obstacles": [{"min", "max"}] (what the loop runs on)}.
// Without a report (nothing has run yet) the iteration is 0, H null and cameras "unknown".
nlohmann::json state_document(const DaemonConfig& config, const IterationReport* report,
                              const StateFlags& flags);

// A camera's configuration as the API shows it: the password replaced by "password_set".
nlohmann::json redact_camera(const nlohmann::json& camera);
// Boxes as the API shows them: [{"min": [x, y, z], "max": [x, y, z]}, ...].
nlohmann::json obstacles_to_json(const std::vector<coverage::Obstacle>& obstacles);

// UTC, millisecond precision: 2026-12-13T19:30:00.123Z.
std::string utc_timestamp_now();
std::int64_t unix_ms_now();

}  // namespace ptzcov::daemon
