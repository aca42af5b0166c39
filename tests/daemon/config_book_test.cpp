// ConfigBook: the API's edits of the site configuration: validation by field, passwords kept
// and never shown, refused edits changing nothing.
#include <gtest/gtest.h>

#include <functional>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/config_book.hpp"
#include "ptzcov/daemon/service_error.hpp"

namespace ptzcov {
namespace {

using daemon::ConfigBook;
using nlohmann::json;

json camera(const std::string& id, double x, const std::string& password = "secret") {
  json c = json::parse(R"({
    "position": [0.2, 1, 3.8], "url": "http://127.0.0.1:9001/onvif/device_service",
    "user": "admin",
    "calibration": {"mount": {"yaw_deg": 0},
                    "pan": {"native": [-1, 1], "angle_deg": [-170, 170]},
                    "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
                    "zoom": {"table": [[0, 30], [1, 3]]}}})");
  c["id"] = id;
  c["position"][0] = x;
  if (!password.empty()) c["password"] = password;
  return c;
}

json site() {
  json doc = json::parse(R"({
    "environment": {"min": [0, 0, 0], "max": [5, 6, 4], "resolution": [10, 12, 8]},
    "model": {"sensing": "limited", "R": 4, "kappa": 3, "sigma": 1, "lambda": 2, "epsilon": 0.01},
    "cameras": []})");
  doc["cameras"].push_back(camera("a", 0.2));
  doc["cameras"].push_back(camera("b", 4.8));
  return doc;
}

// "code field" of the refusal, or "accepted".
std::string refusal(const std::function<void()>& edit) {
  try {
    edit();
  } catch (const daemon::ServiceError& e) {
    return std::string(e.code()) + " " + e.field();
  }
  return "accepted";
}

TEST(ConfigBook, ParsesTheDocumentAndNeverShowsPasswords) {
  const ConfigBook book(site());
  ASSERT_EQ(book.config().cameras.size(), 2u);
  EXPECT_EQ(book.config().cameras[1].password, "secret");
  EXPECT_EQ(book.document()["cameras"][0]["password"], "secret");
  for (const json& shown : {book.redacted()["cameras"][0], book.redacted_cameras()["cameras"][1],
                            book.redacted_camera("b")}) {
    EXPECT_FALSE(shown.contains("password")) << shown.dump();
    EXPECT_EQ(shown["password_set"], true);
  }
  EXPECT_EQ(refusal([&] { book.redacted_camera("zz"); }), "not_found ");
}

// What GET shows can be sent back: the password is kept while id and url stay the same, and
// dropped when the url changes (a new device must not receive the old device's secret).
TEST(ConfigBook, EchoedCamerasKeepTheirPasswordOnlyForTheSameDevice) {
  ConfigBook book(site());
  json doc = book.redacted();
  doc["cameras"][1]["url"] = "http://127.0.0.1:9009/onvif/device_service";
  book.replace(doc);
  EXPECT_EQ(book.config().cameras[0].password, "secret");
  EXPECT_EQ(book.config().cameras[1].password, "");
  EXPECT_FALSE(book.document()["cameras"][0].contains("password_set"));

  json edited = book.redacted_camera("a");
  edited["position"][0] = 0.5;
  const json stored = book.put_camera("a", edited);
  EXPECT_EQ(stored["password_set"], true);
  EXPECT_DOUBLE_EQ(book.config().cameras[0].calibration.position.x(), 0.5);
  EXPECT_EQ(book.config().cameras[0].password, "secret");
}

TEST(ConfigBook, RefusedEditsNameTheFieldAndChangeNothing) {
  ConfigBook book(site());
  const json before = book.document();
  EXPECT_EQ(refusal([&] { book.add_camera(camera("a", 1.0)); }), "conflict id");
  json bad = camera("c", -1.0);
  EXPECT_EQ(refusal([&] { book.add_camera(bad); }), "invalid position");
  bad = camera("c", 1.0);
  bad["calibration"]["zoom"]["table"] = json::array({json::array({0, 30})});
  EXPECT_EQ(refusal([&] { book.add_camera(bad); }).rfind("invalid calibration.zoom", 0), 0u);
  EXPECT_EQ(refusal([&] { book.put_camera("b", camera("a", 1.0)); }), "invalid id");
  EXPECT_EQ(refusal([&] { book.put_camera("zz", camera("zz", 1.0)); }), "not_found ");
  EXPECT_EQ(refusal([&] { book.remove_camera("zz"); }), "not_found ");
  json whole = site();
  whole["model"]["R"] = -1;
  EXPECT_EQ(refusal([&] { book.replace(whole); }), "invalid model.R");
  whole = site();
  whole["cameras"][1]["position"] = {9, 9, 9};
  EXPECT_EQ(refusal([&] { book.replace(whole); }), "invalid cameras[1].position");
  EXPECT_EQ(refusal([&] { book.replace(json::array()); }), "invalid ");
  EXPECT_EQ(book.document(), before);
}

TEST(ConfigBook, AddsReplacesAndRemovesCameras) {
  ConfigBook book(site());
  const json added = book.add_camera(camera("c", 2.5, ""));
  EXPECT_EQ(added["password_set"], false);
  ASSERT_EQ(book.config().cameras.size(), 3u);
  EXPECT_EQ(book.config().cameras[2].id, "c");
  book.remove_camera("a");
  ASSERT_EQ(book.config().cameras.size(), 2u);
  EXPECT_EQ(book.config().cameras[0].id, "b");
  EXPECT_EQ(book.document()["cameras"].size(), 2u);
  // The density is not part of the configuration document.
  json with_density = site();
  with_density["density"] = {{"base", 1}, {"gaussians", json::array()}};
  book.replace(with_density);
  EXPECT_FALSE(book.document().contains("density"));
}

// PUT /obstacles through the book: fields named as in the body, the box at fault for a camera
// inside it, and a refused list leaving the book as it was. Cameras a at (0.2, 1, 3.8) and b at
// (4.8, 1, 3.8); cells of 0.5 m.
TEST(ConfigBook, ObstaclesAreReplacedWholeAndRefusedByTheBodysField) {
  ConfigBook book(site());
  const json shelf = json::parse(R"({"min": [2, 2, 0], "max": [3, 4, 2]})");
  json list = json::array();
  list.push_back(shelf);
  book.replace_obstacles(list);
  EXPECT_EQ(book.obstacles()["obstacles"], list);
  EXPECT_EQ(book.document()["environment"]["obstacles"], list);
  ASSERT_EQ(book.config().obstacles.size(), 1u);
  EXPECT_EQ(book.config().obstacles[0].max[1], 4.0);

  const auto refused = [&](const char* boxes) {
    return refusal([&] { book.replace_obstacles(json::parse(boxes)); });
  };
  EXPECT_EQ(
      refused(R"([{"min": [2, 2, 0], "max": [3, 4, 2]}, {"min": [1, 1, 0], "max": [2, 0.5, 1]}])"),
      "invalid obstacles[1].max[1]");
  EXPECT_EQ(
      refused(
          R"([{"min": [1, 1, 0], "max": [2, 2, 1]}, {"min": [4.5, 0.5, 3.5], "max": [5, 1.5, 4]}])"),
      "invalid obstacles[1]");  // b stands in it
  EXPECT_EQ(refused(R"([{"min": [0, 0, 0], "max": [5, 6, 4]}])"), "invalid obstacles");
  EXPECT_EQ(refused(R"([{"min": [1, 1], "max": [2, 2, 1]}])"), "invalid obstacles[0].min");
  EXPECT_EQ(refused(R"([{"min": [1, 1, 0], "max": [2, 2, 1], "w": 1}])"), "invalid obstacles[0].w");
  EXPECT_EQ(refused(R"({"min": [1, 1, 0], "max": [2, 2, 1]})"), "invalid obstacles");
  json many = json::array();
  for (int k = 0; k < 257; ++k) many.push_back(shelf);
  EXPECT_EQ(refusal([&] { book.replace_obstacles(many); }), "invalid obstacles");
  many.erase(many.size() - 1);
  EXPECT_EQ(refusal([&] { book.replace_obstacles(many); }), "accepted");  // 256 is the cap
  book.replace_obstacles(list);
  EXPECT_EQ(book.obstacles()["obstacles"], list);  // as before every refusal
  book.replace_obstacles(json::array());
  EXPECT_TRUE(book.config().obstacles.empty());
}

}  // namespace
}  // namespace ptzcov
