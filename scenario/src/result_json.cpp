#include <numbers>

#include "ptzcov/scenario/result.hpp"

namespace ptzcov::scenario {

double degrees(double radians) {
  return radians * (180.0 / std::numbers::pi);
}
double radians(double degrees) {
  return degrees * (std::numbers::pi / 180.0);
}

nlohmann::json trajectory_to_json(std::span<const coverage::TrajectoryPoint> trajectory,
                                  std::span<const std::string> ids, coverage::Law law) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& point : trajectory) {
    nlohmann::json cams = nlohmann::json::array();
    for (std::size_t i = 0; i < point.cameras.size(); ++i) {
      const auto& v = point.cameras[i].direction;
      cams.push_back({{"id", ids[i]},
                      {"direction", std::vector<double>(v.data(), v.data() + v.size())},
                      {"half_angle_deg", degrees(point.cameras[i].half_angle)}});
    }
    points.push_back({{"iteration", point.iteration}, {"H", point.H}, {"cameras", cams}});
  }
  return {{"law", law == coverage::Law::kDiscrete ? "discrete" : "continuous"},
          {"trajectory", points}};
}

}  // namespace ptzcov::scenario
