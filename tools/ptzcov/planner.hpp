// Planner: chooses N camera mounts among candidates by the converged H of the discrete law.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/coverage/diagram.hpp"
#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/site.hpp"

namespace ptzcov::plan {

// A candidate mount: its id and the camera it would be, posed where the law starts it.
struct Candidate {
  std::string id;
  coverage::Camera camera;
};

// The candidates file `{"candidates": [{"id", "position", optional "half_angle_deg" (the start
// half-angle), "limits", "R", "kappa", "sigma", "lambda"}]}` on `site`: each read as a scenario
// camera without a direction, at a position inside the environment box (closed) and outside every
// obstacle, its id unique among the candidates and `taken_ids` (the installed cameras). Throws
// scenario::ScenarioError naming the field ("candidates[2].position: ..."). Each camera's
// half-angle is its start: the one given, else the middle of its half-angle limits ((0, 90)
// degrees when unlimited: 45); its direction is set by start_poses().
std::vector<Candidate> parse_candidates(const nlohmann::json& doc, const coverage::Site& site,
                                        const coverage::SensingParams& defaults,
                                        std::span<const std::string> taken_ids);

// Each candidate's start direction: towards the weighted centre (phi * cell volume) of the cells
// it has a line of sight to (the box's centre when it sees no weight or stands on that centre),
// clamped to its reachable directions. The sight sets come from `engine`'s workers.
void start_poses(coverage::Engine& engine, const coverage::Site& site,
                 std::vector<Candidate>& candidates);

struct ConvergeOptions {
  int iterations = 30;                       // cap on the discrete law's iterations, >= 1
  double tolerance = 1.7453292519943295e-4;  // rest: each camera turns and zooms by less
                                             // (radians; 0.01 degrees)
};

struct Converged {
  double H = 0.0;  // at `cameras`
  int iterations = 0;
  bool at_rest = false;  // stopped by the tolerance, not the cap
  std::vector<coverage::Camera> cameras;
};

// Runs the discrete law (24) from `cameras` until rest or the cap; H never decreases along it.
Converged converge(coverage::Engine& engine, const coverage::Site& site,
                   const coverage::Model& model, std::vector<coverage::Camera> cameras,
                   const ConvergeOptions& options);

// The score of a subset of candidates: the converged H of the installed cameras (in their file
// poses) with the subset's candidates (in their start poses), the subset taken in candidate
// order, so that it is a function of the set alone. Results are kept: a subset met again (the
// swap search revisits greedy's sets) is not run again.
class Scorer {
 public:
  Scorer(coverage::Engine& engine, const coverage::Site& site, const coverage::Model& model,
         std::vector<coverage::Camera> installed, std::vector<Candidate> candidates,
         ConvergeOptions options);

  // `subset`: candidate indices, any order, no repeats.
  const Converged& score(std::vector<int> subset);

  std::size_t size() const noexcept { return candidates_.size(); }
  const std::vector<Candidate>& candidates() const noexcept { return candidates_; }
  std::size_t installed() const noexcept { return installed_.size(); }
  std::int64_t evaluations() const noexcept { return evaluations_; }  // law runs
  std::int64_t reused() const noexcept { return reused_; }            // subsets met again
  std::int64_t law_iterations() const noexcept { return law_iterations_; }

 private:
  coverage::Engine& engine_;
  const coverage::Site& site_;
  coverage::Model model_;
  std::vector<coverage::Camera> installed_;
  std::vector<Candidate> candidates_;
  ConvergeOptions options_;
  std::map<std::vector<int>, Converged> memo_;
  std::int64_t evaluations_ = 0, reused_ = 0, law_iterations_ = 0;
};

struct Step {
  enum class Kind { kGreedy, kSwap } kind;
  int added = -1;                // candidate index
  int removed = -1;              // candidate index (swaps)
  double H = 0.0;                // after the step
  std::int64_t evaluations = 0;  // law runs so far
};

struct Plan {
  std::vector<int> chosen;  // candidate indices, ascending
  double greedy_H = 0.0;    // before the swaps
  std::vector<Step> trace;
  Converged result;
};

// Greedy: N steps, each adding the candidate whose addition gives the largest score (the lowest
// index on ties). Then, with `swap`, 1-swap local search: each pass tries every (chosen,
// unchosen) exchange and takes the best one while it raises H (by more than 1e-12 relative), so
// the search ends at a set no single exchange improves.
Plan make_plan(Scorer& scorer, int cameras, bool swap);

// All C(n, N) subsets scored; the best (first in lexicographic order on ties). For tests and
// small candidate lists.
std::vector<int> exhaustive_best(Scorer& scorer, int cameras);

}  // namespace ptzcov::plan
