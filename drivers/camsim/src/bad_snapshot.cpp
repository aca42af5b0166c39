// Bad snapshots: the real view's JPEG cut or scrambled, a login page, a huge PNG, a wrong type.
#include "ptzcov/camsim/bad_snapshot.hpp"

#include <random>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "ptzcov/codecs/imencode.hpp"

namespace ptzcov::camsim {

namespace {

// What a camera's web server answers for the image when its session has expired.
constexpr const char* kLoginPage =
    "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>Login</title></head><body>"
    "<h1>Network Camera</h1><p>Your session has expired. Please log in again.</p>"
    "<form method=\"post\" action=\"/login.cgi\"><label>User <input name=\"user\"></label>"
    "<label>Password <input name=\"password\" type=\"password\"></label>"
    "<button type=\"submit\">Log in</button></form></body></html>\n";

std::uint8_t byte_at(const std::string& s, std::size_t i) {
  return static_cast<std::uint8_t>(s[i]);
}

// Offset of the first entropy-coded byte: just past the first SOS segment's header.
std::size_t scan_start(const std::string& jpeg) {
  std::size_t i = 2;  // past SOI
  while (i + 4 <= jpeg.size()) {
    if (byte_at(jpeg, i) != 0xFF) break;
    const std::uint8_t marker = byte_at(jpeg, i + 1);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      i += 2;
      continue;
    }
    const std::size_t length = std::size_t{byte_at(jpeg, i + 2)} << 8 | byte_at(jpeg, i + 3);
    if (marker == 0xDA) {
      if (i + 2 + length > jpeg.size()) break;
      return i + 2 + length;
    }
    i += 2 + length;
  }
  throw std::invalid_argument("jpeg: no SOS segment");
}

}  // namespace

bool uses_view(SnapshotFault fault) noexcept {
  return fault != SnapshotFault::kHtml && fault != SnapshotFault::kHuge;
}

SnapshotBody snapshot_body(SnapshotFault fault, std::string jpeg) {
  switch (fault) {
    case SnapshotFault::kNone:
      return {"image/jpeg", std::move(jpeg)};
    case SnapshotFault::kTruncated:
      return {"image/jpeg", truncate_jpeg(std::move(jpeg))};
    case SnapshotFault::kCorrupt:
      return {"image/jpeg", corrupt_jpeg(std::move(jpeg))};
    case SnapshotFault::kHtml:
      return {"text/html", kLoginPage};
    case SnapshotFault::kHuge:
      return {"image/png", huge_png()};
    case SnapshotFault::kWrongType:
      return {"text/plain", std::move(jpeg)};
  }
  return {"image/jpeg", std::move(jpeg)};
}

std::string truncate_jpeg(std::string jpeg) {
  jpeg.resize(jpeg.size() / 2);
  return jpeg;
}

std::string corrupt_jpeg(std::string jpeg, std::uint32_t seed) {
  const std::size_t begin = scan_start(jpeg);
  std::size_t end = jpeg.size();
  if (end >= begin + 2 && byte_at(jpeg, end - 2) == 0xFF && byte_at(jpeg, end - 1) == 0xD9) {
    end -= 2;
  }
  // mt19937's sequence is fixed by the standard (a distribution's is not): the same bytes
  // everywhere. Values 0..254 never make an 0xFF, so no marker appears in the scan.
  std::mt19937 rng(seed);
  for (std::size_t i = begin; i < end; ++i) {
    if (byte_at(jpeg, i) == 0xFF) {
      ++i;  // keep the pair
      continue;
    }
    jpeg[i] = static_cast<char>(static_cast<std::uint8_t>(rng() % 255u));
  }
  return jpeg;
}

const std::string& huge_png() {
  static const std::string png = [] {
    const cv::Mat grey(kHugeSide, kHugeSide, CV_8UC1, cv::Scalar(128));
    std::vector<std::uint8_t> bytes;
    // Run-length deflate suits a uniform image: about 90 KB, and the fastest of zlib's choices
    // (libpng's per-row filter search still makes this take a second).
    codecs::imencode(
        ".png", grey, bytes,
        {cv::IMWRITE_PNG_COMPRESSION, 9, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE});
    return std::string(bytes.begin(), bytes.end());
  }();
  return png;
}

}  // namespace ptzcov::camsim
