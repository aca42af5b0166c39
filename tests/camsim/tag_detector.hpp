// A tag36h11 detector over BGR images for the camsim tests: ids and centres of exact decodes.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace ptzcov::vision {
class Detector;
}

namespace camsim_test {

struct Detection {
  int id;
  Eigen::Vector2d centre;  // pixels, continuous (pixel (i, j) covers [i, i+1) x [j, j+1))
};

class Detector {
 public:
  Detector();
  ~Detector();
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  // Detections with no corrected bit only, so a near miss is not taken for another tag.
  std::vector<Detection> detect(const cv::Mat& bgr);

 private:
  std::unique_ptr<ptzcov::vision::Detector> detector_;
};

}  // namespace camsim_test
