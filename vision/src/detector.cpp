// Wraps apriltag_detector_t; the image is handed over without a copy.
#include "ptzcov/vision/detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include <apriltag/apriltag.h>

#include "ptzcov/vision/families.hpp"

namespace ptzcov::vision {

std::string validate(const DetectorOptions& o) {
  if (o.families.empty()) return "families: must name at least one family";
  for (std::size_t i = 0; i < o.families.size(); ++i) {
    if (!is_family(o.families[i])) {
      return "families[" + std::to_string(i) + "]: unknown AprilTag family '" + o.families[i] + "'";
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (o.families[j] == o.families[i]) {
        return "families[" + std::to_string(i) + "]: '" + o.families[i] + "' given twice";
      }
    }
  }
  if (!(o.decimate >= 1.0 && o.decimate <= 16.0)) return "decimate: must be in [1, 16]";
  if (!(o.sigma >= 0.0 && o.sigma <= 10.0)) return "sigma: must be in [0, 10]";
  if (!(o.decode_sharpening >= 0.0 && o.decode_sharpening <= 10.0)) {
    return "decode_sharpening: must be in [0, 10]";
  }
  if (o.threads < 1 || o.threads > 64) return "threads: must be in 1..64";
  if (o.max_hamming < 0 || o.max_hamming > 3) return "max_hamming: must be in 0..3";
  return {};
}

double Detection::apparent_size() const {
  double sum = 0.0;
  for (std::size_t i = 0; i < 4; ++i) sum += (corners[(i + 1) % 4] - corners[i]).norm();
  return sum / 4.0;
}

struct Detector::Impl {
  apriltag_detector_t* td = nullptr;
  std::vector<std::unique_ptr<Family>> families;
  ~Impl() {
    if (td != nullptr) apriltag_detector_destroy(td);  // before the families it refers to
  }
};

Detector::Detector(const DetectorOptions& options) : options_(options), impl_(new Impl) {
  if (const std::string e = validate(options); !e.empty()) throw std::invalid_argument(e);
  impl_->td = apriltag_detector_create();
  if (impl_->td == nullptr) throw std::runtime_error("apriltag_detector_create failed");
  apriltag_detector_t* td = impl_->td;
  td->quad_decimate = static_cast<float>(options.decimate);
  td->quad_sigma = static_cast<float>(options.sigma);
  td->refine_edges = options.refine_edges;
  td->decode_sharpening = options.decode_sharpening;
  td->nthreads = options.threads;
  for (const auto& name : options.families) {
    impl_->families.push_back(std::make_unique<Family>(name));
    apriltag_detector_add_family_bits(td, impl_->families.back()->get(), options.max_hamming);
  }
}

Detector::~Detector() = default;

std::vector<Detection> Detector::detect(const cv::Mat& gray) {
  if (gray.type() != CV_8UC1) throw std::invalid_argument("image: must be 8-bit grayscale");
  std::vector<Detection> out;
  // The library's quad search needs a few pixels to work with; smaller images hold no tag.
  if (gray.cols < 8 || gray.rows < 8) return out;
  image_u8_t im{gray.cols, gray.rows, static_cast<std::int32_t>(gray.step[0]),
                const_cast<std::uint8_t*>(gray.ptr<std::uint8_t>(0))};
  zarray_t* found = apriltag_detector_detect(impl_->td, &im);
  if (found == nullptr) return out;
  out.reserve(static_cast<std::size_t>(zarray_size(found)));
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    Detection d;
    d.family = det->family->name;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decision_margin = static_cast<double>(det->decision_margin);
    for (std::size_t k = 0; k < 4; ++k) d.corners[k] = {det->p[k][0], det->p[k][1]};
    d.center = {det->c[0], det->c[1]};
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned c = 0; c < 3; ++c) d.homography(r, c) = MATD_EL(det->H, r, c);
    }
    out.push_back(std::move(d));
  }
  apriltag_detections_destroy(found);
  std::sort(out.begin(), out.end(), [](const Detection& a, const Detection& b) {
    return std::tie(a.family, a.id, a.corners[0].x(), a.corners[0].y()) <
           std::tie(b.family, b.id, b.corners[0].x(), b.corners[0].y());
  });
  return out;
}

}  // namespace ptzcov::vision
