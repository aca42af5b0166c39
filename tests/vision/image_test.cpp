// Snapshot decoding: good JPEG and PNG, and every kind of bad answer a camera can give; good
// JPEGs (real photos, camsim's renders, progressive, with restarts, without tables) give
// cv::imdecode's pixels exactly, and corrupt scan data, which cv::imdecode lets through, is
// refused.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <gtest/gtest.h>
#include <jpeglib.h>
#include <opencv2/imgcodecs.hpp>

#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/vision/image.hpp"

namespace {

namespace fs = std::filesystem;
using ptzcov::vision::decode_checked;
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

// ---- strict JPEG decoding (libjpeg directly) ------------------------------------------------

Bytes read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), {});
}

std::vector<std::pair<std::string, Bytes>> photos() {
  std::vector<std::pair<std::string, Bytes>> out;
  const fs::path dir = fs::path(PTZCOV_SHARED_DIR) / "fixtures/apriltag/AprilRobotics-apriltag";
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".jpg") {
      out.emplace_back(entry.path().filename().string(), read_bytes(entry.path()));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// camsim's snapshot of the demo room from cam2's start pose, as the daemon receives it.
Bytes render(int width, int height, std::vector<int> params = {}) {
  const auto scene = ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
  auto cam = scene.cameras[1];
  cam.width = width;
  cam.height = height;
  Bytes out;
  params.insert(params.end(), {cv::IMWRITE_JPEG_QUALITY, 90});
  cv::imencode(".jpg", ptzcov::camsim::render(scene, cam, cam.initial), out, params);
  return out;
}

cv::Mat imdecode(const Bytes& b, int flags) {
  return cv::imdecode(
      cv::Mat(1, static_cast<int>(b.size()), CV_8UC1, const_cast<std::uint8_t*>(b.data())), flags);
}

// Where the first scan's entropy-coded data starts (after the SOS segment), walking segments so
// that a 0xFFDA inside EXIF or ICC data is not taken for one.
std::size_t scan_data(const Bytes& b) {
  std::size_t i = 2;
  while (i + 4 <= b.size() && b[i] == 0xFF) {
    const std::size_t length = static_cast<std::size_t>((b[i + 2] << 8) | b[i + 3]);
    if (b[i + 1] == 0xDA) return i + 2 + length;
    i += 2 + length;
  }
  ADD_FAILURE() << "no SOS segment";
  return b.size();
}

// Seeded garbage over [from, to) of the scan data, never 0xFF so that no marker appears and the
// header and the end-of-image marker stay intact: only the pixels are wrong.
Bytes scramble(Bytes b, std::size_t from, std::size_t to, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0x00, 0xFE);
  for (std::size_t i = from; i < to; ++i) b[i] = static_cast<std::uint8_t>(byte(rng));
  return b;
}

std::string colour_error(const Bytes& b) {
  ptzcov::vision::ImageInfo info;
  std::string error;
  const cv::Mat image = decode_checked(b, {}, cv::IMREAD_COLOR, info, error);
  EXPECT_EQ(image.empty(), !error.empty());
  return error;
}

TEST(StrictJpeg, RefusesAScanOfGarbageThatImdecodeTurnsIntoNoise) {
  std::vector<std::pair<std::string, Bytes>> jpegs = photos();
  ASSERT_EQ(jpegs.size(), 3u);
  jpegs.emplace_back("camsim 640x360", render(640, 360));
  jpegs.emplace_back("camsim 1920x1080", render(1920, 1080));
  for (const auto& [name, good] : jpegs) {
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
      const Bytes bad = scramble(good, scan_data(good), good.size() - 2, seed);
      // The premise: OpenCV returns a picture of the full size for these bytes.
      EXPECT_EQ(imdecode(bad, cv::IMREAD_GRAYSCALE).size(),
                imdecode(good, cv::IMREAD_GRAYSCALE).size())
          << name;
      // Where the first invalid code is, not only that the scan ends out of step.
      EXPECT_EQ(error_of(bad), "corrupt jpeg: Corrupt JPEG data: bad Huffman code")
          << name << " seed " << seed;
      EXPECT_EQ(colour_error(bad), "corrupt jpeg: Corrupt JPEG data: bad Huffman code")
          << name << " seed " << seed;
    }
  }
}

TEST(StrictJpeg, RefusesABurstInTheScanUnlessTheDecoderFallsBackInStep) {
  // A JPEG has no checksum: after a short burst the Huffman decoder often finds its step again,
  // and when it then ends the scan exactly where the encoder did, nothing tells the picture
  // (its DC levels shifted from the burst on) from a good one. Most bursts do leave it out of
  // step, or hit an invalid code: 84 of these 100 with libjpeg-turbo 2.1.5, 78 on its fast
  // Huffman path (which strict_jpeg.cpp avoids).
  const Bytes good = render(640, 360);
  const std::size_t data = scan_data(good);
  std::mt19937 rng(7);
  int refused = 0;
  for (int n = 0; n < 100; ++n) {
    const std::size_t at = data + rng() % (good.size() - 2 - 64 - data);
    const std::string error = error_of(scramble(good, at, at + 64, static_cast<unsigned>(n)));
    if (!error.empty()) {
      ++refused;
      EXPECT_EQ(error.rfind("corrupt jpeg: Corrupt JPEG data: ", 0), 0u) << error;
    }
  }
  EXPECT_GE(refused, 80);
}

TEST(StrictJpeg, RefusesAScanCutShortWithItsEndMarkerPutBack) {
  // What the end-marker check cannot see: a camera (or proxy) that ends the file properly after
  // losing part of the scan. libjpeg would fill the rest with grey.
  for (const auto& [name, good] : photos()) {
    Bytes b(good.begin(), good.begin() + static_cast<long>(good.size() * 2 / 3));
    b.insert(b.end(), {0xFF, 0xD9});
    EXPECT_EQ(error_of(b), "corrupt jpeg: Corrupt JPEG data: premature end of data segment")
        << name;
    EXPECT_FALSE(imdecode(b, cv::IMREAD_GRAYSCALE).empty()) << name;
  }
}

// Good JPEGs: the same pixels as cv::imdecode (same libjpeg-turbo, same defaults: JDCT_ISLOW,
// fancy upsampling), in grayscale and BGR.
void expect_imdecode_pixels(const std::string& name, const Bytes& jpeg,
                            const Bytes* reference = nullptr) {
  const Bytes& ref = reference != nullptr ? *reference : jpeg;
  for (int flags : {cv::IMREAD_GRAYSCALE, cv::IMREAD_COLOR}) {
    ptzcov::vision::ImageInfo info;
    std::string error;
    const cv::Mat ours = decode_checked(jpeg, {}, flags, info, error);
    const cv::Mat theirs = imdecode(ref, flags);
    ASSERT_TRUE(error.empty()) << name << ": " << error;
    ASSERT_EQ(ours.type(), theirs.type()) << name;
    ASSERT_EQ(ours.size(), theirs.size()) << name;
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0) << name << " flags " << flags;
  }
}

TEST(StrictJpeg, GoodJpegsDecodeToImdecodesPixels) {
  for (const auto& [name, jpeg] : photos()) expect_imdecode_pixels(name, jpeg);
  expect_imdecode_pixels("camsim 640x360", render(640, 360));
  expect_imdecode_pixels("camsim 1920x1080", render(1920, 1080));
  expect_imdecode_pixels("progressive", render(640, 360, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}));
  expect_imdecode_pixels("restart interval 4",
                         render(640, 360, {cv::IMWRITE_JPEG_RST_INTERVAL, 4}));
  expect_imdecode_pixels("odd size 63x47", encode(".jpg", 63, 47));
  // One component: the colour decode replicates it into B, G and R.
  Bytes gray;
  cv::imencode(".jpg", imdecode(render(640, 360), cv::IMREAD_GRAYSCALE), gray);
  expect_imdecode_pixels("grayscale 640x360", gray);
}

TEST(StrictJpeg, AMotionJpegFrameWithoutHuffmanTablesGetsTheStandardOnes) {
  // MJPEG cameras leave the (standard) tables out of each frame; OpenCV's encoder uses the
  // standard ones, so dropping them gives such a frame, which must decode as the original.
  const Bytes full = render(640, 360);
  Bytes frame(full.begin(), full.begin() + 2);
  std::size_t i = 2;
  while (full[i + 1] != 0xDA) {
    const std::size_t length = static_cast<std::size_t>((full[i + 2] << 8) | full[i + 3]) + 2;
    if (full[i + 1] != 0xC4) {
      frame.insert(frame.end(), full.begin() + static_cast<long>(i),
                   full.begin() + static_cast<long>(i + length));
    }
    i += length;
  }
  frame.insert(frame.end(), full.begin() + static_cast<long>(i), full.end());
  ASSERT_LT(frame.size(), full.size());
  expect_imdecode_pixels("MJPEG frame", frame, &full);
}

// A 4-component (CMYK) JPEG, which libjpeg cannot convert to grayscale or BGR.
Bytes cmyk_jpeg(int width, int height) {
  jpeg_compress_struct cinfo{};
  jpeg_error_mgr err{};
  cinfo.err = jpeg_std_error(&err);
  jpeg_create_compress(&cinfo);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &out, &size);
  cinfo.image_width = static_cast<JDIMENSION>(width);
  cinfo.image_height = static_cast<JDIMENSION>(height);
  cinfo.input_components = 4;
  cinfo.in_color_space = JCS_CMYK;
  jpeg_set_defaults(&cinfo);
  jpeg_start_compress(&cinfo, TRUE);
  std::vector<JSAMPLE> row(static_cast<std::size_t>(width) * 4, 100);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW p = row.data();
    jpeg_write_scanlines(&cinfo, &p, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  Bytes bytes(out, out + size);
  std::free(out);
  return bytes;
}

TEST(StrictJpeg, RefusesCmykAndFlagsItCannotHonour) {
  const Bytes cmyk = cmyk_jpeg(32, 24);
  EXPECT_EQ(error_of(cmyk), "unsupported jpeg: CMYK colour");
  EXPECT_EQ(colour_error(cmyk), "unsupported jpeg: CMYK colour");
  ptzcov::vision::ImageInfo info;
  std::string error;
  EXPECT_TRUE(decode_checked(encode(".jpg"), {}, cv::IMREAD_UNCHANGED, info, error).empty());
  EXPECT_EQ(error,
            "unsupported decode flags for a JPEG: -1 (cv::IMREAD_GRAYSCALE or cv::IMREAD_COLOR)");
  error.clear();
  EXPECT_EQ(decode_checked(encode(".jpg"), {}, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION,
                           info, error)
                .type(),
            CV_8UC3);
  EXPECT_EQ(error, "");
  EXPECT_EQ(decode_checked(encode(".png"), {}, cv::IMREAD_UNCHANGED, info, error).type(), CV_8UC3);
}

}  // namespace
