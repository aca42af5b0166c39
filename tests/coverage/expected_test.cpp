// The shared, independently computed trajectories: H to 1e-9 relative, directions to 1e-9.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Expected, MatchesEveryIterationOfEveryExpectedFile) {
  const std::filesystem::path dir = std::filesystem::path(PTZCOV_SHARED_DIR) / "spec";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "expected")) {
    const auto expected = nlohmann::json::parse(slurp(entry.path()));
    ASSERT_EQ(expected.at("law"), "discrete");
    const auto sc = scenario::parse_scenario_text(
        slurp(dir / "scenarios" / expected.at("scenario").get<std::string>()));
    const auto& want = expected.at("trajectory");
    coverage::Engine engine;
    const auto got = coverage::simulate(engine, sc.site, sc.model, sc.cameras,
                                        {.iterations = static_cast<int>(want.size()) - 1});
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      const double H = want[k].at("H");
      EXPECT_NEAR(got[k].H, H, 1e-9 * std::abs(H)) << entry.path().filename() << " iteration " << k;
      for (std::size_t i = 0; i < sc.cameras.size(); ++i) {
        const auto& cam = want[k].at("cameras")[i];
        ASSERT_EQ(cam.at("id"), sc.ids[i]);
        for (std::size_t d = 0; d < 2; ++d) {
          EXPECT_NEAR(got[k].cameras[i].direction[static_cast<Eigen::Index>(d)],
                      cam.at("direction")[d].get<double>(), 1e-9)
              << entry.path().filename() << " iteration " << k << " camera " << i;
        }
        EXPECT_NEAR(got[k].cameras[i].half_angle * 180 / std::numbers::pi,
                    cam.at("half_angle_deg").get<double>(), 1e-9);
      }
    }
    ++files;
  }
  EXPECT_GE(files, 3);
}

}  // namespace
}  // namespace ptzcov
