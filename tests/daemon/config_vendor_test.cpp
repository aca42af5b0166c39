// The vendor drivers' camera entries: what the config may leave to the camera, their own fields
// (camera / channel, basic_auth), each refused value named by field.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/config.hpp"

namespace ptzcov {
namespace {

using nlohmann::json;

json site(json camera) {
  json c = json::parse(R"({
    "environment": {"min": [0, 0, 0], "max": [5, 6, 4], "resolution": [10, 12, 8]},
    "model": {"sensing": "limited", "R": 4, "kappa": 3, "sigma": 1, "lambda": 2, "epsilon": 0.01},
    "density": {"base": 1, "gaussians": []}})");
  camera["id"] = "v";
  camera["position"] = {0.2, 1, 3.8};
  c["cameras"] = json::array({camera});
  return c;
}

// The single problem a config has: "field: reason".
std::string problem(const json& config) {
  try {
    (void)daemon::parse_config(config);
  } catch (const daemon::ConfigError& e) {
    if (e.problems().size() != 1) return "several: " + std::string(e.what());
    return e.problems()[0].field + ": " + e.problems()[0].reason;
  }
  return "accepted";
}

TEST(ConfigVendor, AVapixCameraNeedsNoCalibrationAtAll) {
  const auto config =
      daemon::parse_config(site({{"driver", "vapix"}, {"url", "http://127.0.0.1:9001"}}));
  const auto& cam = config.cameras.at(0);
  EXPECT_EQ(cam.driver, "vapix");
  EXPECT_EQ(cam.channel, 1);
  EXPECT_FALSE(cam.basic_auth);
  ASSERT_TRUE(cam.partial.has_value());
  EXPECT_FALSE(cam.partial->pan || cam.partial->tilt || cam.partial->zoom || cam.partial->lens);
  EXPECT_EQ(cam.calibration.position, Eigen::Vector3d(0.2, 1, 3.8));
  EXPECT_TRUE(cam.calibration.mount.isIdentity());
}

TEST(ConfigVendor, AnIsapiCameraTakesAChannelALensAndBasicWhenAskedFor) {
  const auto config = daemon::parse_config(site(
      {{"driver", "isapi"},
       {"url", "http://127.0.0.1:9001"},
       {"channel", 2},
       {"basic_auth", true},
       {"calibration",
        {{"mount", {{"yaw_deg", 90}}},
         {"zoom",
          {{"lens", {{"wide_vfov_deg", 30}, {"tele_vfov_deg", 2.5}, {"zoom_ratio", 12}}}}}}}}));
  const auto& cam = config.cameras.at(0);
  EXPECT_EQ(cam.channel, 2);
  EXPECT_TRUE(cam.basic_auth);
  ASSERT_TRUE(cam.partial && cam.partial->lens);
  EXPECT_DOUBLE_EQ(cam.partial->lens->zoom_ratio, 12.0);
  EXPECT_FALSE(cam.calibration.mount.isIdentity());
}

TEST(ConfigVendor, ACompleteCalibrationIsUsedAsItIs) {
  const auto config =
      daemon::parse_config(site({{"driver", "vapix"},
                                 {"url", "http://127.0.0.1:9001"},
                                 {"calibration",
                                  {{"mount", {{"yaw_deg", 0}}},
                                   {"pan", {{"native", {-180, 180}}, {"angle_deg", {-180, 180}}}},
                                   {"tilt", {{"native", {-90, 0}}, {"angle_deg", {-90, 0}}}},
                                   {"zoom", {{"table", {{1, 20}, {9999, 1}}}}}}}}));
  EXPECT_FALSE(config.cameras.at(0).partial.has_value());
  EXPECT_EQ(config.cameras.at(0).calibration.zoom.points.size(), 2u);
}

TEST(ConfigVendor, EachDriversOwnFieldsAreRefusedElsewhereByName) {
  const json onvif = {{"driver", "onvif"},
                      {"url", "http://127.0.0.1:9001/onvif/device_service"},
                      {"calibration",
                       {{"mount", {{"yaw_deg", 0}}},
                        {"pan", {{"native", {-1, 1}}, {"angle_deg", {-180, 180}}}},
                        {"tilt", {{"native", {-1, 1}}, {"angle_deg", {-90, 0}}}},
                        {"zoom", {{"table", {{0, 20}, {1, 1}}}}}}}};
  EXPECT_EQ(problem(site(onvif)), "accepted");
  json c = onvif;
  c["basic_auth"] = true;
  EXPECT_EQ(problem(site(c)).rfind("cameras[0].basic_auth: only for", 0), 0u) << problem(site(c));
  c = onvif;
  c["channel"] = 2;
  EXPECT_EQ(problem(site(c)), "cameras[0].channel: only for \"driver\": \"isapi\"");
  c = {{"driver", "isapi"}, {"url", "http://127.0.0.1:9001"}, {"camera", 1}};
  EXPECT_EQ(problem(site(c)), "cameras[0].camera: only for \"driver\": \"vapix\"");
  c = {{"driver", "vapix"}, {"url", "http://127.0.0.1:9001"}, {"camera", 0}};
  EXPECT_EQ(problem(site(c)).rfind("cameras[0].camera: ", 0), 0u) << problem(site(c));
  c = {{"driver", "vapix"}, {"url", "http://127.0.0.1:9001"}, {"basic_auth", "yes"}};
  EXPECT_EQ(problem(site(c)).rfind("cameras[0].basic_auth: ", 0), 0u) << problem(site(c));
  c = {{"driver", "hikvision"}, {"url", "http://127.0.0.1:9001"}};
  EXPECT_NE(problem(site(c)).find("known: onvif, vapix, isapi, fixed, fake"), std::string::npos);
  // ONVIF still needs its whole calibration: its generic spaces say nothing about angles.
  c = onvif;
  c["calibration"].erase("pan");
  EXPECT_EQ(problem(site(c)).rfind("cameras[0].calibration.pan: ", 0), 0u) << problem(site(c));
  // A vendor camera without a url, or with a partial calibration that is wrong where given.
  c = {{"driver", "isapi"}};
  EXPECT_EQ(problem(site(c)).rfind("cameras[0].url: ", 0), 0u) << problem(site(c));
  c = {{"driver", "isapi"},
       {"url", "http://127.0.0.1:9001"},
       {"calibration", {{"tilt", {{"native", {0, 900}}, {"angle_deg", {0, 120}}}}}}};
  EXPECT_EQ(problem(site(c)).rfind("cameras[0].calibration: tilt.angle", 0), 0u)
      << problem(site(c));
}

}  // namespace
}  // namespace ptzcov

namespace ptzcov {
namespace {

TEST(ConfigVendor, AFixedCameraIsItsDirectionAndAngleOfView) {
  const auto config = daemon::parse_config(
      site({{"driver", "fixed"}, {"direction", {1, 1, -1}}, {"half_angle_deg", 20}}));
  const auto& cam = config.cameras.at(0);
  EXPECT_EQ(cam.driver, "fixed");
  const auto pose = drivers::to_model(cam.calibration, {0.0, 0.0, 0.0});
  EXPECT_LT((pose.v - Eigen::Vector3d(1, 1, -1).normalized()).norm(), 1e-15);
  EXPECT_NEAR(pose.alpha, 20.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(problem(site({{"driver", "fixed"}, {"direction", {0, 0, 0}}, {"half_angle_deg", 20}})),
            "cameras[0].direction: must be a finite, non-zero vector");
  EXPECT_EQ(problem(site({{"driver", "fixed"}, {"direction", {1, 0, 0}}, {"half_angle_deg", 95}})),
            "cameras[0].half_angle_deg: must be in (0, 90)");
  EXPECT_EQ(problem(site({{"driver", "fixed"},
                          {"direction", {1, 0, 0}},
                          {"half_angle_deg", 20},
                          {"url", "http://127.0.0.1:9001"}})),
            "cameras[0].url: not for \"driver\": \"fixed\"");
  EXPECT_EQ(problem(site({{"driver", "fixed"}, {"half_angle_deg", 20}}))
                .rfind("cameras[0].direction: ", 0),
            0u);
  EXPECT_EQ(problem(site({{"driver", "fixed"},
                          {"direction", {1, 0, 0}},
                          {"half_angle_deg", 20},
                          {"calibration", json::object()}}))
                .rfind("cameras[0].calibration: not for", 0),
            0u);
  // A PTZ camera's view is read from it, not configured.
  EXPECT_EQ(
      problem(
          site({{"driver", "vapix"}, {"url", "http://127.0.0.1:9001"}, {"direction", {1, 0, 0}}}))
          .rfind("cameras[0].direction: only for \"driver\": \"fixed\"", 0),
      0u);
}

}  // namespace
}  // namespace ptzcov
