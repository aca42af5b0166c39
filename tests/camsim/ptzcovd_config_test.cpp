// camsim's ptzcovd configuration for a scene with tags: the density without the tags' Gaussians,
// and a "tags" section the daemon's parser accepts and that finds the scene's tags.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptzcov/camsim/ptzcovd_config.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/daemon/tags_config.hpp"

namespace {

using nlohmann::json;
namespace camsim = ptzcov::camsim;
namespace daemon = ptzcov::daemon;

json demo_scene() {
  return json::parse(std::ifstream(PTZCOV_SOURCE_DIR "/config/demo-scene.json"));
}

json config_of(const json& scene) {
  return camsim::ptzcovd_config(camsim::parse_scene(scene), "127.0.0.1", 8081, {});
}

TEST(PtzcovdConfig, TheDemoRoomStartsFromItsBaseAndLooksForItsTwoTags) {
  const json config = config_of(demo_scene());
  EXPECT_EQ(config["density"], json::parse(R"({"base": 1.0, "gaussians": []})"));
  EXPECT_EQ(config["tags"], json::parse(R"({"families": ["tag36h11"], "size_m": 0.35,
      "density": {"weight": 10, "sigma": 0.8}, "scan": {"on_start": true}})"));
  const daemon::TagsConfig tags = daemon::parse_tags(config["tags"], "tags");
  EXPECT_EQ(tags.detector.families, std::vector<std::string>{"tag36h11"});
  EXPECT_EQ(tags.size_of("tag36h11", 0), 0.35);
  EXPECT_EQ(tags.size_of("tag36h11", 1), 0.35);
  EXPECT_EQ(tags.weight, 10.0);
  EXPECT_EQ(tags.sigma, 0.8);
  EXPECT_TRUE(tags.scan_on_start);
  // The rest is a configuration today's daemon accepts, with no Gaussian in its density.
  json rest = config;
  rest.erase("tags");
  const daemon::DaemonConfig parsed = daemon::parse_config(rest);
  EXPECT_EQ(parsed.density.base, 1.0);
  EXPECT_TRUE(parsed.density.gaussians.empty());
  EXPECT_EQ(parsed.cameras.size(), 3u);
}

TEST(PtzcovdConfig, TheComponentIsTheScenesGaussianAtATagElseThePapers) {
  json scene = demo_scene();
  // Tag 0 is at (2.6, 1.9, 0); a Gaussian 3 cm off counts as its, one 30 cm off does not.
  scene["density"]["gaussians"] = json::parse(R"([
      {"mean": [1.0, 1.0, 0.0], "sigma": 2.0, "weight": 99},
      {"mean": [2.62, 1.92, 0.0], "sigma": 0.5, "weight": 4},
      {"mean": [3.4, 4.7, 0.0], "sigma": 0.6, "weight": 7}])");
  json config = config_of(scene);
  EXPECT_EQ(config["tags"]["density"], json::parse(R"({"weight": 4, "sigma": 0.5})"));
  EXPECT_EQ(config["density"], json::parse(R"({"base": 1.0, "gaussians": []})"));
  EXPECT_EQ(daemon::parse_tags(config["tags"]).weight, 4.0);

  scene["density"]["gaussians"] = json::parse(R"([
      {"mean": [2.9, 1.9, 0.0], "sigma": 0.5, "weight": 4}])");
  EXPECT_EQ(config_of(scene)["tags"]["density"], json::parse(R"({"weight": 10, "sigma": 0.8})"));
  scene["density"]["gaussians"] = json::array();
  EXPECT_EQ(config_of(scene)["tags"]["density"], json::parse(R"({"weight": 10, "sigma": 0.8})"));
}

TEST(PtzcovdConfig, TagsOfDifferentSizesAreEachListed) {
  json scene = demo_scene();
  scene["density"]["base"] = 0.5;
  scene["tags"][1]["size_m"] = 0.2;
  // A second tag 0 (the daemon cannot tell it from the first): listed once, with the first's size.
  scene["tags"].push_back(json::parse(R"({"id": 0, "size_m": 0.5, "position": [1, 5, 0]})"));
  const json config = config_of(scene);
  EXPECT_EQ(config["density"], json::parse(R"({"base": 0.5, "gaussians": []})"));
  EXPECT_EQ(config["tags"]["size_m"], 0.2);
  EXPECT_EQ(config["tags"]["sizes"], json::parse(R"([
      {"family": "tag36h11", "id": 0, "size_m": 0.35},
      {"family": "tag36h11", "id": 1, "size_m": 0.2}])"));
  const daemon::TagsConfig tags = daemon::parse_tags(config["tags"]);
  EXPECT_EQ(tags.size_of("tag36h11", 0), 0.35);
  EXPECT_EQ(tags.size_of("tag36h11", 1), 0.2);
  EXPECT_EQ(tags.size_of("tag36h11", 5), 0.2);  // a tag the scene does not have: the smallest
}

TEST(PtzcovdConfig, ASceneWithoutTagsKeepsItsDensityAndHasNoTagsSection) {
  json scene = demo_scene();
  scene.erase("tags");
  const json config = config_of(scene);
  EXPECT_EQ(config["density"], scene["density"]);
  EXPECT_EQ(config["density"]["gaussians"].size(), 2u);
  EXPECT_FALSE(config.contains("tags"));
  EXPECT_EQ(daemon::parse_config(config).density.gaussians.size(), 2u);
  scene["tags"] = json::array();
  EXPECT_EQ(config_of(scene), config);
}

}  // namespace
