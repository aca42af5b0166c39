// The detector against the AprilRobotics reference detections (real photos), and the pose
// against the duckietown photos (plausible ranges, known rotations).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "fixture_detections.hpp"
#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/image.hpp"
#include "ptzcov/vision/tag_pose.hpp"

namespace {

namespace fs = std::filesystem;
using ptzcov::vision::Detection;
using ptzcov::vision::Detector;
using ptzcov::vision::DetectorOptions;

const fs::path kFixtures = fs::path(PTZCOV_SHARED_DIR) / "fixtures" / "apriltag";
constexpr double kCornerTolerancePx = 0.2;  // the issue's; upstream's own test uses 0.1

cv::Mat load_gray(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  auto image = ptzcov::vision::decode_gray(bytes);
  EXPECT_TRUE(image.ok()) << path << ": " << image.error;
  return image.gray;
}

std::vector<std::pair<int, std::array<Eigen::Vector2d, 4>>> as_pairs(
    const std::vector<Detection>& d) {
  std::vector<std::pair<int, std::array<Eigen::Vector2d, 4>>> out;
  for (const auto& x : d) out.emplace_back(x.id, x.corners);
  return out;
}

void expect_reference(const DetectorOptions& options, const std::string& suffix) {
  Detector detector(options);
  int images = 0;
  for (const auto& entry : fs::directory_iterator(kFixtures / "AprilRobotics-apriltag")) {
    if (entry.path().extension() != ".jpg") continue;
    ++images;
    const fs::path ref_path = fs::path(entry.path()).replace_extension(suffix);
    const auto reference = ptzcov::test::read_reference(ref_path.string());
    ASSERT_FALSE(reference.empty()) << ref_path;
    const auto found = detector.detect(load_gray(entry.path()));
    EXPECT_EQ(found.size(), reference.size()) << entry.path();
    const auto errors = ptzcov::test::corner_errors(reference, as_pairs(found));
    for (std::size_t i = 0; i < errors.size(); ++i) {
      EXPECT_LE(errors[i], kCornerTolerancePx) << entry.path() << " reference line " << i + 1;
    }
  }
  EXPECT_EQ(images, 3);
}

TEST(Detector, LibraryDefaultsReproduceTheReferenceCorners) {
  expect_reference(DetectorOptions{}, ".default-params.txt");
}

TEST(Detector, DecimationOneWithoutEdgeRefinementReproducesTheReferenceCorners) {
  DetectorOptions o;
  o.decimate = 1.0;
  o.refine_edges = false;
  expect_reference(o, ".txt");
}

TEST(Detector, TwoThreadsFindWhatOneFinds) {
  DetectorOptions one, two;
  two.threads = 2;
  const cv::Mat gray =
      load_gray(kFixtures / "AprilRobotics-apriltag" / "34085369442_304b6bafd9_c.jpg");
  const auto a = Detector(one).detect(gray);
  const auto b = Detector(two).detect(gray);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 5u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_LT((a[i].corners[k] - b[i].corners[k]).norm(), 1e-9);
  }
}

TEST(Detector, RejectsBadOptionsNamingTheField) {
  const auto message = [](DetectorOptions o) {
    try {
      Detector d(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  DetectorOptions o;
  o.families = {"tag99h1"};
  EXPECT_NE(message(o).find("families[0]: unknown AprilTag family 'tag99h1'"), std::string::npos);
  o = {};
  o.decimate = 0.5;
  EXPECT_NE(message(o).find("decimate"), std::string::npos);
  o = {};
  o.threads = 0;
  EXPECT_NE(message(o).find("threads"), std::string::npos);
  o = {};
  o.families = {"tag36h11", "tag36h11"};
  EXPECT_NE(message(o).find("given twice"), std::string::npos);
}

TEST(Detector, TinyAndBlankImagesHoldNoTags) {
  Detector d(DetectorOptions{});
  EXPECT_TRUE(d.detect(cv::Mat(1, 1, CV_8UC1, cv::Scalar(0))).empty());
  EXPECT_TRUE(d.detect(cv::Mat(7, 300, CV_8UC1, cv::Scalar(255))).empty());
  EXPECT_TRUE(d.detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))).empty());
  EXPECT_THROW(d.detect(cv::Mat(10, 10, CV_8UC3)), std::invalid_argument);
}

// Duckietown's robot camera, 6.5 cm tags on a table top: every tag decodes with a pose in front of
// the camera, from a decimetre to a few metres away (at 3 m such a tag spans 7 px, about the
// smallest the detector decodes), with a small object-space error.
TEST(TagPose, EveryDuckietownTagHasAPlausibleDistance) {
  const ptzcov::vision::Intrinsics k{338.563277422543, 338.939280638548, 336.45495347495824,
                                     230.486982216255};
  Detector detector(DetectorOptions{});
  int tags = 0;
  for (int n = 1; n <= 10; ++n) {
    char name[64];
    std::snprintf(name, sizeof name, "test_image_multiple_%02d.png", n);
    const auto found = detector.detect(load_gray(kFixtures / "duckietown-multi" / name));
    EXPECT_FALSE(found.empty()) << name;
    for (const auto& d : found) {
      const auto pose = ptzcov::vision::estimate_pose(d, k, 0.065);
      ++tags;
      EXPECT_GT(pose.t.z(), 0.05) << name << " id " << d.id;
      EXPECT_GT(pose.t.norm(), 0.08) << name << " id " << d.id;
      EXPECT_LT(pose.t.norm(), 3.0) << name << " id " << d.id;
      EXPECT_LT(pose.error, 1e-4) << name << " id " << d.id;
      EXPECT_NEAR(pose.R.determinant(), 1.0, 1e-9);
      EXPECT_LT((pose.R.transpose() * pose.R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    }
  }
  EXPECT_GE(tags, 20);
}

// One tag turned in place through -70..70 degrees; the fixture's yaw is
// atan2((R^T e_z).x, (R^T e_z).z) with p_cam = R p_tag + t. The tolerance is upstream's, 5
// degrees: the photos come from a very wide lens whose distortion the fixture's intrinsics do not
// model (measured: -1.4 to +2.0 degrees off for the negative angles, 3.3 to 4.5 under for the
// positive ones). The fitted slope of estimated against true yaw must be close to 1 as well.
TEST(TagPose, TheDuckietownTagsYawMatchesTheKnownAngle) {
  constexpr double kToleranceDeg = 5.0;
  const ptzcov::vision::Intrinsics k{329.8729619143081, 332.94611303946357, 528.0, 396.0};
  Detector detector(DetectorOptions{});
  double worst = 0.0;
  std::vector<std::pair<double, double>> yaws;  // (true, estimated)
  for (int deg = -70; deg <= 70; deg += 10) {
    const std::string name = "test_image_rotation_" + std::to_string(deg) + ".png";
    const auto found = detector.detect(load_gray(kFixtures / "duckietown-rotation" / name));
    ASSERT_EQ(found.size(), 1u) << name;
    EXPECT_EQ(found[0].id, 76);
    const auto pose = ptzcov::vision::estimate_pose(found[0], k, 0.065);
    const Eigen::Vector3d axis = pose.R.transpose() * Eigen::Vector3d::UnitZ();
    const double yaw = std::atan2(axis.x(), axis.z()) * 180.0 / std::numbers::pi;
    EXPECT_NEAR(yaw, deg, kToleranceDeg) << name;
    worst = std::max(worst, std::abs(yaw - deg));
    yaws.emplace_back(deg, yaw);
  }
  double mx = 0, my = 0;
  for (auto [x, y] : yaws) {
    mx += x / static_cast<double>(yaws.size());
    my += y / static_cast<double>(yaws.size());
  }
  double sxy = 0, sxx = 0;
  for (auto [x, y] : yaws) {
    sxy += (x - mx) * (y - my);
    sxx += (x - mx) * (x - mx);
  }
  EXPECT_NEAR(sxy / sxx, 1.0, 0.05) << "slope of estimated against true yaw";
  RecordProperty("worst_yaw_error_deg", std::to_string(worst));
  std::printf("worst yaw error: %.2f degrees, slope %.3f\n", worst, sxy / sxx);
}

}  // namespace
