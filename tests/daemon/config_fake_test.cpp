// The "fake" driver in ptzcovd's configuration, and the factory that picks a camera's driver: a
// camsim --print-config entry with driver "fake" and no address is valid; the fake's own fields
// are checked by name; unknown drivers are still refused.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ptzcov/camsim/ptzcovd_config.hpp"
#include "ptzcov/daemon/camera_factory.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/fake/fake_camera.hpp"
#include "ptzcov/onvif/onvif_camera.hpp"
#include "ptzcov/test/process.hpp"

namespace ptzcov {
namespace {

using nlohmann::json;

// camsim's printed configuration for the demo room, its cameras switched to the fake driver.
json demo_fake_config() {
  json doc = camsim::ptzcovd_config(camsim::load_scene(test::demo_scene_path()), "127.0.0.1", 8081,
                                    {}, /*find_tags=*/false);
  for (auto& cam : doc["cameras"]) {
    cam["driver"] = "fake";
    for (const char* key : {"url", "user", "password"}) cam.erase(key);
  }
  return doc;
}

std::string problems_of(const json& doc) {
  try {
    (void)daemon::parse_config(doc);
  } catch (const daemon::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFake, CamsimEntryWithDriverFakeAndNoAddressIsValid) {
  const auto onvif = daemon::parse_config(camsim::ptzcovd_config(
      camsim::load_scene(test::demo_scene_path()), "127.0.0.1", 8081, {}, /*find_tags=*/false));
  const auto config = daemon::parse_config(demo_fake_config());
  ASSERT_EQ(config.cameras.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& cam = config.cameras[i];
    EXPECT_EQ(cam.driver, "fake");
    EXPECT_TRUE(cam.url.empty());
    EXPECT_EQ(cam.fake, fake::Options{});
    EXPECT_EQ(cam.calibration.pan.native_max, onvif.cameras[i].calibration.pan.native_max);
    EXPECT_EQ(cam.calibration.zoom.points, onvif.cameras[i].calibration.zoom.points);
  }
}

TEST(ConfigFake, OnlyTheFakeDriverGoesWithoutAUrl) {
  json doc = demo_fake_config();
  doc["cameras"][1]["driver"] = "onvif";
  EXPECT_EQ(problems_of(doc), "cameras[1].url: missing");
  doc["cameras"][1]["driver"] = "rtsp";
  EXPECT_NE(
      problems_of(doc).find(
          "cameras[1].driver: unknown driver \"rtsp\" (known: onvif, vapix, isapi, fixed, fake)"),
      std::string::npos);
  doc["cameras"][1]["driver"] = "fake";
  doc["cameras"][1]["url"] = "http://127.0.0.1:9/onvif/device_service";  // allowed, unused
  EXPECT_EQ(problems_of(doc), "");
}

TEST(ConfigFake, FakeFieldsAreCheckedByName) {
  json doc = demo_fake_config();
  doc["cameras"][0]["fake"] = {{"speed", {{"pan", -1}}}};
  doc["cameras"][1]["fake"] = {{"ranges", {{"tilt", {-0.5, 0.5}}}}, {"initial", {{"tilt", -0.9}}}};
  doc["cameras"][2]["fake"] = {{"colour", "red"}};
  const std::string what = problems_of(doc);
  EXPECT_NE(what.find("cameras[0].fake.speed.pan: must be > 0"), std::string::npos) << what;
  EXPECT_NE(what.find("cameras[1].fake.initial.tilt: must lie in the advertised range"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("cameras[2].fake.colour: unknown field"), std::string::npos) << what;

  doc = demo_fake_config();
  doc["cameras"][0]["driver"] = "onvif";
  doc["cameras"][0]["url"] = "http://127.0.0.1:8081/onvif/device_service";
  doc["cameras"][0]["fake"] = json::object();
  EXPECT_EQ(problems_of(doc), "cameras[0].fake: only for \"driver\": \"fake\"");
}

TEST(ConfigFake, FakeFieldsAreKept) {
  json doc = demo_fake_config();
  doc["cameras"][2]["fake"] = {{"speed", {{"zoom", 2}}}, {"initial", {{"pan", 0.25}}}};
  const auto config = daemon::parse_config(doc);
  EXPECT_EQ(config.cameras[2].fake.speed.zoom, 2.0);
  EXPECT_EQ(config.cameras[2].fake.initial.pan, 0.25);
  EXPECT_FALSE(config.cameras[2].fake.speed.pan.has_value());
}

TEST(CameraFactory, PicksTheDriverByName) {
  json doc = demo_fake_config();
  doc["cameras"][2]["fake"] = {{"initial", {{"pan", 0.25}, {"tilt", -0.5}, {"zoom", 0.1}}}};
  doc["cameras"][0]["driver"] = "onvif";
  doc["cameras"][0]["url"] = "http://127.0.0.1:9/onvif/device_service";
  const auto config = daemon::parse_config(doc);
  const auto onvif = daemon::make_camera(config.cameras[0]);
  EXPECT_NE(dynamic_cast<onvif::OnvifCamera*>(onvif.get()), nullptr);
  const auto fake = daemon::make_camera(config.cameras[2]);
  ASSERT_NE(dynamic_cast<fake::FakeCamera*>(fake.get()), nullptr);
  ASSERT_TRUE(fake->connect(drivers::Deadline::max()).ok());
  drivers::PtzReading r;
  ASSERT_TRUE(fake->read(r, drivers::Deadline::max()).ok());
  EXPECT_DOUBLE_EQ(r.pose.pan, 0.25);
  EXPECT_DOUBLE_EQ(r.pose.zoom, 0.1);
  EXPECT_DOUBLE_EQ(fake->ranges().pan.max, config.cameras[2].calibration.pan.native_max);
  EXPECT_EQ(fake->device_info().serial, "FAKE-cam3");

  auto odd = config.cameras[1];
  odd.driver = "rtsp";
  EXPECT_THROW((void)daemon::make_camera(odd), std::invalid_argument);
}

}  // namespace
}  // namespace ptzcov
