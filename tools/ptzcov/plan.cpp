// ptzcov plan: chooses N of a site's candidate camera mounts and prints them with their converged
// poses and H as JSON.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "guarded.hpp"
#include "planner.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/fields/field_error.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/render/render.hpp"
#include "ptzcov/scenario/result.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::cli {
namespace {

using nlohmann::json;

constexpr const char* kUsage =
    "usage: ptzcov plan SCENARIO.json --candidates CANDIDATES.json --cameras N\n"
    "                   [--iterations N] [--tolerance-deg D] [--no-swap] [--render OUT.png]\n"
    "                   [--render-width PX] [--max-cells N] [--threads N]\n"
    "\n"
    "Chooses N of the candidate mounts for the scenario's site (environment, obstacles, model,\n"
    "density). The scenario's cameras, if any, are already installed: they stay, and the law\n"
    "moves them too. A set of mounts scores the H the discrete law (24) reaches from the\n"
    "cameras' start poses (each candidate looks at the weighted centre of what it can see, at\n"
    "its given or middle half-angle). Greedy adds the best mount N times, then 1-swap local\n"
    "search exchanges a chosen for an unchosen mount while H rises. Prints the chosen mounts,\n"
    "their converged poses, H, the search's trace, evaluations and time as JSON on stdout.\n"
    "  --candidates F     {\"candidates\": [{\"id\", \"position\", optional \"half_angle_deg\"\n"
    "                     (start), \"limits\", \"R\", \"kappa\", \"sigma\", \"lambda\"}]}\n"
    "  --cameras N        mounts to choose (1 .. number of candidates)\n"
    "  --iterations N     cap on the law's iterations per evaluation (default 30)\n"
    "  --tolerance-deg D  rest: every camera turns and zooms by less than D (default 0.01)\n"
    "  --no-swap          greedy only\n"
    "  --render OUT.png   draw the planned site (2-D, or 3-D seen from above)\n"
    "  --render-width PX  picture width (default 800)\n"
    "  --max-cells N      cell budget (default 50000000)\n"
    "  --threads N        worker threads (default: one per core; results do not depend on it)\n";

json vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// A camera's pose for an integrator: the unit direction, and its azimuth from +x towards +y
// and (3-D) elevation above the x-y plane, in degrees.
json pose(const std::string& id, const coverage::Camera& cam) {
  const Eigen::VectorXd& v = cam.direction;
  json j = {{"id", id},
            {"position", vec(cam.position)},
            {"direction", vec(v)},
            {"half_angle_deg", scenario::degrees(cam.half_angle)},
            {"azimuth_deg", scenario::degrees(std::atan2(v[1], v[0]))}};
  if (v.size() == 3)
    j["elevation_deg"] = scenario::degrees(std::atan2(v[2], std::hypot(v[0], v[1])));
  return j;
}

}  // namespace

int run_plan(Args args) {
  return run_guarded("plan", [&]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    const ArgReader reader(args,
                           {"--candidates", "--cameras", "--iterations", "--tolerance-deg",
                            "--render", "--render-width", "--max-cells", "--threads"},
                           {"--help", "-h", "--no-swap"});
    if (reader.has("--help") || reader.has("-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (reader.positional().size() != 1) throw UsageError("expected one SCENARIO.json argument");
    const auto candidates_path = reader.value("--candidates");
    if (!candidates_path) throw UsageError("--candidates: required");
    const auto wanted = reader.integer("--cameras", 1, 1'000'000);
    if (!wanted) throw UsageError("--cameras: required");
    plan::ConvergeOptions converge;
    converge.iterations =
        static_cast<int>(reader.integer("--iterations", 1, 1'000'000).value_or(30));
    const double tolerance_deg = reader.number("--tolerance-deg").value_or(0.01);
    if (!(tolerance_deg > 0.0)) throw UsageError("--tolerance-deg: must be > 0");
    converge.tolerance = scenario::radians(tolerance_deg);
    scenario::ParseOptions parse;
    parse.max_cells =
        reader.integer("--max-cells", 1, std::int64_t{1} << 40).value_or(parse.max_cells);
    const int threads = static_cast<int>(reader.integer("--threads", 1, 256).value_or(0));
    const auto render_path = reader.value("--render");
    const int render_width =
        static_cast<int>(reader.integer("--render-width", 64, 8192).value_or(800));

    const std::string& scenario_path = reader.positional()[0];
    const json doc = fields::parse(read_input_file(scenario_path), "(document)");
    scenario::Scenario sc = scenario::parse_scenario(doc, parse);
    coverage::SensingParams defaults;  // the model's, which candidates inherit
    scenario::parse_model(doc.at("model"), "model", defaults);
    const json candidates_doc = fields::parse(read_input_file(*candidates_path), *candidates_path);
    std::vector<plan::Candidate> candidates;
    try {
      candidates = plan::parse_candidates(candidates_doc, sc.site, defaults, sc.ids);
    } catch (const fields::FieldError& e) {
      // Which file: the candidates' fields are named as in the scenario's cameras.
      throw fields::FieldError(*candidates_path, e.what());
    }
    if (*wanted > static_cast<std::int64_t>(candidates.size())) {
      throw UsageError("--cameras: " + std::to_string(*wanted) + " exceeds the " +
                       std::to_string(candidates.size()) + " candidates");
    }
    coverage::Engine engine({.threads = threads});
    plan::start_poses(engine, sc.site, candidates);
    plan::Scorer scorer(engine, sc.site, sc.model, sc.cameras, candidates, converge);
    const plan::Plan result =
        plan::make_plan(scorer, static_cast<int>(*wanted), !reader.has("--no-swap"));
    const auto& converged = result.result.cameras;
    const std::size_t installed = sc.cameras.size();
    if (render_path) {
      render::render_png(*render_path, engine, sc.site, sc.model, converged,
                         {.width_px = render_width,
                          .title = std::filesystem::path(scenario_path).stem().string()});
    }

    const auto name = [&](int c) { return candidates[static_cast<std::size_t>(c)].id; };
    json chosen = json::array(), kept = json::array(), trace = json::array();
    for (std::size_t k = 0; k < result.chosen.size(); ++k)
      chosen.push_back(pose(name(result.chosen[k]), converged[installed + k]));
    for (std::size_t k = 0; k < installed; ++k) kept.push_back(pose(sc.ids[k], converged[k]));
    for (const plan::Step& s : result.trace) {
      json j = {{"step", s.kind == plan::Step::Kind::kGreedy ? "greedy" : "swap"},
                {"add", name(s.added)}};
      if (s.removed >= 0) j["remove"] = name(s.removed);
      j["H"] = s.H;
      j["evaluations"] = s.evaluations;
      trace.push_back(std::move(j));
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const json out = {
        {"cameras", *wanted},
        {"candidates", candidates.size()},
        {"chosen", chosen},
        {"installed", kept},
        {"H", result.result.H},
        {"greedy_H", result.greedy_H},
        {"site_weight", sc.site.total_weight()},
        {"law",
         {{"law", "discrete"},
          {"iterations", result.result.iterations},
          {"at_rest", result.result.at_rest},
          {"iteration_cap", converge.iterations},
          {"tolerance_deg", tolerance_deg}}},
        {"search", reader.has("--no-swap") ? "greedy" : "greedy+swap"},
        {"trace", trace},
        {"evaluations", scorer.evaluations()},
        {"reused", scorer.reused()},
        {"law_iterations", scorer.law_iterations()},
        {"seconds", seconds},
    };
    // Everything is computed before anything is printed: an error leaves stdout empty.
    const std::string text = out.dump(1);
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fputc('\n', stdout);
    return 0;
  });
}

}  // namespace ptzcov::cli
