// Scene parsing: the demo scene's contents and field-naming validation errors.
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "ptzcov/camsim/scene.hpp"

namespace {

using nlohmann::json;

json demo_json() {
  std::ifstream in(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
  return json::parse(in);
}

TEST(Scene, DemoSceneIsThePapersRoom) {
  const auto s = ptzcov::camsim::parse_scene(demo_json());
  EXPECT_EQ(s.room_max, Eigen::Vector3d(5, 6.5, 4));
  ASSERT_EQ(s.cameras.size(), 3u);
  ASSERT_EQ(s.tags.size(), 2u);
  for (const auto& c : s.cameras) {
    EXPECT_EQ(c.user, "admin");
    EXPECT_EQ(c.password, "ptzcov-demo");
    EXPECT_NEAR(c.cal.position.z(), 3.85, 1e-12);
    // Vertical angles of view 2.5 .. 28 degrees, as the paper's AUTODOMEs.
    EXPECT_NEAR(c.cal.zoom.alpha_hi(), 14.0 * std::numbers::pi / 180, 1e-12);
    EXPECT_NEAR(c.cal.zoom.alpha_lo(), 1.25 * std::numbers::pi / 180, 1e-12);
    // The initial pose is the scenario's view (reachable: the cameras look into the room).
    const auto m = ptzcov::drivers::to_model(c.cal, c.initial);
    EXPECT_GT(m.v.dot(c.direction), 1.0 - 1e-12);
    EXPECT_NEAR(m.alpha, c.half_angle, 1e-12);
  }
  // 120 deg/s over a 360-degree span of 2 native units.
  EXPECT_NEAR(s.cameras[0].pan_speed, 120.0 / 180.0, 1e-12);
}

std::string error_of(const json& j) {
  try {
    (void)ptzcov::camsim::parse_scene(j);
  } catch (const ptzcov::camsim::SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, ErrorsNameTheFieldAndTheReason) {
  auto j = demo_json();
  j["cameras"][1].erase("credentials");
  EXPECT_EQ(error_of(j), "cameras[1].credentials: missing");
  j = demo_json();
  j["cameras"][2]["zoom"]["speed_native_s"] = -1;
  EXPECT_EQ(error_of(j), "cameras[2].zoom.speed_native_s: must be > 0");
  j = demo_json();
  j["cameras"][0]["tilt"]["angle_deg"] = {-100, 0};
  EXPECT_EQ(error_of(j), "cameras[0]: tilt.angle: must lie within [-90, 90] degrees");
  j = demo_json();
  j["cameras"][0]["position"] = {0, 1, 3};
  EXPECT_EQ(error_of(j).rfind("cameras[0].position: must lie strictly inside", 0), 0u);
  j = demo_json();
  j["cameras"][1]["id"] = "cam1";
  EXPECT_EQ(error_of(j), "cameras[1].id: duplicate id");
  j = demo_json();
  j["tags"][0]["id"] = 600;
  EXPECT_EQ(error_of(j), "tags[0].id: must be an integer in 0..586 (tag36h11)");
  j = demo_json();
  j["cameras"][0]["lens"]["tele_vfov_deg"] = 40;
  EXPECT_EQ(error_of(j), "cameras[0].lens.tele_vfov_deg: must be below wide_vfov_deg");
  j = demo_json();
  j["environment"]["max"] = {5, 6.5};
  EXPECT_EQ(error_of(j), "environment.max: expected 3 numbers, got 2");
  j = demo_json();
  j["cameras"][0]["lens"]["zoom_ratoi"] = 12;  // a typo is refused, not ignored
  EXPECT_EQ(error_of(j).rfind("cameras[0].lens.zoom_ratoi: unknown field", 0), 0u) << error_of(j);
}

}  // namespace
