// `ptzcov probe` against the real `ptzcov camsim` process serving one camera per driver: the
// same document for each, the calibration a vendor camera reports, and clear failures.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptzcov/test/camsim_process.hpp"
#include "ptzcov/test/process.hpp"

namespace {

using nlohmann::json;
using ptzcov::test::Outcome;

const std::string kScene = std::string(PTZCOV_SOURCE_DIR) + "/tests/ptzcovd/mixed-scene.json";

class Probe : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new ptzcov::test::CamsimProcess(PTZCOV_BIN, kScene);
    ASSERT_TRUE(sim_->ready());
  }
  static void TearDownTestSuite() {
    delete sim_;
    sim_ = nullptr;
  }
  static std::string base(int i) {
    return "http://127.0.0.1:" + std::to_string(sim_->port_base() + i);
  }
  static Outcome probe(std::vector<std::string> args) {
    args.insert(args.begin(), {PTZCOV_BIN, "probe"});
    return ptzcov::test::run(std::move(args));
  }
  static inline ptzcov::test::CamsimProcess* sim_ = nullptr;
};

TEST_F(Probe, EveryDriverPrintsTheSameDocument) {
  const std::vector<std::pair<std::string, std::string>> cameras = {
      {"onvif", base(0) + "/onvif/device_service"}, {"vapix", base(1)}, {"isapi", base(2)}};
  for (const auto& [driver, url] : cameras) {
    const Outcome r = probe({url, "--driver", driver, "--user", "admin", "--password",
                             "ptzcov-demo", "--timeout", "5"});
    ASSERT_EQ(r.code, 0) << driver << ": " << r.err;
    const json j = json::parse(r.out);
    for (const char* key :
         {"driver", "device", "auth", "ptz", "status", "snapshot_uri", "calibration"}) {
      EXPECT_TRUE(j.contains(key)) << driver << " lacks " << key;
    }
    EXPECT_EQ(j["driver"], driver);
    for (const char* axis : {"pan_range", "tilt_range", "zoom_range"})
      EXPECT_TRUE(j["ptz"][axis].is_array()) << driver << " " << axis;
    EXPECT_TRUE(j["status"]["moving"].is_boolean()) << driver;
    EXPECT_EQ(j["snapshot_uri"].get<std::string>().rfind(base(0).substr(0, 17), 0), 0u);
  }
}

TEST_F(Probe, AVapixCameraReportsItsWholeCalibration) {
  const Outcome r = probe({base(1), "--driver", "vapix", "--user", "admin", "--password",
                           "ptzcov-demo", "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["device"]["manufacturer"], "AXIS");
  EXPECT_EQ(j["ptz"]["pan_range"], json::array({-180.0, 180.0}));
  EXPECT_EQ(j["ptz"]["zoom_range"], json::array({1.0, 9999.0}));
  // Pan clockwise in VAPIX: our right-handed angle is the degrees negated.
  EXPECT_EQ(j["calibration"]["pan"]["angle_deg"], json::array({180.0, -180.0}));
  EXPECT_EQ(j["calibration"]["tilt"]["angle_deg"], json::array({-90.0, 0.0}));
  EXPECT_FALSE(j["calibration"].contains("missing"));
  // The zoom from the field angles, in tenths of a degree: within their rounding of the lens's
  // 28 and 2.5 degree vertical angles (half angles 14 and 1.25).
  const json& table = j["calibration"]["zoom"]["table"];
  ASSERT_GE(table.size(), 2u);
  EXPECT_EQ(table.front()[0], 1.0);
  EXPECT_EQ(table.back()[0], 9999.0);
  EXPECT_NEAR(table.front()[1].get<double>(), 14.0, 0.03);
  EXPECT_NEAR(table.back()[1].get<double>(), 1.25, 0.03);
}

TEST_F(Probe, WhatACameraDoesNotReportIsNamedAsMissing) {
  Outcome r = probe({base(2), "--driver", "isapi", "--user", "admin", "--password", "ptzcov-demo",
                     "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["calibration"]["pan"]["native"], json::array({0.0, 3600.0}));
  EXPECT_EQ(j["calibration"]["pan"]["angle_deg"], json::array({0.0, -360.0}));
  EXPECT_EQ(j["calibration"]["tilt"]["angle_deg"], json::array({0.0, -90.0}));
  EXPECT_TRUE(j["calibration"]["zoom"].is_null());
  EXPECT_EQ(j["calibration"]["missing"].get<std::string>().rfind("zoom: missing", 0), 0u);
  r = probe({base(0) + "/onvif/device_service", "--user", "admin", "--password", "ptzcov-demo",
             "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_TRUE(j["calibration"]["pan"].is_null());
  EXPECT_EQ(j["calibration"]["missing"].get<std::string>().rfind("pan: missing", 0), 0u);
}

TEST_F(Probe, FailuresNameTheStepAndBadArgumentsExitTwo) {
  Outcome r = probe(
      {base(1), "--driver", "vapix", "--user", "admin", "--password", "wrong", "--timeout", "5"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("failed (auth_failed)"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = probe({base(2), "--driver", "isapi", "--timeout", "5"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("auth_failed"), std::string::npos) << r.err;
  // The wrong driver for the camera: an error, not a hang or a crash.
  r = probe({base(1), "--driver", "isapi", "--user", "admin", "--password", "ptzcov-demo",
             "--timeout", "5"});
  EXPECT_EQ(r.code, 1) << r.out;
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{base(1), "--driver", "dahua"},
        {base(0), "--channel", "2"},
        {base(0), "--basic"},
        {base(1), "--driver", "vapix", "--auth", "digest"},
        {base(1), "--driver", "vapix", "--profile", "P"},
        {base(1), "--driver", "vapix", "--channel", "0"},
        {base(1), "--digest", "md5"}}) {
    r = probe(bad);
    EXPECT_EQ(r.code, 2) << bad[1] << " " << bad.back() << ": " << r.err;
    EXPECT_NE(r.err.find("--"), std::string::npos) << r.err;
  }
}

}  // namespace
