#include "planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/coverage/limits.hpp"
#include "ptzcov/coverage/sight.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/scenario/result.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::plan {
namespace {

using nlohmann::json;
namespace f = fields;
using scenario::ScenarioError;

// The angle between two unit vectors, accurate near 0 (where acos of the dot product is not).
double angle_between(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return 2.0 * std::asin(std::min(1.0, (a - b).norm() / 2.0));
}

std::string axis_range(const coverage::Grid& g, int d) {
  std::ostringstream out;
  out.precision(10);
  out << "[" << g.min()[d] << ", " << g.max()[d] << "]";
  return out.str();
}

}  // namespace

std::vector<Candidate> parse_candidates(const json& doc, const coverage::Site& site,
                                        const coverage::SensingParams& defaults,
                                        std::span<const std::string> taken_ids) {
  const coverage::Grid& grid = site.grid();
  const int dim = grid.dim();
  f::Object top(doc, "");
  const json& list = f::array(top.at("candidates"), "candidates");
  // Other top-level members are not refused, as in a scenario file (a comment).
  if (list.empty()) throw ScenarioError("candidates", "must list at least one candidate mount");
  const std::set<std::string> installed(taken_ids.begin(), taken_ids.end());
  std::set<std::string> seen;
  std::vector<Candidate> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = f::index("candidates", i);
    const json& c = list[i];
    f::Object check(c, path);  // an object, or the error naming it
    if (c.contains("direction")) {
      throw ScenarioError(f::join(path, "direction"),
                          "not a candidate field (ptzcov plan chooses the direction)");
    }
    // A candidate is a scenario camera without a direction: give it one it can reach (and a
    // half-angle within its limits when it has none) and read it with the scenario's parser, so
    // that every field is checked and named as in a scenario.
    coverage::CameraLimits limits;
    if (c.contains("limits"))
      limits = scenario::parse_limits(f::Object(c.at("limits"), f::join(path, "limits")), dim);
    const Eigen::VectorXd probe =
        coverage::clamp_direction(limits.direction, Eigen::VectorXd::Unit(dim, 0));
    json camera = c;
    camera["direction"] = std::vector<double>(probe.data(), probe.data() + dim);
    if (!c.contains("half_angle_deg")) {
      camera["half_angle_deg"] = scenario::degrees(0.5 * (limits.alpha_min + limits.alpha_max));
    }
    Candidate candidate;
    candidate.camera = scenario::parse_camera(camera, path, dim, defaults, false, candidate.id);
    const Eigen::VectorXd& p = candidate.camera.position;
    for (int d = 0; d < dim; ++d) {
      if (p[d] < grid.min()[d] || p[d] > grid.max()[d]) {
        throw ScenarioError(f::index(f::join(path, "position"), static_cast<std::size_t>(d)),
                            "outside the environment box " + axis_range(grid, d));
      }
    }
    scenario::check_outside_obstacles(candidate.camera, path, site.obstacles(),
                                      "environment.obstacles");
    if (installed.count(candidate.id) != 0) {
      throw ScenarioError(f::join(path, "id"), "duplicate id \"" + candidate.id +
                                                   "\" (a camera of the scenario has it)");
    }
    if (!seen.insert(candidate.id).second) {
      throw ScenarioError(f::join(path, "id"), "duplicate id \"" + candidate.id + "\"");
    }
    out.push_back(std::move(candidate));
  }
  return out;
}

void start_poses(coverage::Engine& engine, const coverage::Site& site,
                 std::vector<Candidate>& candidates) {
  const coverage::Grid& grid = site.grid();
  const int dim = grid.dim();
  const std::int64_t nx = grid.resolution()[0];
  const std::int64_t ny = grid.resolution()[1];
  const std::int64_t rows = grid.cell_count() / nx;
  const std::vector<double>& w = site.weights();
  std::vector<coverage::SightSet> sight;
  if (!site.obstacles().empty()) {
    std::vector<Eigen::VectorXd> positions;
    for (const Candidate& c : candidates) positions.push_back(c.camera.position);
    sight = engine.sight_sets(site, positions);
  }
  const Eigen::VectorXd box_centre = 0.5 * (grid.min() + grid.max());
  const double scale = (grid.max() - grid.min()).norm();
  const std::int32_t full_row[2] = {0, static_cast<std::int32_t>(nx)};
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    coverage::Camera& cam = candidates[i].camera;
    Eigen::VectorXd moment = Eigen::VectorXd::Zero(dim);
    double mass = 0.0;
    for (std::int64_t r = 0; r < rows; ++r) {
      const std::span<const std::int32_t> runs =
          sight.empty() ? std::span<const std::int32_t>(full_row) : sight[i].row_runs(r);
      double row_mass = 0.0, row_x = 0.0;
      for (std::size_t k = 0; k + 1 < runs.size(); k += 2) {
        for (std::int64_t ix = runs[k]; ix < runs[k + 1]; ++ix) {
          const double wt = w[static_cast<std::size_t>(ix + nx * r)];
          row_mass += wt;
          row_x += wt * site.centres(0)[static_cast<std::size_t>(ix)];
        }
      }
      mass += row_mass;
      moment[0] += row_x;
      moment[1] += row_mass * site.centres(1)[static_cast<std::size_t>(r % ny)];
      if (dim == 3) moment[2] += row_mass * site.centres(2)[static_cast<std::size_t>(r / ny)];
    }
    Eigen::VectorXd towards =
        (mass > 0.0 ? Eigen::VectorXd(moment / mass) : box_centre) - cam.position;
    if (!(towards.norm() > 1e-9 * scale)) towards = box_centre - cam.position;
    if (!(towards.norm() > 1e-9 * scale)) towards = Eigen::VectorXd::Unit(dim, 0);
    cam.direction = coverage::clamp_direction(cam.limits.direction, towards.normalized());
  }
}

Converged converge(coverage::Engine& engine, const coverage::Site& site,
                   const coverage::Model& model, std::vector<coverage::Camera> cameras,
                   const ConvergeOptions& options) {
  Converged out;
  coverage::Diagram at = engine.diagram(site, model, cameras);
  for (int k = 0; k < options.iterations; ++k) {
    coverage::DiscreteStep step = coverage::discrete_step(engine, site, model, cameras, &at);
    double change = 0.0;
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      change = std::max({change, angle_between(cameras[i].direction, step.next[i].direction),
                         std::abs(cameras[i].half_angle - step.next[i].half_angle)});
    }
    cameras = std::move(step.next);
    at = engine.diagram(site, model, cameras);
    ++out.iterations;
    if (change < options.tolerance) {
      out.at_rest = true;
      break;
    }
  }
  out.H = at.H;
  out.cameras = std::move(cameras);
  return out;
}

Scorer::Scorer(coverage::Engine& engine, const coverage::Site& site, const coverage::Model& model,
               std::vector<coverage::Camera> installed, std::vector<Candidate> candidates,
               ConvergeOptions options)
    : engine_(engine),
      site_(site),
      model_(model),
      installed_(std::move(installed)),
      candidates_(std::move(candidates)),
      options_(options) {}

const Converged& Scorer::score(std::vector<int> subset) {
  std::sort(subset.begin(), subset.end());
  if (std::adjacent_find(subset.begin(), subset.end()) != subset.end() ||
      (!subset.empty() &&
       (subset.front() < 0 || subset.back() >= static_cast<int>(candidates_.size())))) {
    throw std::logic_error("Scorer::score: not a subset of the candidates");
  }
  if (auto it = memo_.find(subset); it != memo_.end()) {
    ++reused_;
    return it->second;
  }
  std::vector<coverage::Camera> cameras = installed_;
  for (int c : subset) cameras.push_back(candidates_[static_cast<std::size_t>(c)].camera);
  Converged result = converge(engine_, site_, model_, std::move(cameras), options_);
  ++evaluations_;
  law_iterations_ += result.iterations;
  return memo_.emplace(std::move(subset), std::move(result)).first->second;
}

Plan make_plan(Scorer& scorer, int cameras, bool swap) {
  const int n = static_cast<int>(scorer.size());
  if (cameras < 1 || cameras > n) throw std::invalid_argument("make_plan: cameras out of range");
  Plan plan;
  std::vector<int> chosen;
  const auto is_chosen = [&](int c) {
    return std::find(chosen.begin(), chosen.end(), c) != chosen.end();
  };
  double current = 0.0;
  for (int step = 0; step < cameras; ++step) {
    int best = -1;
    double best_H = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < n; ++c) {
      if (is_chosen(c)) continue;
      std::vector<int> trial = chosen;
      trial.push_back(c);
      const double H = scorer.score(trial).H;
      if (H > best_H) {
        best = c;
        best_H = H;
      }
    }
    chosen.push_back(best);
    current = best_H;
    plan.trace.push_back({Step::Kind::kGreedy, best, -1, best_H, scorer.evaluations()});
  }
  plan.greedy_H = current;
  // Greedy keeps its early picks: a mount that is best alone (one covering the middle) may be the
  // wrong one beside the others. Exchanges revisit each pick against every unchosen mount.
  while (swap) {
    int best_slot = -1, best_in = -1;
    double best_H = current;
    for (std::size_t slot = 0; slot < chosen.size(); ++slot) {
      for (int c = 0; c < n; ++c) {
        if (is_chosen(c)) continue;
        std::vector<int> trial = chosen;
        trial[slot] = c;
        const double H = scorer.score(trial).H;
        if (H > best_H && H > current + 1e-12 * std::abs(current)) {
          best_slot = static_cast<int>(slot);
          best_in = c;
          best_H = H;
        }
      }
    }
    if (best_slot < 0) break;
    const int out = chosen[static_cast<std::size_t>(best_slot)];
    chosen[static_cast<std::size_t>(best_slot)] = best_in;
    current = best_H;
    plan.trace.push_back({Step::Kind::kSwap, best_in, out, best_H, scorer.evaluations()});
  }
  std::sort(chosen.begin(), chosen.end());
  plan.result = scorer.score(chosen);
  plan.chosen = std::move(chosen);
  return plan;
}

std::vector<int> exhaustive_best(Scorer& scorer, int cameras) {
  const int n = static_cast<int>(scorer.size());
  if (cameras < 1 || cameras > n) throw std::invalid_argument("exhaustive_best: out of range");
  std::vector<int> subset(static_cast<std::size_t>(cameras));
  for (int k = 0; k < cameras; ++k) subset[static_cast<std::size_t>(k)] = k;
  std::vector<int> best = subset;
  double best_H = -std::numeric_limits<double>::infinity();
  while (true) {
    const double H = scorer.score(subset).H;
    if (H > best_H) {
      best_H = H;
      best = subset;
    }
    // The next combination in lexicographic order.
    int k = cameras - 1;
    while (k >= 0 && subset[static_cast<std::size_t>(k)] == n - cameras + k) --k;
    if (k < 0) break;
    ++subset[static_cast<std::size_t>(k)];
    for (int j = k + 1; j < cameras; ++j)
      subset[static_cast<std::size_t>(j)] = subset[static_cast<std::size_t>(j - 1)] + 1;
  }
  return best;
}

}  // namespace ptzcov::plan
