// Header sniffing by hand (a few bytes, no allocation) so that limits hold before any decoder
// runs; JPEGs then go to libjpeg directly (strict_jpeg.cpp), PNGs to OpenCV.
#include "ptzcov/vision/image.hpp"

#include <opencv2/imgcodecs.hpp>

#include "strict_jpeg.hpp"

namespace ptzcov::vision {

namespace {

int be16(std::span<const std::uint8_t> b, std::size_t at) {
  return (b[at] << 8) | b[at + 1];
}

std::int64_t be32(std::span<const std::uint8_t> b, std::size_t at) {
  return (std::int64_t{b[at]} << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3];
}

bool is_sof(std::uint8_t marker) {
  // SOF0..SOF15 without DHT (C4), JPG (C8) and DAC (CC).
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

bool jpeg_info(std::span<const std::uint8_t> b, ImageInfo& info, std::string& error) {
  std::size_t i = 2;
  while (i + 1 < b.size()) {
    if (b[i] != 0xFF) {
      error = "not a JPEG: no marker at byte " + std::to_string(i);
      return false;
    }
    std::uint8_t marker = b[i + 1];
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    i += 2;
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    if (marker == 0xD9 || marker == 0xDA) {
      error = "JPEG without a frame header (SOF) before its scan data";
      return false;
    }
    if (i + 2 > b.size()) break;
    const int length = be16(b, i);
    if (length < 2) {
      error = "JPEG segment with a length below 2";
      return false;
    }
    if (is_sof(marker)) {
      if (i + 7 > b.size()) break;
      info = {"jpeg", be16(b, i + 5), be16(b, i + 3)};
      return true;
    }
    i += static_cast<std::size_t>(length);
  }
  error = "truncated JPEG: the header ends before its frame size";
  return false;
}

bool png_info(std::span<const std::uint8_t> b, ImageInfo& info, std::string& error) {
  static constexpr std::uint8_t kIhdr[] = {'I', 'H', 'D', 'R'};
  if (b.size() < 24 || !std::equal(std::begin(kIhdr), std::end(kIhdr), b.begin() + 12)) {
    error = "truncated PNG: no IHDR chunk";
    return false;
  }
  const std::int64_t w = be32(b, 16), h = be32(b, 20);
  if (w > 0x7FFFFFFF || h > 0x7FFFFFFF) {
    error = "PNG dimensions out of range";
    return false;
  }
  info = {"png", static_cast<int>(w), static_cast<int>(h)};
  return true;
}

// libjpeg fills a truncated scan with grey and only warns: insist on the end-of-image marker
// (trailing zero padding, which some cameras add, is allowed).
bool jpeg_complete(std::span<const std::uint8_t> b) {
  std::size_t end = b.size();
  while (end > 0 && b[end - 1] == 0x00) --end;
  return end >= 4 && b[end - 2] == 0xFF && b[end - 1] == 0xD9;
}

bool png_complete(std::span<const std::uint8_t> b) {
  static constexpr std::uint8_t kIend[] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  return b.size() >= 8 + 12 && std::equal(std::begin(kIend), std::end(kIend), b.end() - 8);
}

}  // namespace

bool read_image_info(std::span<const std::uint8_t> b, ImageInfo& info, std::string& error) {
  static constexpr std::uint8_t kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.empty()) {
    error = "empty image (0 bytes)";
    return false;
  }
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF)
    return jpeg_info(b, info, error);
  if (b.size() >= 8 && std::equal(std::begin(kPng), std::end(kPng), b.begin())) {
    return png_info(b, info, error);
  }
  error = "not a JPEG or PNG image";
  return false;
}

cv::Mat decode_checked(std::span<const std::uint8_t> bytes, const DecodeLimits& limits, int flags,
                       ImageInfo& in, std::string& error) {
  if (bytes.size() > limits.max_bytes) {
    error = "image of " + std::to_string(bytes.size()) + " bytes exceeds the limit of " +
            std::to_string(limits.max_bytes);
    return {};
  }
  if (!read_image_info(bytes, in, error)) return {};
  if (in.width <= 0 || in.height <= 0) {
    error = std::string(in.format) + " image of zero size (" + std::to_string(in.width) + "x" +
            std::to_string(in.height) + ")";
    return {};
  }
  if (in.width > limits.max_width || in.height > limits.max_height ||
      std::int64_t{in.width} * in.height > limits.max_pixels) {
    error = std::string(in.format) + " image of " + std::to_string(in.width) + "x" +
            std::to_string(in.height) + " exceeds the limits (" + std::to_string(limits.max_width) +
            "x" + std::to_string(limits.max_height) + ", " + std::to_string(limits.max_pixels) +
            " pixels)";
    return {};
  }
  const bool complete = in.format[0] == 'j' ? jpeg_complete(bytes) : png_complete(bytes);
  if (!complete) {
    error = std::string("truncated ") + in.format + ": no end-of-image marker";
    return {};
  }
  if (in.format[0] == 'j') {
    // OpenCV's JPEG reader lets corrupt scan data through as a warning and applies EXIF
    // orientation; only these two flags (and IMREAD_IGNORE_ORIENTATION, which is what we do
    // anyway) have a meaning here.
    const int colour = flags & ~cv::IMREAD_IGNORE_ORIENTATION;
    if (colour != cv::IMREAD_GRAYSCALE && colour != cv::IMREAD_COLOR) {
      error = "unsupported decode flags for a JPEG: " + std::to_string(flags) +
              " (cv::IMREAD_GRAYSCALE or cv::IMREAD_COLOR)";
      return {};
    }
    cv::Mat image(in.height, in.width, colour == cv::IMREAD_COLOR ? CV_8UC3 : CV_8UC1);
    if (!detail::decode_jpeg_strict(bytes, image, error)) return {};
    return image;
  }
  // imdecode copies nothing it does not need; the Mat header only wraps the caller's bytes.
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1,
                    const_cast<std::uint8_t*>(bytes.data()));
  cv::Mat image;
  try {
    image = cv::imdecode(raw, flags);
  } catch (const cv::Exception& e) {
    error = std::string("corrupt ") + in.format + ": " + e.err;
    return {};
  }
  if (image.empty() || image.cols != in.width || image.rows != in.height) {
    error = std::string("corrupt ") + in.format + ": the decoder could not read it";
    return {};
  }
  return image;
}

DecodedImage decode_gray(std::span<const std::uint8_t> bytes, const DecodeLimits& limits) {
  DecodedImage out;
  out.gray = decode_checked(bytes, limits, cv::IMREAD_GRAYSCALE, out.info, out.error);
  return out;
}

}  // namespace ptzcov::vision
