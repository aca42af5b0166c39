// The apriltag library at full resolution, one thread, as the render checks need it.
#include "tag_detector.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/imgproc.hpp>

namespace camsim_test {

Detector::Detector() : family_(tag36h11_create()), td_(apriltag_detector_create()) {
  apriltag_detector_add_family(td_, family_);
  td_->quad_decimate = 1.0f;
  td_->nthreads = 1;
}

Detector::~Detector() {
  apriltag_detector_destroy(td_);
  tag36h11_destroy(family_);
}

std::vector<Detection> Detector::detect(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
  zarray_t* found = apriltag_detector_detect(td_, &im);
  std::vector<Detection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    if (det->hamming == 0) out.push_back({det->id, {det->c[0], det->c[1]}});
  }
  apriltag_detections_destroy(found);
  return out;
}

}  // namespace camsim_test
