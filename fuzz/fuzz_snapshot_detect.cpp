// Fuzzes what a camera's snapshot goes through in the daemon: decoding under limits, detection,
// the tag's pose and its localisation through a calibration.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/image.hpp"
#include "ptzcov/vision/localise.hpp"

using namespace ptzcov;

namespace {

drivers::Calibration calibration() {
  drivers::Calibration cal;
  cal.position = {0.15, 3.25, 3.85};
  cal.pan = {-1, 1, -M_PI, M_PI};
  cal.tilt = {-1, 1, -M_PI / 2, 0};
  cal.zoom = drivers::default_zoom_table({28 * M_PI / 180, 2.5 * M_PI / 180, 12}, 0, 1);
  return cal;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static vision::Detector detector(vision::DetectorOptions{});
  static const drivers::Calibration cal = calibration();
  vision::DecodeLimits limits;
  limits.max_pixels = 1'000'000;  // the daemon's limits are larger; smaller keeps runs fast
  const auto image = vision::decode_gray(std::span(data, size), limits);
  if (!image.ok()) {
    if (!image.gray.empty() || image.error.empty()) __builtin_trap();
    return 0;
  }
  if (image.gray.cols != image.info.width || image.gray.rows != image.info.height) __builtin_trap();
  for (const auto& d : detector.detect(image.gray)) {
    for (const auto& c : d.corners) {
      if (!c.allFinite()) __builtin_trap();
    }
    const auto s = vision::locate(d, 0.35, cal, {0.0, -0.5, 0.3}, image.gray.cols, image.gray.rows);
    if (!(s.sigma_m >= 0.0)) __builtin_trap();
  }
  return 0;
}
