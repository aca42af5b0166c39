// ptzcov simulate: runs a coverage law offline on a scenario and prints the spec's result JSON.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "guarded.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/drivers/camera_model.hpp"
#include "ptzcov/fields/field_error.hpp"
#include "ptzcov/render/render.hpp"
#include "ptzcov/scenario/result.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::cli {
namespace {

constexpr const char* kUsage =
    "usage: ptzcov simulate SCENARIO.json [--iterations N] [--law discrete|continuous]\n"
    "                       [--dt S] [--kv K] [--ka K] [--render OUT.png]\n"
    "                       [--max-cells N] [--threads N] [--scene]\n"
    "\n"
    "Runs the discrete-time law (24) or the continuous-time law (22) (explicit Euler) on the\n"
    "scenario and prints {\"trajectory\": [...]} with iterations 0..N on stdout.\n"
    "  --iterations N   steps to take (default 20)\n"
    "  --law L          discrete (default) or continuous\n"
    "  --dt S --kv K --ka K   Euler step and gains of (22) (defaults 0.1, 1, 1; dt*ka <= 1)\n"
    "  --render OUT.png draw the final configuration (2-D, or 3-D seen from above)\n"
    "  --render-width PX  picture width (default 800)\n"
    "  --max-cells N    cell budget (default 50000000)\n"
    "  --threads N      worker threads (default: one per core; results do not depend on it)\n"
    "  --scene          the input is a camsim scene (checked as camsim checks it): each camera\n"
    "                   is the one camsim serves, limited by its lens and pan/tilt ranges (not\n"
    "                   by a 'limits' field) and starting from the reachable pose nearest its\n"
    "                   view\n";

// A camsim scene's cameras as ptzcovd models them on camsim: the calibration camsim builds
// from the scene, read through the daemon's own mapping, starting where camsim starts them,
// with the axes a camera cannot move pinned.
void model_scene_cameras(const std::string& text, scenario::Scenario& sc) {
  const camsim::Scene scene = camsim::parse_scene(nlohmann::json::parse(text));
  for (std::size_t i = 0; i < sc.cameras.size(); ++i) {
    const camsim::SimCamera& sim = scene.cameras.at(i);  // both parsers keep the file's order
    if (sim.id != sc.ids[i]) throw std::logic_error("scene and scenario cameras out of order");
    // A vendor unit that cannot move an axis keeps it, as the daemon pins it.
    sc.cameras[i] = drivers::model_camera(sim.cal, drivers::to_model(sim.cal, sim.initial),
                                          sc.cameras[i].params,
                                          {sim.absolute_pan, sim.absolute_tilt, sim.absolute_zoom});
  }
}

}  // namespace

int run_simulate(Args args) {
  return run_guarded("simulate", [&]() -> int {
    const ArgReader reader(args,
                           {"--iterations", "--law", "--dt", "--kv", "--ka", "--render",
                            "--max-cells", "--threads", "--render-width"},
                           {"--help", "-h", "--scene"});
    if (reader.has("--help") || reader.has("-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (reader.positional().size() != 1) throw UsageError("expected one SCENARIO.json argument");

    coverage::SimulationOptions options;
    options.iterations =
        static_cast<int>(reader.integer("--iterations", 0, 1'000'000).value_or(20));
    const std::string law = reader.value("--law").value_or("discrete");
    if (law == "discrete") {
      options.law = coverage::Law::kDiscrete;
    } else if (law == "continuous") {
      options.law = coverage::Law::kContinuous;
    } else {
      throw UsageError("--law: must be discrete or continuous, got '" + law + "'");
    }
    options.continuous.dt = reader.number("--dt").value_or(options.continuous.dt);
    options.continuous.k_v = reader.number("--kv").value_or(options.continuous.k_v);
    options.continuous.k_alpha = reader.number("--ka").value_or(options.continuous.k_alpha);
    try {
      coverage::validate(options.continuous);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--") + e.what());
    }
    scenario::ParseOptions parse;
    parse.max_cells =
        reader.integer("--max-cells", 1, std::int64_t{1} << 40).value_or(parse.max_cells);
    parse.allow_unknown_camera_fields = reader.has("--scene");
    const int threads = static_cast<int>(reader.integer("--threads", 1, 256).value_or(0));
    const auto render_path = reader.value("--render");
    const int render_width =
        static_cast<int>(reader.integer("--render-width", 64, 8192).value_or(800));

    const std::string text = read_input_file(reader.positional()[0]);
    scenario::Scenario sc = scenario::parse_scenario_text(text, parse);
    if (reader.has("--scene")) model_scene_cameras(text, sc);
    coverage::Engine engine({.threads = threads});
    const bool show_progress = isatty(STDERR_FILENO) == 1 && options.iterations >= 10;
    if (show_progress) {
      options.progress = [](int done, int total) {
        std::fprintf(stderr, "\rptzcov simulate: iteration %d/%d", done, total);
        if (done == total) std::fputc('\n', stderr);
      };
    }
    const auto trajectory = coverage::simulate(engine, sc.site, sc.model, sc.cameras, options);
    if (render_path) {
      const auto& last = trajectory.back();
      render::render_png(*render_path, engine, sc.site, sc.model, last.cameras,
                         {.width_px = render_width,
                          .title = std::filesystem::path(reader.positional()[0]).stem().string()});
    }
    // Everything is computed before anything is printed: an error leaves stdout empty.
    const std::string out = scenario::trajectory_to_json(trajectory, sc.ids, options.law).dump(1);
    std::fwrite(out.data(), 1, out.size(), stdout);
    std::fputc('\n', stdout);
    return 0;
  });
}

}  // namespace ptzcov::cli
