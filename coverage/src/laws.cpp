#include "ptzcov/coverage/laws.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ptzcov/coverage/limits.hpp"

namespace ptzcov::coverage {
namespace {

void require_same_size(const Diagram& diagram, std::span<const Camera> cameras) {
  if (diagram.cells.size() != cameras.size()) {
    throw std::invalid_argument("cameras: count differs from the diagram's cells");
  }
}

}  // namespace

std::vector<Camera> move_to_centroidal_perspective(const Diagram& diagram,
                                                   std::span<const Camera> cameras) {
  require_same_size(diagram, cameras);
  std::vector<Camera> next(cameras.begin(), cameras.end());
  for (std::size_t i = 0; i < next.size(); ++i) {
    // An empty cell's perspective is (1 - epsilon) v: the camera keeps its direction.
    const Eigen::VectorXd target = diagram.cells[i].perspective.normalized();
    next[i].direction = clamp_direction(next[i].limits.direction, target);
  }
  return next;
}

std::vector<Camera> move_to_centroidal_angle(const Diagram& diagram,
                                             std::span<const Camera> cameras) {
  require_same_size(diagram, cameras);
  std::vector<Camera> next(cameras.begin(), cameras.end());
  for (std::size_t i = 0; i < next.size(); ++i) {
    next[i].half_angle = clamp_half_angle(next[i].limits, diagram.cells[i].centroidal_half_angle);
  }
  return next;
}

DiscreteStep discrete_step(Engine& engine, const Site& site, const Model& model,
                           std::span<const Camera> cameras, const Diagram* start) {
  DiscreteStep step;
  step.start = start != nullptr ? *start : engine.diagram(site, model, cameras);
  const std::vector<Camera> turned = move_to_centroidal_perspective(step.start, cameras);
  step.turned = engine.diagram(site, model, turned);
  step.next = move_to_centroidal_angle(step.turned, turned);
  return step;
}

void validate(const ContinuousOptions& options) {
  if (!(options.dt > 0.0) || !std::isfinite(options.dt)) {
    throw std::invalid_argument("dt: must be finite and > 0");
  }
  if (!(options.k_v > 0.0) || !std::isfinite(options.k_v)) {
    throw std::invalid_argument("kv: must be finite and > 0");
  }
  if (!(options.k_alpha > 0.0) || !std::isfinite(options.k_alpha)) {
    throw std::invalid_argument("ka: must be finite and > 0");
  }
  if (options.dt * options.k_alpha > 1.0) {
    // Beyond 1 an Euler step overshoots alpha_V and can leave (0, pi/2).
    throw std::invalid_argument("dt: dt * ka must be <= 1 for the half-angle to stay in (0, 90)");
  }
}

std::vector<Camera> continuous_step(const Diagram& diagram, std::span<const Camera> cameras,
                                    const ContinuousOptions& options) {
  validate(options);
  require_same_size(diagram, cameras);
  std::vector<Camera> next(cameras.begin(), cameras.end());
  for (std::size_t i = 0; i < next.size(); ++i) {
    Camera& cam = next[i];
    const CellSummary& cell = diagram.cells[i];
    const Eigen::VectorXd& v = cam.direction;
    const Eigen::VectorXd v_dot = options.k_v * (cell.perspective - v * v.dot(cell.perspective));
    const double alpha_dot = -options.k_alpha * (cam.half_angle - cell.centroidal_half_angle);
    cam.direction = clamp_direction(cam.limits.direction, (v + options.dt * v_dot).normalized());
    cam.half_angle = clamp_half_angle(cam.limits, cam.half_angle + options.dt * alpha_dot);
  }
  return next;
}

std::vector<TrajectoryPoint> simulate(Engine& engine, const Site& site, const Model& model,
                                      std::vector<Camera> cameras,
                                      const SimulationOptions& options) {
  if (options.iterations < 0) throw std::invalid_argument("iterations: must be >= 0");
  if (options.law == Law::kContinuous) validate(options.continuous);
  std::vector<TrajectoryPoint> trajectory;
  trajectory.reserve(static_cast<std::size_t>(options.iterations) + 1);
  for (int k = 0;; ++k) {
    const Diagram start = engine.diagram(site, model, cameras);
    trajectory.push_back({k, start.H, cameras});
    if (k == options.iterations) break;
    cameras = options.law == Law::kDiscrete
                  ? discrete_step(engine, site, model, cameras, &start).next
                  : continuous_step(start, cameras, options.continuous);
    if (options.progress) options.progress(k + 1, options.iterations);
  }
  return trajectory;
}

}  // namespace ptzcov::coverage
