// Snapshot decoding: good JPEG and PNG, and every kind of bad answer a camera can give.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "ptzcov/vision/image.hpp"

namespace {

using ptzcov::vision::decode_gray;
using Bytes = std::vector<std::uint8_t>;

Bytes encode(const std::string& ext, int width = 64, int height = 48) {
  cv::Mat img(height, width, CV_8UC3);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) img.at<cv::Vec3b>(r, c) = {uchar(c * 4), uchar(r * 5), 90};
  }
  Bytes out;
  cv::imencode(ext, img, out);
  return out;
}

std::size_t find_marker(const Bytes& b, std::uint8_t marker) {
  for (std::size_t i = 2; i + 1 < b.size(); ++i) {
    if (b[i] == 0xFF && b[i + 1] == marker) return i;
  }
  return b.size();
}

std::string error_of(const Bytes& b, const ptzcov::vision::DecodeLimits& limits = {}) {
  const auto r = decode_gray(b, limits);
  EXPECT_EQ(r.ok(), r.gray.empty() == false);
  return r.error;
}

TEST(DecodeGray, ReadsJpegAndPngAtTheirOwnSize) {
  for (const char* ext : {".jpg", ".png"}) {
    const auto r = decode_gray(encode(ext, 64, 48));
    ASSERT_TRUE(r.ok()) << ext << ": " << r.error;
    EXPECT_EQ(r.gray.cols, 64);
    EXPECT_EQ(r.gray.rows, 48);
    EXPECT_EQ(r.gray.type(), CV_8UC1);
    EXPECT_EQ(r.info.width, 64);
    EXPECT_EQ(r.info.height, 48);
  }
}

TEST(DecodeGray, TrailingZeroPaddingAfterTheJpegIsAccepted) {
  Bytes b = encode(".jpg");
  b.resize(b.size() + 100, 0x00);
  EXPECT_EQ(error_of(b), "");
}

TEST(DecodeGray, RefusesWhatIsNotAnImage) {
  EXPECT_EQ(error_of({}), "empty image (0 bytes)");
  const std::string html = "<!DOCTYPE html><html><body>Login required</body></html>";
  EXPECT_EQ(error_of(Bytes(html.begin(), html.end())), "not a JPEG or PNG image");
  EXPECT_EQ(error_of(Bytes{0xFF, 0xD8}), "not a JPEG or PNG image");
}

TEST(DecodeGray, RefusesATruncatedJpegOrPng) {
  for (const char* ext : {".jpg", ".png"}) {
    Bytes b = encode(ext);
    b.resize(b.size() * 2 / 3);
    EXPECT_NE(error_of(b).find("truncated"), std::string::npos) << ext;
  }
  Bytes header_only = encode(".jpg");
  header_only.resize(20);
  EXPECT_NE(error_of(header_only).find("truncated JPEG"), std::string::npos);
}

TEST(DecodeGray, RefusesAHugeImageFromItsHeaderAlone) {
  Bytes b = encode(".jpg");
  const std::size_t sof = find_marker(b, 0xC0);
  ASSERT_LT(sof, b.size());
  b[sof + 5] = 0xEA;  // height 60000
  b[sof + 6] = 0x60;
  b[sof + 7] = 0xEA;  // width 60000
  b[sof + 8] = 0x60;
  EXPECT_NE(error_of(b).find("60000x60000 exceeds the limits"), std::string::npos);
  ptzcov::vision::DecodeLimits small;
  small.max_pixels = 1000;
  EXPECT_NE(error_of(encode(".png"), small).find("exceeds the limits"), std::string::npos);
  small = {};
  small.max_bytes = 100;
  EXPECT_NE(error_of(encode(".png"), small).find("exceeds the limit of 100"), std::string::npos);
}

TEST(DecodeGray, RefusesAZeroSizeImage) {
  Bytes b = encode(".jpg");
  const std::size_t sof = find_marker(b, 0xC0);
  b[sof + 5] = 0;
  b[sof + 6] = 0;
  EXPECT_NE(error_of(b).find("zero size (64x0)"), std::string::npos);
}

TEST(DecodeGray, RefusesAJpegWhoseDataIsMissingOrGarbage) {
  const Bytes good = encode(".jpg");
  // The frame header and the end marker, but no tables and no scan.
  const std::size_t sof = find_marker(good, 0xC0);
  const std::size_t len = static_cast<std::size_t>((good[sof + 2] << 8) | good[sof + 3]) + 2;
  Bytes b = {0xFF, 0xD8};
  b.insert(b.end(), good.begin() + static_cast<long>(sof),
           good.begin() + static_cast<long>(sof + len));
  b.insert(b.end(), {0xFF, 0xD9});
  EXPECT_NE(error_of(b).find("corrupt jpeg"), std::string::npos) << error_of(b);
  // Garbage where the PNG's compressed data is.
  Bytes png = encode(".png");
  for (std::size_t i = 40; i + 20 < png.size(); ++i) png[i] = static_cast<std::uint8_t>(i * 37);
  EXPECT_NE(error_of(png).find("corrupt png"), std::string::npos) << error_of(png);
}

}  // namespace
