// Localisation on camsim's rendered snapshots of tags at known poses: a seeded sweep of cameras,
// zooms, tag positions and where in the image the tag falls, through JPEG as the cameras send it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/image.hpp"
#include "ptzcov/vision/localise.hpp"

namespace {

using ptzcov::camsim::Scene;
using ptzcov::drivers::NativePose;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Case {
  double error_m;
  double sigma_m;
};

// One tag per render; the camera points near the tag with the tag `off` (fraction of the half
// angle) off the optical axis and a zoom at which the tag spans about `pixels` pixels.
std::vector<Case> sweep(int renders, unsigned seed) {
  Scene scene = ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ptzcov::vision::Detector detector(ptzcov::vision::DetectorOptions{});
  std::vector<Case> cases;
  for (int n = 0; n < renders; ++n) {
    const auto& cam = scene.cameras[static_cast<std::size_t>(n) % scene.cameras.size()];
    ptzcov::camsim::Tag tag;
    tag.id = n % 20;
    tag.size = 0.35;
    tag.position = {0.6 + 3.9 * u(rng), 0.6 + 5.3 * u(rng), 0.0};
    tag.rotation = ptzcov::drivers::rotation_ypr(2 * std::numbers::pi * u(rng), 0, 0);
    scene.tags = {tag};
    const Eigen::Vector3d to_tag = tag.position - cam.cal.position;
    const double distance = to_tag.norm();
    const double pixels = 40.0 + 80.0 * u(rng);
    const double f = pixels * distance / tag.size;
    const double alpha = std::clamp(std::atan(0.5 * cam.height / f), cam.cal.zoom.alpha_lo(),
                                    cam.cal.zoom.alpha_hi());
    // Tilt the view off the tag by up to 60 % of the half angle, in a random image direction.
    const Eigen::Vector3d axis = to_tag.normalized();
    Eigen::Vector3d side = axis.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d up = side.cross(axis);
    const double off = 0.6 * alpha * u(rng), phi = 2 * std::numbers::pi * u(rng);
    const Eigen::Vector3d v =
        (axis * std::cos(off) + std::sin(off) * (std::cos(phi) * side + std::sin(phi) * up))
            .normalized();
    const NativePose pose = ptzcov::drivers::to_native(cam.cal, v, alpha);
    const auto jpeg = ptzcov::camsim::encode_jpeg(ptzcov::camsim::render(scene, cam, pose));
    const auto image = ptzcov::vision::decode_gray(jpeg);
    EXPECT_TRUE(image.ok()) << image.error;
    const auto found = detector.detect(image.gray);
    const auto it = std::find_if(found.begin(), found.end(),
                                 [&](const auto& d) { return d.id == tag.id && d.hamming == 0; });
    if (it == found.end()) {
      ADD_FAILURE() << "render " << n << ": tag " << tag.id << " not found (camera " << cam.id
                    << ", " << distance << " m, alpha " << alpha / kDeg << " deg)";
      continue;
    }
    const auto s =
        ptzcov::vision::locate(*it, tag.size, cam.cal, pose, image.gray.cols, image.gray.rows);
    cases.push_back({(s.position - tag.position).norm(), s.sigma_m});
  }
  return cases;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::round(q * static_cast<double>(v.size() - 1)))];
}

TEST(Localise, DemoRoomSnapshotsLocateTagsWithinTheGoals) {
  const auto cases = sweep(60, 2026);
  ASSERT_GE(cases.size(), 58u);
  std::vector<double> errors, ratios;
  for (const auto& c : cases) {
    errors.push_back(c.error_m);
    ratios.push_back(c.error_m / c.sigma_m);
  }
  const double median = quantile(errors, 0.5), p95 = quantile(errors, 0.95),
               worst = quantile(errors, 1.0);
  std::printf(
      "localisation error over %zu renders: median %.4f m, p95 %.4f m, worst %.4f m; "
      "error/sigma median %.2f, worst %.2f\n",
      cases.size(), median, p95, worst, quantile(ratios, 0.5), quantile(ratios, 1.0));
  EXPECT_LT(median, 0.03);
  EXPECT_LT(worst, 0.10);
  // The predicted sigma is an honest scale for fusion: errors mostly within a few sigma.
  EXPECT_LT(quantile(ratios, 0.5), 2.0);
  EXPECT_LT(quantile(ratios, 0.95), 5.0);
}

TEST(Localise, IntrinsicsFollowTheZoomAndTheSnapshotsOwnSize) {
  const Scene scene = ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
  const auto& cal = scene.cameras[0].cal;
  for (double zoom : {0.0, 0.3, 1.0}) {
    const double alpha = cal.zoom.to_alpha(zoom);
    for (auto [w, h] : {std::pair{640, 360}, std::pair{1920, 1080}}) {
      const auto k = ptzcov::vision::intrinsics_at(cal, zoom, w, h);
      EXPECT_NEAR(std::atan(0.5 * h / k.fy), alpha, 1e-12);
      EXPECT_EQ(k.fx, k.fy);
      EXPECT_EQ(k.cx, 0.5 * w);
      EXPECT_EQ(k.cy, 0.5 * h);
    }
  }
  EXPECT_THROW(ptzcov::vision::intrinsics_at(cal, 0.0, 0, 360), std::invalid_argument);
}

}  // namespace
