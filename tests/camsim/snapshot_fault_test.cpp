// Snapshot faults over real loopback sockets: the GetSnapshotUri target, behind HTTP Digest,
// answers 200 with a truncated or corrupt JPEG, a login page, a huge PNG or a mislabelled JPEG.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "http_client.hpp"
#include "ptzcov/camsim/bad_snapshot.hpp"
#include "ptzcov/camsim/server.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/http_digest.hpp"
#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/wsse.hpp"
#include "ptzcov/vision/image.hpp"

namespace {

using camsim_test::Reply;
using nlohmann::json;

constexpr const char* kUser = "admin";
constexpr const char* kPassword = "ptzcov-demo";

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::uint8_t at(const std::string& s, std::size_t i) {
  return static_cast<std::uint8_t>(s[i]);
}

bool ends_with_eoi(const std::string& s) {
  return s.size() >= 2 && at(s, s.size() - 2) == 0xFF && at(s, s.size() - 1) == 0xD9;
}

// Offset of the first entropy-coded byte (past SOS's header), found independently of camsim's.
std::size_t scan_data(const std::string& jpeg) {
  for (std::size_t i = 2; i + 4 <= jpeg.size();) {
    const std::size_t length = std::size_t{at(jpeg, i + 2)} << 8 | at(jpeg, i + 3);
    if (at(jpeg, i + 1) == 0xDA) return i + 2 + length;
    i += 2 + length;
  }
  return jpeg.size();
}

class CamsimSnapshotFault : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
    for (int attempt = 0; attempt < 5 && !server_; ++attempt) {
      base_ = camsim_test::free_port_base(3);
      try {
        server_ = std::make_unique<ptzcov::camsim::Server>(
            scene_, ptzcov::camsim::ServerOptions{"127.0.0.1", base_, {}, 2, [] { return 0.0; }});
      } catch (const std::runtime_error&) {
        server_.reset();  // lost a race for the port: pick another base
      }
    }
    ASSERT_TRUE(server_);
    server_->start();
    target_ = snapshot_target();
    ASSERT_FALSE(target_.empty());
  }

  // The path GetSnapshotUri names, asked with WS-Security as a client would.
  std::string snapshot_target() {
    const auto created = std::chrono::system_clock::now() +
                         std::chrono::duration_cast<std::chrono::system_clock::duration>(
                             std::chrono::duration<double>(scene_.cameras[0].clock_offset_s));
    const auto r = camsim_test::request(
        base_, "POST", "/onvif/media_service",
        ptzcov::soap::build_envelope(
            "<trt:GetSnapshotUri><trt:ProfileToken>Profile_1</trt:ProfileToken>"
            "</trt:GetSnapshotUri>",
            ptzcov::soap::security_header_xml(
                ptzcov::soap::make_username_token(kUser, kPassword, created))));
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no reply");
    if (!r) return {};
    const std::string uri = ptzcov::soap::parse_envelope(r->body)
                                .body_first.descendant(ptzcov::soap::ns::kSchema, "Uri")
                                .trimmed_text();
    const std::string prefix = "http://127.0.0.1:" + std::to_string(base_);
    EXPECT_EQ(uri.rfind(prefix, 0), 0u) << uri;
    return uri.rfind(prefix, 0) == 0 ? uri.substr(prefix.size()) : std::string();
  }

  // Camera 0's snapshot through HTTP Digest: the challenge first, then the answer.
  Reply snapshot() {
    const auto first = camsim_test::request(base_, "GET", target_);
    EXPECT_TRUE(first && first->status == 401);
    if (!first) return {};
    std::string joined, error;
    for (const auto& v : first->all("WWW-Authenticate")) joined += (joined.empty() ? "" : ", ") + v;
    const auto challenges = ptzcov::soap::parse_www_authenticate(joined, error);
    const auto chosen =
        challenges ? ptzcov::soap::select_digest_challenge(*challenges, error) : std::nullopt;
    EXPECT_TRUE(chosen.has_value()) << error;
    if (!chosen) return {};
    const auto r = camsim_test::request(
        base_, "GET", target_, {},
        {{"Authorization",
          ptzcov::soap::digest_authorization(*chosen, kUser, kPassword, "GET", target_, 1)}},
        std::chrono::seconds(30));
    EXPECT_TRUE(r.has_value());
    return r ? *r : Reply{};
  }

  std::optional<Reply> control(const char* method, const std::string& target,
                               const std::string& body = {},
                               std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    return camsim_test::request(base_, method, target, body, {{"Content-Type", "application/json"}},
                                timeout);
  }

  // Setting "huge" encodes the PNG (a second or more, longer under sanitizers).
  void set_snapshot_fault(const char* mode) {
    const auto r =
        control("POST", "/camsim/fault", json{{"snapshot", mode}}.dump(), std::chrono::seconds(60));
    ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "no reply");
  }

  // A good snapshot: 200, image/jpeg, and it decodes to the scene camera's size.
  void expect_good_jpeg(const Reply& r) {
    EXPECT_EQ(r.status, 200);
    ASSERT_NE(r.header("Content-Type"), nullptr);
    EXPECT_EQ(*r.header("Content-Type"), "image/jpeg");
    const auto d = ptzcov::vision::decode_gray(bytes_of(r.body));
    ASSERT_TRUE(d.ok()) << d.error;
    EXPECT_EQ(d.gray.cols, scene_.cameras[0].width);
    EXPECT_EQ(d.gray.rows, scene_.cameras[0].height);
  }

  ptzcov::camsim::Scene scene_;
  int base_ = 0;
  std::string target_;
  std::unique_ptr<ptzcov::camsim::Server> server_;
};

TEST_F(CamsimSnapshotFault, TruncatedIsTheFirstHalfOfTheJpegWithoutItsEndMarker) {
  const Reply good = snapshot();
  expect_good_jpeg(good);
  set_snapshot_fault("truncated");
  const Reply bad = snapshot();
  EXPECT_EQ(bad.status, 200);
  EXPECT_EQ(*bad.header("Content-Type"), "image/jpeg");
  ASSERT_GT(good.body.size(), 1000u);
  EXPECT_EQ(bad.body, good.body.substr(0, good.body.size() / 2));  // the clock is frozen
  EXPECT_FALSE(ends_with_eoi(bad.body));
  const auto d = ptzcov::vision::decode_gray(bytes_of(bad.body));
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.error, "truncated jpeg: no end-of-image marker");
  EXPECT_TRUE(d.gray.empty());
}

TEST_F(CamsimSnapshotFault, CorruptKeepsLengthAndMarkersAndScramblesTheScanTheSameWayEachTime) {
  const Reply good = snapshot();
  expect_good_jpeg(good);
  set_snapshot_fault("corrupt");
  const Reply bad = snapshot();
  EXPECT_EQ(bad.status, 200);
  EXPECT_EQ(*bad.header("Content-Type"), "image/jpeg");
  ASSERT_EQ(bad.body.size(), good.body.size());
  const std::size_t data = scan_data(good.body);
  ASSERT_LT(data + 1000, good.body.size());
  EXPECT_EQ(bad.body.substr(0, data), good.body.substr(0, data));  // headers and tables intact
  EXPECT_TRUE(ends_with_eoi(bad.body));
  // Every scan byte not in an 0xFF pair is garbage (a seeded byte equals the original 1 time in
  // 255), and garbage never forms a marker: each 0xFF is one the original had.
  std::size_t scrambled = 0, free_bytes = 0;
  for (std::size_t i = data; i + 2 < good.body.size(); ++i) {
    if (at(good.body, i) == 0xFF) {
      EXPECT_EQ(at(bad.body, i), 0xFF);
      EXPECT_EQ(at(bad.body, i + 1), at(good.body, i + 1));
      ++i;
      continue;
    }
    ++free_bytes;
    EXPECT_NE(at(bad.body, i), 0xFF) << i;
    if (bad.body[i] != good.body[i]) ++scrambled;
  }
  EXPECT_GT(static_cast<double>(scrambled), 0.98 * static_cast<double>(free_bytes));
  EXPECT_EQ(snapshot().body, bad.body);  // seeded: the same garbage on every request
  // The header is sound, so only the decoder can tell: vision's strict JPEG decoder does (where
  // cv::imdecode makes a picture of noise out of it).
  const auto g = ptzcov::vision::decode_gray(bytes_of(good.body));
  const auto d = ptzcov::vision::decode_gray(bytes_of(bad.body));
  ASSERT_TRUE(g.ok()) << g.error;
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.error, "corrupt jpeg: Corrupt JPEG data: bad Huffman code");
  EXPECT_TRUE(d.gray.empty());
}

TEST_F(CamsimSnapshotFault, HtmlIsALoginPageLabelledTextHtml) {
  set_snapshot_fault("html");
  const Reply r = snapshot();
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(*r.header("Content-Type"), "text/html");
  EXPECT_EQ(r.body.rfind("<!DOCTYPE html><html>", 0), 0u) << r.body;
  EXPECT_NE(r.body.find("log in"), std::string::npos) << r.body;
  EXPECT_NE(r.body.find("</html>"), std::string::npos) << r.body;
  const auto d = ptzcov::vision::decode_gray(bytes_of(r.body));
  EXPECT_EQ(d.error, "not a JPEG or PNG image");
}

TEST_F(CamsimSnapshotFault, HugeIsAValid9000By9000PngOverTheDecodeLimits) {
  set_snapshot_fault("huge");
  const Reply r = snapshot();
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(*r.header("Content-Type"), "image/png");
  EXPECT_LT(r.body.size(), 1u << 20);  // a uniform grey compresses: the bytes are no bomb
  ptzcov::vision::ImageInfo info;
  std::string error;
  ASSERT_TRUE(ptzcov::vision::read_image_info(bytes_of(r.body), info, error)) << error;
  EXPECT_STREQ(info.format, "png");
  EXPECT_EQ(info.width, 9000);
  EXPECT_EQ(info.height, 9000);
  const auto d = ptzcov::vision::decode_gray(bytes_of(r.body));
  EXPECT_EQ(d.error, "png image of 9000x9000 exceeds the limits (8192x8192, 40000000 pixels)");
  // Served from the one cached encoding, and it is a real PNG: with the limits raised, it
  // decodes to uniform grey.
  EXPECT_EQ(snapshot().body, r.body);
  ptzcov::vision::DecodeLimits wide;
  wide.max_width = wide.max_height = 9000;
  wide.max_pixels = 81'000'000;
  const auto full = ptzcov::vision::decode_gray(bytes_of(r.body), wide);
  ASSERT_TRUE(full.ok()) << full.error;
  double lo = 0, hi = 0;
  cv::minMaxLoc(full.gray, &lo, &hi);
  EXPECT_EQ(lo, 128.0);
  EXPECT_EQ(hi, 128.0);
}

TEST_F(CamsimSnapshotFault, WrongTypeIsTheRealJpegLabelledTextPlain) {
  const Reply good = snapshot();
  set_snapshot_fault("wrong_type");
  const Reply r = snapshot();
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(*r.header("Content-Type"), "text/plain");
  EXPECT_EQ(r.body, good.body);
}

TEST_F(CamsimSnapshotFault, ShownInFaultAndStateOnlyOnTheSnapshotAndClearedByDelete) {
  set_snapshot_fault("huge");
  EXPECT_EQ(json::parse(control("GET", "/camsim/fault")->body), json({{"snapshot", "huge"}}));
  EXPECT_EQ(json::parse(control("GET", "/camsim/state")->body)["faults"],
            json({{"snapshot", "huge"}}));
  // Digest is still asked for, and the ONVIF services answer as before.
  EXPECT_EQ(camsim_test::request(base_, "GET", target_)->status, 401);
  const auto onvif =
      camsim_test::request(base_, "POST", "/onvif/device_service",
                           ptzcov::soap::build_envelope("<tds:GetSystemDateAndTime/>"));
  ASSERT_TRUE(onvif.has_value());
  EXPECT_EQ(onvif->status, 200);
  EXPECT_EQ(ptzcov::soap::parse_envelope(onvif->body).body_first.local_name(),
            "GetSystemDateAndTimeResponse");
  // Another camera serves its view.
  EXPECT_EQ(json::parse(camsim_test::request(base_ + 1, "GET", "/camsim/fault")->body),
            json::object());
  ASSERT_EQ(control("DELETE", "/camsim/fault")->status, 200);
  EXPECT_EQ(json::parse(control("GET", "/camsim/fault")->body), json::object());
  expect_good_jpeg(snapshot());
}

TEST_F(CamsimSnapshotFault, AnUnknownModeIsRefusedNamingTheFieldAndChangesNothing) {
  set_snapshot_fault("corrupt");
  for (const char* body : {R"({"snapshot": "blurry"})", R"({"snapshot": 3})",
                           R"({"snapshot": "html", "latency_ms": -1})"}) {
    const auto r = control("POST", "/camsim/fault", body);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->status, 400) << body;
    EXPECT_EQ(json::parse(control("GET", "/camsim/fault")->body), json({{"snapshot", "corrupt"}}))
        << body;
  }
  const auto r = control("POST", "/camsim/fault", R"({"snapshot": "blurry"})");
  EXPECT_EQ(json::parse(r->body)["error"],
            "snapshot: must be one of truncated, corrupt, html, huge, wrong_type");
  EXPECT_NE(control("POST", "/camsim/fault", R"({"snapshot": 3})")->body.find("snapshot"),
            std::string::npos);
}

// The pure functions on a JPEG without a scan: a bad argument, not garbage out.
TEST(BadSnapshot, CorruptNeedsAScan) {
  const std::string soi_eoi("\xFF\xD8\xFF\xD9", 4);
  EXPECT_THROW(ptzcov::camsim::corrupt_jpeg(soi_eoi), std::invalid_argument);
  EXPECT_EQ(ptzcov::camsim::truncate_jpeg(soi_eoi), soi_eoi.substr(0, 2));
}

}  // namespace
