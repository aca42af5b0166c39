// Obstacles in camsim: the scene's environment.obstacles are validated with the field named,
// drawn in each camera's image where they project, hide what is behind them (the floor, and a tag
// from the apriltag detector, wholly or in part) and reach the printed ptzcovd configuration.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "ptzcov/camsim/ptzcovd_config.hpp"
#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/daemon/config.hpp"
#include "tag_detector.hpp"

namespace {

using nlohmann::json;
using ptzcov::camsim::Scene;
using ptzcov::camsim::SimCamera;
using ptzcov::camsim::Tag;
using ptzcov::drivers::NativePose;
namespace camsim = ptzcov::camsim;

constexpr double kDeg = std::numbers::pi / 180.0;

json demo_json() {
  return json::parse(std::ifstream(PTZCOV_SOURCE_DIR "/config/demo-scene.json"));
}

// The demo room with a shelf 2 m tall between cam1 (0.15, 1.08, 3.85) and tag 0 (2.6, 1.9, 0),
// the box of tests/ptzcovd/shelf-scene.json: it hides tag 0 from cam1 wholly, from cam2 in part
// and not from cam3 (each checked below with the core's segment test, not assumed).
json shelf_json() {
  json j = demo_json();
  j["environment"]["obstacles"] =
      json::parse(R"([{"min": [1.5, 0.6, 0], "max": [1.8, 2.3, 2.0]}])");
  return j;
}

std::string error_of(const json& j) {
  try {
    (void)camsim::parse_scene(j);
  } catch (const camsim::SceneError& e) {
    return e.what();
  }
  return "";
}

void save(const cv::Mat& image, const std::string& name) {
  const std::string dir = std::string(PTZCOV_TEST_OUTPUT) + "/camsim";
  std::filesystem::create_directories(dir);
  cv::imwrite(dir + "/" + name + ".png", image);
}

NativePose aimed(const SimCamera& cam, const Eigen::Vector3d& at, double alpha_deg) {
  return ptzcov::drivers::to_native(cam.cal, at - cam.cal.position, alpha_deg * kDeg);
}

// The tag's four outer corners (white border included) and its centre.
std::vector<Eigen::Vector3d> tag_points(const Tag& tag) {
  const double h = 0.5 * tag.size * 10.0 / 8.0;
  std::vector<Eigen::Vector3d> out{tag.position};
  for (double sx : {-h, h}) {
    for (double sy : {-h, h})
      out.push_back(tag.position + tag.rotation * Eigen::Vector3d(sx, sy, 0));
  }
  return out;
}

int hidden_points(const Scene& s, const SimCamera& cam, const Tag& tag) {
  int n = 0;
  for (const auto& x : tag_points(tag))
    n += ptzcov::coverage::clear_line_of_sight(s.obstacles, cam.cal.position, x) ? 0 : 1;
  return n;
}

const SimCamera& camera(const Scene& s, const std::string& id) {
  for (const auto& c : s.cameras)
    if (c.id == id) return c;
  throw std::logic_error("no camera " + id);
}

cv::Vec3b pixel_at(const cv::Mat& image, const Eigen::Vector2d& p) {
  return image.at<cv::Vec3b>(static_cast<int>(std::floor(p.y())),
                             static_cast<int>(std::floor(p.x())));
}

bool is_grey(const cv::Vec3b& px, int grey) {
  return px[0] == grey && px[1] == grey && px[2] == grey;
}

TEST(CamsimObstacles, TheSceneReadsThemAndItsErrorsNameTheField) {
  const Scene s = camsim::parse_scene(shelf_json());
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].min, Eigen::Vector3d(1.5, 0.6, 0.0));
  EXPECT_EQ(s.obstacles[0].max, Eigen::Vector3d(1.8, 2.3, 2.0));
  EXPECT_TRUE(camsim::parse_scene(demo_json()).obstacles.empty());

  json j = shelf_json();
  j["environment"]["obstacles"][0]["max"][2] = -1.0;
  EXPECT_EQ(error_of(j), "environment.obstacles[0].max[2]: must be >= min[2]");
  j = shelf_json();
  j["environment"]["obstacles"][0]["min"] = {1.5, 0.6};
  EXPECT_EQ(error_of(j).rfind("environment.obstacles[0].min: ", 0), 0u) << error_of(j);
  j = shelf_json();
  j["environment"]["obstacles"] = {{"min", {0, 0, 0}}};
  EXPECT_EQ(error_of(j).rfind("environment.obstacles: ", 0), 0u) << error_of(j);
  j = shelf_json();
  j["environment"]["obstacles"].push_back({{"min", {0, 0, 0}}});
  EXPECT_EQ(error_of(j), "environment.obstacles[1].max: missing");
  j = shelf_json();
  j["environment"]["obstacles"][0]["extra"] = 1;
  EXPECT_EQ(error_of(j).rfind("environment.obstacles[0].extra: ", 0), 0u) << error_of(j);
  // A camera in a box (closed: its face counts) sees nothing but the box.
  j = shelf_json();
  j["environment"]["obstacles"].push_back(
      json::parse(R"({"min": [0.1, 3.0, 3.5], "max": [0.3, 3.5, 3.85]})"));
  EXPECT_EQ(error_of(j),
            "cameras[1].position: inside environment.obstacles[1] (a camera must stand outside "
            "every obstacle)");
}

TEST(CamsimObstacles, BoxFacesAreDrawnWhereTheyProjectEachOrientationItsGrey) {
  const Scene shelf = camsim::parse_scene(shelf_json());
  const Scene empty = camsim::parse_scene(demo_json());
  // The greys differ per orientation (so that edges show).
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) EXPECT_NE(camsim::obstacle_grey(a), camsim::obstacle_grey(b));
  }
  struct Face {
    Eigen::Vector3d point;  // a face's centre
    int face;
  };
  const Face top{{1.65, 1.45, 2.0}, 5}, west{{1.5, 1.45, 1.0}, 0}, north{{1.65, 2.3, 1.0}, 3};
  // cam1 (y 1.08, under the box's y span) sees the top and the -x face; cam3 (y 5.42) the +y face.
  const std::vector<std::pair<std::string, std::vector<Face>>> views = {{"cam1", {top, west}},
                                                                        {"cam3", {top, north}}};
  int checked = 0;
  for (const auto& [id, faces] : views) {
    const SimCamera& cam = camera(shelf, id);
    const NativePose pose = aimed(cam, {1.65, 1.45, 1.2}, 14.0);
    const cv::Mat image = camsim::render(shelf, cam, pose);
    const cv::Mat without = camsim::render(empty, camera(empty, id), pose);
    save(image, "obstacle-" + id);
    for (const Face& f : faces) {
      const auto p = camsim::project(cam, pose, f.point);
      ASSERT_TRUE(p);
      ASSERT_GT(p->y(), 22.0);  // below the label
      ASSERT_LT(p->y(), cam.height);
      const cv::Vec3b got = pixel_at(image, *p);
      EXPECT_TRUE(is_grey(got, camsim::obstacle_grey(f.face)))
          << id << " face " << f.face << " at " << p->transpose() << ": " << got;
      EXPECT_FALSE(is_grey(pixel_at(without, *p), camsim::obstacle_grey(f.face)));
      ++checked;
    }
    // Every pixel: where its four sub-pixel rays (the renderer casts them at 2x) leave the room,
    // and whether the segment from the camera there meets the box (the core's test). Four clear:
    // the empty room's pixel exactly; four blocked: a box face's grey.
    int clear = 0, blocked = 0, face_grey = 0;
    const Eigen::Matrix3d rot = ptzcov::drivers::optical_rotation(cam.cal, pose);
    const double fpx = 0.5 * cam.height / std::tan(cam.cal.zoom.to_alpha(pose.zoom));
    const Eigen::Vector3d c = cam.cal.position;
    for (int row = 22; row < cam.height; ++row) {
      for (int col = 0; col < cam.width; ++col) {
        int meets = 0;
        for (double dy : {0.25, 0.75}) {
          for (double dx : {0.25, 0.75}) {
            const Eigen::Vector3d d =
                rot * Eigen::Vector3d((col + dx - 0.5 * cam.width) / fpx,
                                      (row + dy - 0.5 * cam.height) / fpx, 1.0);
            double t = std::numeric_limits<double>::infinity();
            for (int k = 0; k < 3; ++k) {
              if (d[k] != 0.0)
                t = std::min(t, ((d[k] > 0 ? shelf.room_max[k] : shelf.room_min[k]) - c[k]) / d[k]);
            }
            meets += ptzcov::coverage::clear_line_of_sight(shelf.obstacles, c, c + t * d) ? 0 : 1;
          }
        }
        const cv::Vec3b px = image.at<cv::Vec3b>(row, col);
        if (meets == 0) {
          ++clear;
          EXPECT_EQ(px, without.at<cv::Vec3b>(row, col))
              << id << " clear at " << col << ", " << row;
        } else if (meets == 4) {
          ++blocked;
          EXPECT_TRUE(px[0] == px[1] && px[1] == px[2]) << id << " box at " << col << ", " << row;
          for (int g = 0; g < 6; ++g) face_grey += is_grey(px, camsim::obstacle_grey(g)) ? 1 : 0;
        }
      }
    }
    std::printf("%s: %d pixels show the box (%d of them exactly a face's grey), %d the room\n",
                id.c_str(), blocked, face_grey, clear);
    EXPECT_GT(blocked, 5000) << id;
    EXPECT_GT(clear, 5000) << id;
    // Only where two faces share a pixel (an edge) is it a mixture.
    EXPECT_GT(face_grey, 0.98 * blocked) << id;
  }
  EXPECT_EQ(checked, 4);
}

TEST(CamsimObstacles, ABoxOutOfViewChangesNoPixel) {
  json j = demo_json();
  // Behind the cameras' backs, low in the x = 0 corner.
  j["environment"]["obstacles"] = json::parse(R"([{"min": [0, 6.0, 0], "max": [0.1, 6.4, 0.5]}])");
  const Scene far = camsim::parse_scene(j);
  const Scene empty = camsim::parse_scene(demo_json());
  for (std::size_t i = 0; i < empty.cameras.size(); ++i) {
    const NativePose pose = aimed(empty.cameras[i], empty.tags[0].position, 7.0);
    const cv::Mat a = camsim::render(far, far.cameras[i], pose);
    const cv::Mat b = camsim::render(empty, empty.cameras[i], pose);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << empty.cameras[i].id;
  }
}

TEST(CamsimObstacles, ATagBehindTheShelfIsNotDetectedByTheCameraItHidesItFrom) {
  const Scene shelf = camsim::parse_scene(shelf_json());
  const Scene empty = camsim::parse_scene(demo_json());
  const Tag& tag = shelf.tags.at(0);
  ASSERT_EQ(tag.id, 0);
  ASSERT_EQ(hidden_points(shelf, camera(shelf, "cam1"), tag), 5);  // every corner and the centre
  ASSERT_EQ(hidden_points(shelf, camera(shelf, "cam3"), tag), 0);
  camsim_test::Detector detector;
  const auto finds = [&](const std::vector<camsim_test::Detection>& found,
                         const Eigen::Vector2d& where) {
    for (const auto& d : found)
      if (d.id == tag.id && (d.centre - where).norm() < 2.0) return true;
    return false;
  };
  const Eigen::Vector3d aim = tag.position + Eigen::Vector3d(0.06, -0.04, 0.0);
  for (double alpha_deg : {7.0, 4.5}) {
    const std::string a = std::to_string(static_cast<int>(alpha_deg * 10));
    // cam1: hidden with the shelf, decoded in the empty room (the view is good otherwise).
    const SimCamera& cam1 = camera(shelf, "cam1");
    const NativePose p1 = aimed(cam1, aim, alpha_deg);
    const Eigen::Vector2d c1 = *camsim::project(cam1, p1, tag.position);
    const cv::Mat hidden = camsim::render(shelf, cam1, p1);
    save(hidden, "obstacle-cam1-tag0-hidden-a" + a);
    const auto in_shelf = detector.detect(hidden);
    for (const auto& d : in_shelf)
      EXPECT_NE(d.id, tag.id) << "cam1 decoded tag 0 through the shelf";
    EXPECT_TRUE(finds(detector.detect(camsim::render(empty, camera(empty, "cam1"), p1)), c1));
    // cam3 sees past the shelf: decoded at its projection.
    const SimCamera& cam3 = camera(shelf, "cam3");
    const NativePose p3 = aimed(cam3, aim, alpha_deg);
    const cv::Mat clear = camsim::render(shelf, cam3, p3);
    save(clear, "obstacle-cam3-tag0-clear-a" + a);
    EXPECT_TRUE(finds(detector.detect(clear), *camsim::project(cam3, p3, tag.position)))
        << "cam3 at alpha " << alpha_deg;
    // The shelf is in cam3's picture too: the pixels differ from the empty room's.
    EXPECT_GT(cv::norm(clear, camsim::render(empty, camera(empty, "cam3"), p3), cv::NORM_INF), 0.0);
  }
}

// cam2 sees tag 0 over the shelf's +y edge: half the tag (two corners) hidden. Per pixel, from the
// core's segment test at the four sub-pixel rays the renderer casts (it renders at 2x): a pixel
// whose four rays reach the tag unobstructed is exactly the empty room's (the tag as drawn
// there), one whose four rays meet the box first is exactly the shelf room's without tags.
TEST(CamsimObstacles, AHalfHiddenTagIsDrawnWhereItIsVisibleAndTheShelfElsewhere) {
  const Scene shelf = camsim::parse_scene(shelf_json());
  const Scene empty = camsim::parse_scene(demo_json());
  const Tag& tag = shelf.tags.at(0);
  const SimCamera& cam = camera(shelf, "cam2");
  ASSERT_EQ(hidden_points(shelf, cam, tag), 2);
  const NativePose pose = aimed(cam, tag.position, 4.5);
  const cv::Mat with_box = camsim::render(shelf, cam, pose);
  const cv::Mat no_box = camsim::render(empty, camera(empty, "cam2"), pose);
  const cv::Mat no_tags = camsim::render(shelf, {}, cam, pose);
  save(with_box, "obstacle-cam2-tag0-half");
  const Eigen::Matrix3d rot = ptzcov::drivers::optical_rotation(cam.cal, pose);
  const double f = 0.5 * cam.height / std::tan(cam.cal.zoom.to_alpha(pose.zoom));
  // Inside the tag's square (border included) with a margin of one bit cell.
  const double h = 0.5 * tag.size * 10.0 / 8.0 - tag.size / 8.0;
  const Eigen::Vector3d c = cam.cal.position;
  int visible = 0, hidden = 0, dark = 0, bright = 0;
  for (int row = 22; row < cam.height; ++row) {
    for (int col = 0; col < cam.width; ++col) {
      int inside = 0, blocked = 0;
      for (double dy : {0.25, 0.75}) {
        for (double dx : {0.25, 0.75}) {
          const Eigen::Vector3d d = rot * Eigen::Vector3d((col + dx - 0.5 * cam.width) / f,
                                                          (row + dy - 0.5 * cam.height) / f, 1.0);
          if (d.z() >= 0) continue;
          const Eigen::Vector3d x = c + (-c.z() / d.z()) * d;  // on the floor, the tag's plane
          const Eigen::Vector3d local = tag.rotation.transpose() * (x - tag.position);
          if (std::abs(local.x()) > h || std::abs(local.y()) > h) continue;
          ++inside;
          blocked += ptzcov::coverage::clear_line_of_sight(shelf.obstacles, c, x) ? 0 : 1;
        }
      }
      if (inside < 4) continue;
      const cv::Vec3b px = with_box.at<cv::Vec3b>(row, col);
      if (blocked == 0) {
        ++visible;
        EXPECT_EQ(px, no_box.at<cv::Vec3b>(row, col)) << "visible at " << col << ", " << row;
        dark += px[0] < 60 ? 1 : 0;
        bright += px[0] > 200 ? 1 : 0;
      } else if (blocked == 4) {
        ++hidden;
        EXPECT_EQ(px, no_tags.at<cv::Vec3b>(row, col)) << "hidden at " << col << ", " << row;
      }
    }
  }
  std::printf(
      "cam2 on tag 0 behind the shelf's edge: %d tag pixels drawn (%d dark, %d bright), "
      "%d hidden by the shelf\n",
      visible, dark, bright, hidden);
  EXPECT_GT(visible, 500);
  EXPECT_GT(hidden, 500);
  // What shows is the tag's pattern, black and white.
  EXPECT_GT(dark, 100);
  EXPECT_GT(bright, 100);
}

// A tag lying on the shelf's top face is in front of the shelf, not behind it (the renderer's
// 0.1 mm on-face allowance): cam1 decodes it at its projection, and its pixels are not the top's
// grey.
TEST(CamsimObstacles, ATagLyingOnTheShelfIsDrawnOnIt) {
  json j = shelf_json();
  j["tags"].push_back(json::parse(R"({"id": 5, "size_m": 0.2, "position": [1.65, 1.45, 2.0]})"));
  const Scene s = camsim::parse_scene(j);
  const SimCamera& cam = camera(s, "cam1");
  const Tag& tag = s.tags.back();
  camsim_test::Detector detector;
  for (double alpha_deg : {7.0, 4.5}) {
    const NativePose pose = aimed(cam, tag.position + Eigen::Vector3d(0.03, -0.02, 0), alpha_deg);
    const cv::Mat image = camsim::render(s, cam, pose);
    save(image, "obstacle-cam1-tag-on-shelf-a" + std::to_string(static_cast<int>(alpha_deg * 10)));
    const Eigen::Vector2d at = *camsim::project(cam, pose, tag.position);
    bool found = false;
    for (const auto& d : detector.detect(image))
      found = found || (d.id == 5 && (d.centre - at).norm() < 2.0);
    EXPECT_TRUE(found) << "alpha " << alpha_deg;
    // The white border's middle, between the black square and the tag's edge.
    const double border = 0.5 * tag.size * 9.0 / 8.0;
    const auto white = camsim::project(cam, pose, tag.position + Eigen::Vector3d(border, 0, 0));
    EXPECT_EQ(pixel_at(image, *white), cv::Vec3b(255, 255, 255));
  }
}

TEST(CamsimObstacles, ThePrintedDaemonConfigurationCarriesThem) {
  const Scene s = camsim::parse_scene(shelf_json());
  for (bool find_tags : {false, true}) {
    const json config = camsim::ptzcovd_config(s, "127.0.0.1", 8081, {}, find_tags);
    EXPECT_EQ(config["environment"]["obstacles"], shelf_json()["environment"]["obstacles"]);
    const auto parsed = ptzcov::daemon::parse_config(config);
    ASSERT_EQ(parsed.obstacles.size(), 1u);
    EXPECT_EQ(parsed.obstacles[0].min, s.obstacles[0].min);
    EXPECT_EQ(parsed.obstacles[0].max, s.obstacles[0].max);
  }
}

}  // namespace
