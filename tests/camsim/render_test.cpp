// Renders the demo scene at its poses and checks the apriltag detector finds the tags where
// the calibration projects them.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "tag_detector.hpp"

namespace {

using camsim_test::Detection;
using camsim_test::Detector;
using ptzcov::camsim::Scene;
using ptzcov::camsim::SimCamera;
using ptzcov::drivers::NativePose;

constexpr double kDeg = std::numbers::pi / 180.0;

Scene demo() {
  return ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
}

// True when the whole tag (white border included) projects inside the image with a margin.
bool fully_visible(const SimCamera& cam, const NativePose& pose, const ptzcov::camsim::Tag& tag,
                   double& pixels_across) {
  const double h = 0.5 * tag.size * 10.0 / 8.0;
  double lo = 1e9, hi = -1e9;
  for (double sx : {-h, h}) {
    for (double sy : {-h, h}) {
      const auto p = ptzcov::camsim::project(
          cam, pose, tag.position + tag.rotation * Eigen::Vector3d(sx, sy, 0));
      if (!p || p->x() < 4 || p->y() < 20 || p->x() > cam.width - 4 || p->y() > cam.height - 4) {
        return false;
      }
      lo = std::min(lo, p->x());
      hi = std::max(hi, p->x());
    }
  }
  pixels_across = hi - lo;
  return true;
}

void save(const cv::Mat& image, const std::string& name) {
  const std::string dir = std::string(PTZCOV_TEST_OUTPUT) + "/camsim";
  std::filesystem::create_directories(dir);
  cv::imwrite(dir + "/" + name + ".png", image);
}

// Checks every fully visible tag is decoded at its projected centre; returns how many were.
int check_tags(const Scene& scene, const SimCamera& cam, const NativePose& pose,
               const std::string& name) {
  Detector detector;
  const cv::Mat image = ptzcov::camsim::render(scene, cam, pose);
  EXPECT_EQ(image.cols, cam.width);
  EXPECT_EQ(image.rows, cam.height);
  save(image, name);
  const auto found = detector.detect(image);
  int checked = 0;
  for (const auto& tag : scene.tags) {
    double across = 0.0;
    if (!fully_visible(cam, pose, tag, across) || across < 30.0) continue;
    const auto expected = ptzcov::camsim::project(cam, pose, tag.position);
    const Detection* hit = nullptr;
    for (const auto& d : found) {
      if (d.id == tag.id) hit = &d;
    }
    EXPECT_NE(hit, nullptr) << name << ": tag " << tag.id << " (" << across << " px) not decoded";
    if (hit == nullptr) continue;
    EXPECT_LT((hit->centre - *expected).norm(), 2.0)
        << name << ": tag " << tag.id << " at " << hit->centre.transpose() << ", projected "
        << expected->transpose();
    std::printf("%s: tag %d decoded %.3f px from its projection\n", name.c_str(), tag.id,
                (hit->centre - *expected).norm());
    ++checked;
  }
  for (const auto& d : found) {  // nothing decoded that the scene does not hold
    bool known = false;
    for (const auto& tag : scene.tags) known = known || tag.id == d.id;
    EXPECT_TRUE(known) << name << ": spurious tag " << d.id;
  }
  return checked;
}

TEST(Render, TagsDecodeWhereTheCalibrationProjectsThemAtTheScenePoses) {
  const Scene scene = demo();
  int checked = 0;
  for (const auto& cam : scene.cameras) {
    checked += check_tags(scene, cam, cam.initial, cam.id + "-initial");
  }
  EXPECT_GE(checked, 2);
}

TEST(Render, EachCameraAimedAtEachTagDecodesItAtItsProjection) {
  const Scene scene = demo();
  int checked = 0;
  for (const auto& cam : scene.cameras) {
    for (const auto& tag : scene.tags) {
      // Aim a little off the tag so the centre is not just the principal point.
      const Eigen::Vector3d aim = tag.position + Eigen::Vector3d(0.06, -0.04, 0.0);
      for (double alpha_deg : {7.0, 4.5}) {
        const NativePose pose =
            ptzcov::drivers::to_native(cam.cal, aim - cam.cal.position, alpha_deg * kDeg);
        const std::string name = cam.id + "-tag" + std::to_string(tag.id) + "-a" +
                                 std::to_string(static_cast<int>(alpha_deg * 10));
        checked += check_tags(scene, cam, pose, name);
      }
    }
  }
  EXPECT_GE(checked, 12);  // every camera decodes every tag at both zooms
}

TEST(Render, ProjectionOfTheViewDirectionIsThePrincipalPoint) {
  const Scene scene = demo();
  const auto& cam = scene.cameras[1];
  const auto m = ptzcov::drivers::to_model(cam.cal, cam.initial);
  const auto p = ptzcov::camsim::project(cam, cam.initial, cam.cal.position + 3.0 * m.v);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), cam.width / 2.0, 1e-9);
  EXPECT_NEAR(p->y(), cam.height / 2.0, 1e-9);
  // alpha is half the vertical angle of view: a ray at +alpha below the axis hits the bottom.
  const Eigen::Matrix3d r = ptzcov::drivers::optical_rotation(cam.cal, cam.initial);
  const Eigen::Vector3d down = r * Eigen::Vector3d(0, std::tan(m.alpha), 1);
  const auto bottom = ptzcov::camsim::project(cam, cam.initial, cam.cal.position + down);
  EXPECT_NEAR(bottom->y(), cam.height, 1e-9);
}

}  // namespace
