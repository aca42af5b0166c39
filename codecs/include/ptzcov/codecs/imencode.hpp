// cv::imencode for a program whose threads encode at the same time: the one way ptzcov encodes.
//
// OpenCV builds its codec registry on first use behind a function-local static whose fast path
// is a plain load in the uninstrumented library, so ThreadSanitizer sees no order between the
// thread that built it and one that reads it a moment later (CI saw cameras' first snapshots
// race so). Here the first encode runs behind a static guard of ptzcov's own, which every call
// passes: the registry is complete before any call reads it, and the order is one the sanitizer
// sees. It is inline so that the program has one guard, whichever library calls.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace ptzcov::codecs {

inline bool imencode(const std::string& ext, cv::InputArray image, std::vector<std::uint8_t>& out,
                     const std::vector<int>& params = {}) {
  static const bool registry_built = [] {
    std::vector<std::uint8_t> scratch;
    return cv::imencode(".png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)), scratch);
  }();
  (void)registry_built;
  return cv::imencode(ext, image, out, params);
}

}  // namespace ptzcov::codecs
