// One discrete iteration of (24) (both diagram passes) on the reference cases (a), (b), (c),
// both sensing models, on all cores. Reports time per iteration and per (cell x camera) visit.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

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

void register_all() {
  const std::pair<const char*, const char*> cases[] = {
      {"a_200x200_4cams", "a_200x200_4cams.json"},
      {"b_400x200_12cams", "b_400x200_12cams.json"},
      {"c_100x130x80_6cams", "c_100x130x80_6cams.json"}};
  for (const auto& [name, file] : cases) {
    for (const auto& [model, sensing] :
         {std::pair{"unlimited", Sensing::kUnlimited}, std::pair{"limited", Sensing::kLimited}}) {
      benchmark::RegisterBenchmark((std::string(name) + "/" + model).c_str(), DiscreteIteration,
                                   std::string(file), sensing)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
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
