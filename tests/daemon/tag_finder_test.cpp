// The daemon's tag finder on camsim renders of the demo room: both tags found where they are,
// the paper's density components at them, a moved tag followed, bad snapshots an error only.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/daemon/tag_finder.hpp"

namespace {

using ptzcov::daemon::Look;
using ptzcov::daemon::TagFinder;

class TagFinderTest : public ::testing::Test {
 protected:
  TagFinderTest()
      : scene_(ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json")),
        config_(ptzcov::daemon::parse_tags(nlohmann::json{{"size_m", 0.35}})) {}

  // Camera i aimed at `target` at a 8 degree half angle, as a look at time_ms.
  Look look(std::size_t i, const Eigen::Vector3d& target, std::int64_t time_ms) const {
    const auto& cam = scene_.cameras[i];
    Look l;
    l.camera = cam.id;
    l.calibration = cam.cal;
    l.pose = ptzcov::drivers::to_native(cam.cal, (target - cam.cal.position).normalized(),
                                        8.0 * M_PI / 180.0);
    l.jpeg = ptzcov::camsim::encode_jpeg(ptzcov::camsim::render(scene_, cam, l.pose));
    l.time_ms = time_ms;
    return l;
  }

  ptzcov::camsim::Scene scene_;
  ptzcov::daemon::TagsConfig config_;
};

TEST_F(TagFinderTest, EveryCameraLookingAtEachTagPlacesBothWithinACentimetre) {
  TagFinder finder(config_);
  std::int64_t t = 1000;
  for (std::size_t i = 0; i < scene_.cameras.size(); ++i) {
    for (const auto& tag : scene_.tags) ASSERT_TRUE(finder.submit(look(i, tag.position, t += 100)));
  }
  finder.drain();
  const auto tags = finder.tags();
  ASSERT_EQ(tags.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(tags[k].id, scene_.tags[k].id);
    EXPECT_LT((tags[k].position - scene_.tags[k].position).norm(), 0.01) << "tag " << k;
    EXPECT_EQ(tags[k].seen_by.size(), 3u);
  }
  const auto components = finder.components(3);
  ASSERT_EQ(components.size(), 2u);
  EXPECT_EQ(components[0].weight, 10.0);
  EXPECT_EQ(components[0].sigma, 0.8);
  EXPECT_LT((components[1].mean - scene_.tags[1].position).norm(), 0.01);
  EXPECT_GE(finder.revision(), 2u);
  for (const auto& [camera, outcome] : finder.outcomes()) EXPECT_EQ(outcome.error, "") << camera;
}

TEST_F(TagFinderTest, ATagCarriedOneMetreIsFollowed) {
  TagFinder finder(config_);
  const Eigen::Vector3d start = scene_.tags[0].position;
  finder.submit(look(0, start, 1000));
  finder.drain();
  const auto before = finder.revision();
  scene_.tags[0].position += Eigen::Vector3d(0.0, 1.0, 0.0);
  finder.submit(look(1, scene_.tags[0].position, 2000));
  finder.drain();
  EXPECT_GT(finder.revision(), before);
  const auto tags = finder.tags();
  const auto it = std::find_if(tags.begin(), tags.end(), [](const auto& t) { return t.id == 0; });
  ASSERT_NE(it, tags.end());
  EXPECT_LT((it->position - scene_.tags[0].position).norm(), 0.01);
  EXPECT_EQ(it->seen_by, std::vector<std::string>{"cam2"});
}

TEST_F(TagFinderTest, BadSnapshotsAreTheCamerasErrorAndChangeNothing) {
  TagFinder finder(config_);
  const std::string html = "<html><body>Unauthorized</body></html>";
  std::vector<std::uint8_t> truncated = look(0, scene_.tags[0].position, 0).jpeg;
  truncated.resize(truncated.size() / 2);
  const std::vector<std::pair<std::vector<std::uint8_t>, std::string>> cases = {
      {std::vector<std::uint8_t>(html.begin(), html.end()), "snapshot: not a JPEG or PNG image"},
      {truncated, "snapshot: truncated jpeg"},
      {{}, "snapshot: empty image"},
  };
  for (const auto& [bytes, expected] : cases) {
    Look l = look(0, scene_.tags[0].position, 1000);
    l.jpeg = bytes;
    finder.submit(std::move(l));
    finder.drain();
    EXPECT_NE(finder.outcomes().at("cam1").error.find(expected), std::string::npos)
        << finder.outcomes().at("cam1").error;
    EXPECT_TRUE(finder.tags().empty());
  }
  EXPECT_EQ(finder.revision(), 0u);
}

TEST_F(TagFinderTest, AFullQueueDropsLooksInsteadOfGrowing) {
  TagFinder finder(config_);
  const Look l = look(0, scene_.tags[0].position, 1000);
  int refused = 0;
  for (int i = 0; i < 100; ++i) refused += finder.submit(l) ? 0 : 1;
  EXPECT_GT(refused, 0);
  EXPECT_EQ(finder.dropped(), refused);
  finder.drain();
  EXPECT_EQ(finder.tags().size(), 1u);
}

}  // namespace
