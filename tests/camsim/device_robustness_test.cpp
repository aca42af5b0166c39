// Seeded mutations of valid requests straight into SimDevice::handle: every one gets an
// HTTP answer from the expected set, none throws, and the camera still works afterwards.
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "ptzcov/camsim/device.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/wsse.hpp"

namespace {

using ptzcov::camsim::HttpRequest;

TEST(DeviceRobustness, MutatedRequestsGetAnAnswerAndNeverBreakTheCamera) {
  const auto scene = ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
  double t = 0.0;
  ptzcov::camsim::SimDevice device(scene, 0, "http://127.0.0.1:1", [&t] { return t; });
  auto header = [] {
    return ptzcov::soap::security_header_xml(ptzcov::soap::make_username_token(
        "admin", "ptzcov-demo", std::chrono::system_clock::now()));
  };
  const std::vector<std::string> bodies = {
      "<tds:GetSystemDateAndTime/>",
      "<tptz:GetStatus><tptz:ProfileToken>Profile_1</tptz:ProfileToken></tptz:GetStatus>",
      "<tptz:AbsoluteMove><tptz:ProfileToken>Profile_1</tptz:ProfileToken><tptz:Position>"
      "<tt:PanTilt x=\"0.2\" y=\"-0.3\"/><tt:Zoom x=\"0.4\"/></tptz:Position>"
      "<tptz:Speed><tt:PanTilt x=\"0.5\" y=\"0.5\"/></tptz:Speed></tptz:AbsoluteMove>",
      "<trt:GetProfiles/>",
  };
  const std::set<int> expected = {200, 400, 401, 404, 405, 500};
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 3000; ++i) {
    std::string body =
        ptzcov::soap::build_envelope(bodies[static_cast<std::size_t>(i) % bodies.size()], header());
    const int edits = 1 + i % 8;
    for (int e = 0; e < edits && !body.empty(); ++e) {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, body.size() - 1)(rng);
      switch (byte(rng) % 4) {
        case 0:
          body[at] = static_cast<char>(byte(rng));
          break;
        case 1:
          body.erase(at, 1 + static_cast<std::size_t>(byte(rng)) % 16);
          break;
        case 2:
          body.insert(at, std::string(static_cast<std::size_t>(1 + byte(rng) % 4),
                                      "<>&\"'=/ :\0"[byte(rng) % 10]));
          break;
        default:
          body.resize(at);
          break;
      }
    }
    HttpRequest req{"POST", i % 5 == 0 ? "/onvif/../x" : "/onvif/ptz_service", {}, body};
    if (i % 7 == 0) req.headers.emplace_back("Authorization", body.substr(0, 200));
    ptzcov::camsim::Delivery d;
    ASSERT_NO_THROW(d = device.handle(req)) << "case " << i;
    EXPECT_TRUE(expected.count(d.response.status)) << "case " << i << ": " << d.response.status;
    t += 0.01;
  }
  // Whatever got through, the camera is sane: inside its ranges and answering.
  const auto p = device.position();
  const auto& c = scene.cameras[0].cal;
  EXPECT_GE(p.pan, c.pan.native_min);
  EXPECT_LE(p.pan, c.pan.native_max);
  EXPECT_GE(p.zoom, c.zoom.native_min());
  EXPECT_LE(p.zoom, c.zoom.native_max());
  const auto ok =
      device.handle({"POST",
                     "/onvif/device_service",
                     {},
                     ptzcov::soap::build_envelope("<tds:GetDeviceInformation/>", header())});
  EXPECT_EQ(ok.response.status, 200) << ok.response.body;
}

}  // namespace
