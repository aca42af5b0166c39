// The obstacle conventions checked independently: ptzcov simulate against the straightforward
// numpy implementation in bench/numpy_baseline.py, both written from the spec, along 20
// iterations of the discrete law, 2-D and 3-D, both sensing models.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "ptzcov/test/process.hpp"

namespace {

namespace test = ptzcov::test;
using nlohmann::json;

std::string scenario(const std::string& name) {
  return std::string(PTZCOV_SOURCE_DIR) + "/tests/coverage/obstacles/" + name + ".json";
}

json trajectory(std::vector<std::string> argv) {
  const test::Outcome r = test::run(std::move(argv));
  EXPECT_EQ(r.code, 0) << r.err;
  return json::parse(r.out).at("trajectory");
}

class NumpyCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(NumpyCheck, HAgreesTo1e9AlongTwentyIterations) {
  const std::string path = scenario(GetParam());
  const json cpp = trajectory({PTZCOV_BIN, "simulate", path, "--iterations", "20"});
  const json np =
      trajectory({"/usr/bin/python3", std::string(PTZCOV_SOURCE_DIR) + "/bench/numpy_baseline.py",
                  "--trajectory", "20", path});
  ASSERT_EQ(cpp.size(), 21u);
  ASSERT_EQ(np.size(), 21u);
  double worst = 0.0;
  for (std::size_t k = 0; k < cpp.size(); ++k) {
    const double a = cpp[k].at("H").get<double>(), b = np[k].at("H").get<double>();
    worst = std::max(worst, std::abs(a - b) / std::abs(b));
    EXPECT_NEAR(a, b, 1e-9 * std::abs(b)) << "iteration " << k;
  }
  RecordProperty("worst_relative_H_difference", std::to_string(worst));
  // The boxes matter here: the same site without them covers differently.
  json open = json::parse(test::slurp(path));
  open["environment"].erase("obstacles");
  const std::string open_path =
      (test::scratch_dir("numpy_check") / (GetParam() + "_open.json")).string();
  std::ofstream(open_path) << open.dump();
  const json free = trajectory({PTZCOV_BIN, "simulate", open_path, "--iterations", "0"});
  EXPECT_GT(std::abs(free[0].at("H").get<double>() - cpp[0].at("H").get<double>()),
            1e-3 * cpp[0].at("H").get<double>());
}

INSTANTIATE_TEST_SUITE_P(Obstacles, NumpyCheck,
                         ::testing::Values("room2d_unlimited", "room2d_limited",
                                           "store3d_unlimited", "store3d_limited"));

}  // namespace
