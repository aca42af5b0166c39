// Snapshot decoding: camera bytes to an 8-bit grayscale (or colour) image, refusing what is not a
// JPEG or PNG of sane size before any pixel is decoded, and a JPEG whose data is corrupt.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include <opencv2/core.hpp>

namespace ptzcov::vision {

// A camera's answer is untrusted: the header's dimensions are checked before decoding, so that a
// small file announcing a huge image (a decompression bomb) costs nothing.
struct DecodeLimits {
  std::size_t max_bytes = 32u << 20;
  int max_width = 8192;
  int max_height = 8192;
  std::int64_t max_pixels = 40'000'000;
};

struct ImageInfo {
  const char* format = "";  // "jpeg" or "png"
  int width = 0;
  int height = 0;
};

struct DecodedImage {
  cv::Mat gray;  // CV_8UC1, empty on error
  ImageInfo info;
  std::string error;  // one line naming the problem, empty on success
  bool ok() const noexcept { return error.empty(); }
};

// Format and dimensions from the header alone (JPEG SOFn, PNG IHDR); error names what is wrong.
bool read_image_info(std::span<const std::uint8_t> bytes, ImageInfo& info, std::string& error);

DecodedImage decode_gray(std::span<const std::uint8_t> bytes, const DecodeLimits& limits = {});

// decode_gray's checks, then the decode with `flags` (cv::IMREAD_GRAYSCALE, or cv::IMREAD_COLOR
// for 8-bit BGR). Empty on error, with `error` naming the problem; `info` is the header's.
// JPEGs are decoded by libjpeg directly, so that corrupt scan data is an error ("corrupt jpeg:
// Corrupt JPEG data: bad Huffman code") where OpenCV returns noise; the pixels of a good one
// are cv::imdecode's, without its EXIF rotation. They take only those two flags (with
// cv::IMREAD_IGNORE_ORIENTATION or not), and CMYK ones are refused; PNGs go to cv::imdecode
// with any flags.
cv::Mat decode_checked(std::span<const std::uint8_t> bytes, const DecodeLimits& limits, int flags,
                       ImageInfo& info, std::string& error);

}  // namespace ptzcov::vision
