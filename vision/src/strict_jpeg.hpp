// Strict JPEG decoding with libjpeg(-turbo): corrupt data fails the decode instead of yielding
// noise.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include <opencv2/core.hpp>

namespace ptzcov::vision::detail {

// Decodes `bytes` into `out`, already allocated at the header's size as CV_8UC1 (grayscale) or
// CV_8UC3 (BGR). libjpeg only warns about corrupt entropy-coded data and returns a picture of
// noise; here any such warning, like any error, returns false with `error` a one-line message
// ("corrupt jpeg: Corrupt JPEG data: bad Huffman code"). The header's EXIF orientation is not
// applied: the pixels are the sensor's, as the calibration models them.
bool decode_jpeg_strict(std::span<const std::uint8_t> bytes, cv::Mat& out, std::string& error);

}  // namespace ptzcov::vision::detail
