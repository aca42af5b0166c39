// Result: the offline simulator's output (spec's result file), one entry per iteration.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/laws.hpp"

namespace ptzcov::scenario {

nlohmann::json trajectory_to_json(std::span<const coverage::TrajectoryPoint> trajectory,
                                  std::span<const std::string> ids, coverage::Law law);

double degrees(double radians);
double radians(double degrees);

}  // namespace ptzcov::scenario
