// Annotated snapshots on a real photo: the outline in the camera's colour where the detector put
// the tag's edges, the tag's inside left alone, the size kept, and bad input refused.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "ptzcov/vision/annotate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ptzcov::vision;
using Bytes = std::vector<std::uint8_t>;

const fs::path kPhotos =
    fs::path(PTZCOV_SHARED_DIR) / "fixtures" / "apriltag" / "AprilRobotics-apriltag";
// The photo with the largest tags (about 45 px): room inside each for the checks below.
const fs::path kPhoto = kPhotos / "34139872896_defdb2f8d9_c.jpg";

Bytes read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), {});
}

cv::Mat decode_bgr(const Bytes& bytes) {
  return cv::imdecode(
      cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<std::uint8_t*>(bytes.data())),
      cv::IMREAD_COLOR);
}

std::vector<Detection> detect(const Bytes& bytes) {
  const DecodedImage gray = decode_gray(bytes);
  EXPECT_TRUE(gray.ok()) << gray.error;
  return Detector(DetectorOptions{}).detect(gray.gray);
}

double distance(const cv::Vec3b& bgr, Rgb c) {
  return std::hypot(bgr[2] - c.r, bgr[1] - c.g, bgr[0] - c.b);
}

// The pixel nearest the detector's point p (its pixel (i, j) covers [i, i+1)).
cv::Point pixel(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y()))};
}

// Of the 3x3 pixels around p, the distance of the one closest to colour c.
double nearest_to(const cv::Mat& image, const Eigen::Vector2d& p, Rgb c) {
  double best = std::numeric_limits<double>::infinity();
  const cv::Point q = pixel(p);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx)
      best = std::min(best, distance(image.at<cv::Vec3b>(q.y + dy, q.x + dx), c));
  }
  return best;
}

// Mean absolute difference over the 3x3 pixels around p, all channels.
double patch_difference(const cv::Mat& a, const cv::Mat& b, const Eigen::Vector2d& p) {
  const cv::Point q = pixel(p);
  const cv::Rect patch(q.x - 1, q.y - 1, 3, 3);
  return cv::norm(a(patch), b(patch), cv::NORM_L1) / (9.0 * 3.0);
}

std::string thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(Annotate, OutlinesEachTagInTheCameraColourAndLeavesItsInsideAlone) {
  const Bytes photo = read_bytes(kPhoto);
  const cv::Mat input = decode_bgr(photo);
  const auto found = detect(photo);
  ASSERT_GE(found.size(), 3u);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const Detection& tag = found[i];
    if (tag.apparent_size() < 30.0) continue;
    ++checked;
    AnnotateOptions options;
    options.colour = camera_colour(i);
    const AnnotatedImage out = annotate(photo, std::span(&tag, 1), options);
    ASSERT_TRUE(out.ok()) << out.error;
    const cv::Mat drawn = decode_bgr(out.jpeg);
    ASSERT_EQ(drawn.size(), input.size());
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector2d& a = tag.corners[k];
      const Eigen::Vector2d& b = tag.corners[(k + 1) % 4];
      for (double t : {0.25, 0.5, 0.75}) {
        const Eigen::Vector2d p = a + t * (b - a);
        const std::string where = "tag " + std::to_string(tag.id) + " edge " + std::to_string(k) +
                                  " at " + std::to_string(t);
        // The photo was not that colour there (a black-and-white tag's edge): the check can fail.
        EXPECT_GT(nearest_to(input, p, options.colour), 70.0) << where;
        EXPECT_LT(nearest_to(drawn, p, options.colour), 40.0) << where;
      }
      // Half way from the centre to a corner: inside the tag, clear of the outline and the dot.
      const Eigen::Vector2d inside = tag.center + 0.5 * (a - tag.center);
      EXPECT_LT(patch_difference(input, drawn, inside), 12.0)
          << "tag " << tag.id << " corner " << k;
    }
  }
  EXPECT_GE(checked, 3u);
}

TEST(Annotate, AllTagsAtOnceDrawOnEachAndKeepTheSize) {
  const Bytes photo = read_bytes(kPhoto);
  const cv::Mat input = decode_bgr(photo);
  const auto found = detect(photo);
  AnnotateOptions options;
  options.colour = camera_colour(1);
  const AnnotatedImage out = annotate(photo, found, options);
  ASSERT_TRUE(out.ok()) << out.error;
  EXPECT_STREQ(out.info.format, "jpeg");
  EXPECT_EQ(out.info.width, 799);
  EXPECT_EQ(out.info.height, 533);
  const cv::Mat drawn = decode_bgr(out.jpeg);
  ASSERT_EQ(drawn.size(), input.size());
  // For a look: the paper's Fig. 5 (right) on a real photo.
  fs::create_directories(fs::path(PTZCOV_TEST_OUTPUT) / "vision");
  std::ofstream(fs::path(PTZCOV_TEST_OUTPUT) / "vision" / "annotated.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(out.jpeg.data()), std::streamsize(out.jpeg.size()));
  for (const Detection& tag : found) {
    const Eigen::Vector2d corner = tag.corners[0];
    EXPECT_LT(nearest_to(drawn, corner, options.colour), 60.0) << "tag " << tag.id;
    // The dot at the centre.
    EXPECT_LT(distance(drawn.at<cv::Vec3b>(pixel(tag.center)), options.colour), 45.0)
        << "tag " << tag.id;
  }
}

TEST(Annotate, NoDetectionsGiveTheSamePictureReencoded) {
  for (const fs::path& path :
       {kPhoto, kPhotos.parent_path() / "duckietown-multi" / "test_image_multiple_01.png"}) {
    const Bytes photo = read_bytes(path);
    const cv::Mat input = decode_bgr(photo);
    const AnnotatedImage out = annotate(photo, {}, AnnotateOptions{});
    ASSERT_TRUE(out.ok()) << path << ": " << out.error;
    ASSERT_GE(out.jpeg.size(), 3u);
    EXPECT_EQ(out.jpeg[0], 0xFF);  // a JPEG whatever came in
    EXPECT_EQ(out.jpeg[1], 0xD8);
    const cv::Mat drawn = decode_bgr(out.jpeg);
    ASSERT_EQ(drawn.size(), input.size()) << path;
    const double mean_abs = cv::norm(input, drawn, cv::NORM_L1) / double(input.total() * 3);
    EXPECT_LT(mean_abs, 3.0) << path;  // 1.5 measured at quality 85
    EXPECT_GT(mean_abs, 0.0) << path << ": re-encoding a JPEG loses something";
  }
}

TEST(Annotate, AnImageThatCannotBeDecodedIsAnError) {
  const Bytes photo = read_bytes(kPhoto);
  const auto found = detect(photo);
  ASSERT_FALSE(found.empty());
  const auto error_of = [&](const Bytes& bytes, const AnnotateOptions& options = {}) {
    const AnnotatedImage out = annotate(bytes, found, options);
    EXPECT_TRUE(out.jpeg.empty());
    return out.error;
  };
  EXPECT_EQ(error_of(Bytes(photo.begin(), photo.begin() + std::ptrdiff_t(photo.size() / 2))),
            "truncated jpeg: no end-of-image marker");
  const std::string html = "<!DOCTYPE html><html><body>Login required</body></html>";
  EXPECT_EQ(error_of(Bytes(html.begin(), html.end())), "not a JPEG or PNG image");
  EXPECT_EQ(error_of({}), "empty image (0 bytes)");
  AnnotateOptions small;
  small.limits.max_width = 640;  // the header's 799 px is refused before any pixel is decoded
  EXPECT_EQ(error_of(photo, small),
            "jpeg image of 799x533 exceeds the limits (640x8192, 40000000 pixels)");
}

TEST(Annotate, BadOptionsThrowNamingTheField) {
  const Bytes photo = read_bytes(kPhoto);
  const auto with = [&](auto edit) {
    AnnotateOptions o;
    edit(o);
    return thrown([&] { annotate(photo, {}, o); });
  };
  EXPECT_EQ(with([](AnnotateOptions& o) { o.jpeg_quality = 0; }),
            "jpeg_quality: must be in 1..100");
  EXPECT_EQ(with([](AnnotateOptions& o) { o.jpeg_quality = 101; }),
            "jpeg_quality: must be in 1..100");
  EXPECT_EQ(with([](AnnotateOptions& o) { o.limits.max_bytes = 0; }),
            "limits.max_bytes: must be > 0");
  EXPECT_EQ(with([](AnnotateOptions& o) { o.limits.max_width = 0; }),
            "limits.max_width: must be > 0");
  EXPECT_EQ(with([](AnnotateOptions& o) { o.limits.max_height = -1; }),
            "limits.max_height: must be > 0");
  EXPECT_EQ(with([](AnnotateOptions& o) { o.limits.max_pixels = 0; }),
            "limits.max_pixels: must be > 0");
  for (int q : {1, 100}) {
    AnnotateOptions o;
    o.jpeg_quality = q;
    EXPECT_TRUE(annotate(photo, {}, o).ok()) << q;
  }
  // A detection with a non-finite coordinate, even on an image that would not decode.
  std::vector<Detection> tags(2);
  tags[1].corners[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown([&] { annotate(photo, tags, {}); }), "detections[1].corners[2]: not finite");
  tags[1].corners[2].y() = 0.0;
  tags[0].center.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(thrown([&] { annotate(Bytes{}, tags, {}); }), "detections[0].center: not finite");
  // Far outside the picture is drawn (clipped), not refused.
  tags[0].center.x() = 1e300;
  tags[1].corners[0] = {-1e12, 5e11};
  EXPECT_TRUE(annotate(photo, tags, {}).ok());
}

}  // namespace
