// The tag book's rules: fusion across cameras, a moved tag followed, a tag forgotten only after
// looks that should have seen it, a hidden tag kept. Views are the demo room's cameras.
#include <gtest/gtest.h>

#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/vision/tag_book.hpp"

namespace {

using ptzcov::vision::Sighting;
using ptzcov::vision::TagBook;
using ptzcov::vision::View;

class TagBookTest : public ::testing::Test {
 protected:
  TagBookTest() : scene_(ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json")) {}

  // Camera i looking at `target` with a 10 degree half angle.
  View view(std::size_t i, const Eigen::Vector3d& target) const {
    const auto& cam = scene_.cameras[i];
    View v{cam.cal, {}, cam.width, cam.height};
    v.pose = ptzcov::drivers::to_native(cam.cal, (target - cam.cal.position).normalized(),
                                        10.0 * M_PI / 180.0);
    return v;
  }

  static Sighting sighting(int id, const Eigen::Vector3d& p, double sigma = 0.01) {
    Sighting s;
    s.family = "tag36h11";
    s.id = id;
    s.size_m = 0.35;
    s.position = p;
    s.sigma_m = sigma;
    return s;
  }

  ptzcov::camsim::Scene scene_;
};

TEST_F(TagBookTest, SightingsOfOneTagByTwoCamerasAreFused) {
  TagBook book;
  const Eigen::Vector3d a(2.6, 1.9, 0.0);
  EXPECT_TRUE(
      book.observe("cam1", 1000, view(0, a), {sighting(0, a + Eigen::Vector3d(0.01, 0, 0))}));
  EXPECT_FALSE(
      book.observe("cam2", 1100, view(1, a), {sighting(0, a - Eigen::Vector3d(0.01, 0, 0), 0.02)}));
  const auto tags = book.tags();
  ASSERT_EQ(tags.size(), 1u);
  // Inverse-variance mean: (0.01 / 1e-4 - 0.01 / 4e-4) / (1 / 1e-4 + 1 / 4e-4) = 0.006.
  EXPECT_NEAR(tags[0].position.x() - a.x(), 0.006, 1e-12);
  EXPECT_EQ(tags[0].seen_by, (std::vector<std::string>{"cam1", "cam2"}));
  EXPECT_EQ(tags[0].last_seen_ms, 1100);
  EXPECT_NEAR(tags[0].uncertainty_m, 1.0 / std::sqrt(1e4 + 2.5e3), 1e-12);
}

TEST_F(TagBookTest, ATagSeenOneMetreAwayMovesThereAtOnce) {
  TagBook book;
  const Eigen::Vector3d a(2.6, 1.9, 0.0), b(2.6, 2.9, 0.0);
  book.observe("cam1", 1000, view(0, a), {sighting(0, a)});
  book.observe("cam2", 1000, view(1, a), {sighting(0, a)});
  EXPECT_TRUE(book.observe("cam2", 5000, view(1, b), {sighting(0, b)}));
  const auto tags = book.tags();
  ASSERT_EQ(tags.size(), 1u);
  EXPECT_LT((tags[0].position - b).norm(), 1e-12);
  EXPECT_EQ(tags[0].seen_by, std::vector<std::string>{"cam2"});
}

TEST_F(TagBookTest, ATagIsForgottenOnlyAfterLooksThatShouldHaveSeenIt) {
  ptzcov::vision::TagBookOptions options;
  options.forget_after_s = 10.0;
  TagBook book(options);
  const Eigen::Vector3d a(2.6, 1.9, 0.0);
  book.observe("cam1", 0, view(0, a), {sighting(0, a)});
  ASSERT_TRUE(view(0, a).should_see(a, 0.35, options.min_tag_pixels));
  EXPECT_FALSE(book.observe("cam1", 2000, view(0, a), {}));  // missed since 2 s
  EXPECT_EQ(book.tags().at(0).missed_since_ms, 2000);
  EXPECT_FALSE(book.observe("cam1", 11000, view(0, a), {}));
  EXPECT_EQ(book.tags().size(), 1u);
  EXPECT_TRUE(book.observe("cam1", 12000, view(0, a), {}));
  EXPECT_TRUE(book.tags().empty());
}

TEST_F(TagBookTest, ASightingResetsTheMissTimer) {
  ptzcov::vision::TagBookOptions options;
  options.forget_after_s = 10.0;
  TagBook book(options);
  const Eigen::Vector3d a(2.6, 1.9, 0.0);
  book.observe("cam1", 0, view(0, a), {sighting(0, a)});
  book.observe("cam1", 1000, view(0, a), {});
  book.observe("cam2", 9000, view(1, a), {sighting(0, a)});
  EXPECT_EQ(book.tags().at(0).missed_since_ms, -1);
  EXPECT_FALSE(book.expire(20000));
  EXPECT_EQ(book.tags().size(), 1u);
}

TEST_F(TagBookTest, ATagNoCameraLooksAtIsNeverForgotten) {
  ptzcov::vision::TagBookOptions options;
  options.forget_after_s = 1.0;
  TagBook book(options);
  const Eigen::Vector3d a(2.6, 1.9, 0.0), elsewhere(4.5, 6.0, 0.0);
  book.observe("cam1", 0, view(0, a), {sighting(0, a)});
  ASSERT_FALSE(view(2, elsewhere).should_see(a, 0.35, options.min_tag_pixels));
  for (std::int64_t t = 1000; t <= 60000; t += 1000)
    book.observe("cam3", t, view(2, elsewhere), {});
  ASSERT_EQ(book.tags().size(), 1u);
  EXPECT_EQ(book.tags()[0].missed_since_ms, -1);
}

// A shelf between the camera and the tag: the looks that cannot see it are no misses, and the
// tag stays; the same looks without the shelf forget it.
TEST_F(TagBookTest, ATagBehindABoxIsNotMissedByTheCameraItIsHiddenFrom) {
  ptzcov::vision::TagBookOptions options;
  options.forget_after_s = 5.0;
  const Eigen::Vector3d a(2.6, 1.9, 0.0);
  View open = view(0, a);
  View shelved = open;
  const Eigen::Vector3d mid = 0.5 * (open.calibration.position + a);
  shelved.obstacles = {{Eigen::Vector3d(mid.x() - 0.2, mid.y() - 0.2, 0.0),
                        Eigen::Vector3d(mid.x() + 0.2, mid.y() + 0.2, mid.z() + 0.3)}};
  ASSERT_TRUE(open.should_see(a, 0.35, options.min_tag_pixels));
  EXPECT_FALSE(shelved.should_see(a, 0.35, options.min_tag_pixels));
  // A tag lying on a box's top face stays in sight of a camera above it.
  View on_top = open;
  on_top.obstacles = {
      {Eigen::Vector3d(a.x() - 0.5, a.y() - 0.5, -1.0), a + Eigen::Vector3d(0.5, 0.5, 0.0)}};
  EXPECT_TRUE(on_top.should_see(a, 0.35, options.min_tag_pixels));
  for (const View* v : {&shelved, &open}) {
    TagBook book(options);
    book.observe("cam1", 0, *v, {sighting(0, a)});
    for (std::int64_t t = 1000; t <= 20000; t += 1000) book.observe("cam1", t, *v, {});
    EXPECT_EQ(book.tags().size(), v == &shelved ? 1u : 0u);
  }
}

TEST_F(TagBookTest, ShouldSeeNeedsTheWholeTagInsideAtADecodableSize) {
  const Eigen::Vector3d a(2.6, 1.9, 0.0);
  const View v = view(0, a);
  EXPECT_TRUE(v.should_see(a, 0.35, 20));
  EXPECT_FALSE(v.should_see(a, 0.35, 2000));  // too small to decode
  // A point just inside the image's edge: the tag would be cut.
  const auto k = v.intrinsics();
  const Eigen::Matrix3d optical = ptzcov::drivers::optical_rotation(v.calibration, v.pose);
  const double depth = (optical.transpose() * (a - v.calibration.position)).z();
  const Eigen::Vector3d near_edge =
      v.calibration.position +
      optical * Eigen::Vector3d((v.width / 2.0 - 3.0) / k.fx * depth, 0, depth);
  ASSERT_NEAR(v.project(near_edge)->x(), v.width - 3.0, 1e-6);
  EXPECT_FALSE(v.should_see(near_edge, 0.35, 20));
}

}  // namespace

namespace {

TEST_F(TagBookTest, AnOlderLookArrivingLateDoesNotUndoANewerOne) {
  TagBook book;
  const Eigen::Vector3d a(2.6, 1.9, 0.0), b(2.6, 2.9, 0.0);
  book.observe("cam1", 5000, view(0, b), {sighting(0, b)});
  book.observe("cam1", 1000, view(0, a), {sighting(0, a)});  // taken earlier, detected later
  ASSERT_EQ(book.tags().size(), 1u);
  EXPECT_LT((book.tags()[0].position - b).norm(), 1e-12);
  EXPECT_EQ(book.tags()[0].last_seen_ms, 5000);
}

}  // namespace
