// One discrete iteration of (24) (both diagram passes) on the reference cases (a) to (d), both
// sensing models, without and with 20 boxes, on all cores; and the line-of-sight sets of the
// 1M-cell cases' cameras. Reports time per iteration and per (cell x camera) visit.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace {

using ptzcov::coverage::Sensing;

ptzcov::scenario::Scenario load(const std::string& file, Sensing sensing) {
  std::ifstream in(std::string(PTZCOV_BENCH_SCENARIOS) + "/" + file);
  std::stringstream text;
  text << in.rdbuf();
  auto sc = ptzcov::scenario::parse_scenario_text(text.str());
  sc.model.sensing = sensing;
  return sc;
}

void DiscreteIteration(benchmark::State& state, const std::string& file, Sensing sensing) {
  const auto sc = load(file, sensing);
  ptzcov::coverage::Engine engine;
  // The sets are computed once per camera position (timed by SightSets), not per iteration.
  engine.diagram(sc.site, sc.model, sc.cameras);
  for (auto _ : state) {
    auto step = ptzcov::coverage::discrete_step(engine, sc.site, sc.model, sc.cameras);
    benchmark::DoNotOptimize(step.next);
  }
  const double visits = 2.0 * static_cast<double>(sc.site.grid().cell_count()) *
                        static_cast<double>(sc.cameras.size());
  // Seconds per (cell x camera) visit, nominal: every cell times every camera, both passes.
  state.counters["per_visit"] = benchmark::Counter(
      visits, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["threads"] = engine.threads();
}

// Every camera's line-of-sight set from scratch, on the engine's workers.
void SightSets(benchmark::State& state, const std::string& file) {
  const auto sc = load(file, Sensing::kLimited);
  std::vector<Eigen::VectorXd> positions;
  for (const auto& c : sc.cameras) positions.push_back(c.position);
  ptzcov::coverage::Engine engine;
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto sets = engine.sight_sets(sc.site, positions);
    bytes = 0;
    for (const auto& set : sets) bytes += set.memory_bytes();
    benchmark::DoNotOptimize(sets);
  }
  state.counters["cells"] = static_cast<double>(sc.site.grid().cell_count());
  state.counters["boxes"] = static_cast<double>(sc.site.obstacles().size());
  state.counters["cameras"] = static_cast<double>(positions.size());
  state.counters["kib"] = static_cast<double>(bytes) / 1024.0;
  state.counters["threads"] = engine.threads();
}

void register_all() {
  const char* cases[] = {"a_200x200_4cams", "b_400x200_12cams", "c_100x130x80_6cams",
                         "d_hall_100x130x80_6cams_wide"};
  for (const char* name : cases) {
    for (const char* variant : {"", "_20boxes"}) {
      const std::string stem = std::string(name) + variant;
      for (const auto& [model, sensing] :
           {std::pair{"unlimited", Sensing::kUnlimited}, std::pair{"limited", Sensing::kLimited}}) {
        benchmark::RegisterBenchmark((stem + "/" + model).c_str(), DiscreteIteration,
                                     stem + ".json", sensing)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
    }
  }
  for (const char* name : {"c_100x130x80_6cams_20boxes", "d_hall_100x130x80_6cams_wide_20boxes"}) {
    benchmark::RegisterBenchmark((std::string("sight_sets/") + name).c_str(), SightSets,
                                 std::string(name) + ".json")
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
