// vision::Detector at full resolution, one thread, as the render checks need it.
#include "tag_detector.hpp"

#include <opencv2/imgproc.hpp>

#include "ptzcov/vision/detector.hpp"

namespace camsim_test {

namespace {

ptzcov::vision::DetectorOptions full_resolution() {
  ptzcov::vision::DetectorOptions o;
  o.decimate = 1.0;
  return o;
}

}  // namespace

Detector::Detector() : detector_(std::make_unique<ptzcov::vision::Detector>(full_resolution())) {}

Detector::~Detector() = default;

std::vector<Detection> Detector::detect(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  std::vector<Detection> out;
  for (const auto& d : detector_->detect(gray)) {
    if (d.hamming == 0) out.push_back({d.id, d.center});
  }
  return out;
}

}  // namespace camsim_test
