// AprilTag detector: a grayscale image to the tags in it, with the library's corners and quality.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace ptzcov::vision {

// The library's knobs, with its defaults. Pixel coordinates follow the library: pixel (i, j)
// covers [i, i+1) x [j, j+1), so the image's top-left corner is (0, 0).
struct DetectorOptions {
  std::vector<std::string> families = {"tag36h11"};
  double decimate = 2.0;  // quad_decimate: >= 1; faster, shorter range
  double sigma = 0.0;     // quad_sigma: Gaussian blur before quad detection, >= 0
  bool refine_edges = true;
  double decode_sharpening = 0.25;
  int threads = 1;      // the library's own worker threads, 1..64
  int max_hamming = 2;  // bit errors corrected, 0..3 (more costs memory)

  bool operator==(const DetectorOptions&) const = default;
};

// "field: reason" for the first bad option, empty when valid.
std::string validate(const DetectorOptions& options);

struct Detection {
  std::string family;
  int id = 0;
  int hamming = 0;
  double decision_margin = 0.0;
  std::array<Eigen::Vector2d, 4> corners;  // the library's order: counter-clockwise in the image
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();  // tag (-1..1) -> pixels

  // Mean edge length in pixels: how large the tag appears.
  double apparent_size() const;
};

// Holds the library's detector and its families. Not reentrant: one per thread.
class Detector {
 public:
  explicit Detector(const DetectorOptions& options);  // std::invalid_argument on bad options
  ~Detector();
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  // gray: CV_8UC1 (std::invalid_argument otherwise). Sorted by (family, id, first corner).
  std::vector<Detection> detect(const cv::Mat& gray);

  const DetectorOptions& options() const noexcept { return options_; }

 private:
  struct Impl;
  DetectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptzcov::vision
