// The room's tags changed at run time over real loopback sockets: a tag put through one
// camera's port is seen there by the others' snapshots (decoded by the apriltag detector where
// camsim::project puts it), deleted ones vanish, bad bodies are refused naming the field.
#include <atomic>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "http_client.hpp"
#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/server.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/http_digest.hpp"
#include "ptzcov/soap/wsse.hpp"
#include "tag_detector.hpp"

namespace {

using camsim_test::Reply;
using nlohmann::json;
using ptzcov::drivers::NativePose;

constexpr const char* kUser = "admin";
constexpr const char* kPassword = "ptzcov-demo";
constexpr const char* kSnapshot = "/onvif/snapshot?profile=Profile_1";
constexpr double kDeg = std::numbers::pi / 180.0;

class CamsimTags : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
    for (int attempt = 0; attempt < 5 && !server_; ++attempt) {
      base_ = camsim_test::free_port_base(3);
      try {
        server_ = std::make_unique<ptzcov::camsim::Server>(
            scene_, ptzcov::camsim::ServerOptions{
                        "127.0.0.1", base_, {}, 2, [this] { return sim_time_.load(); }});
      } catch (const std::runtime_error&) {
        server_.reset();  // lost a race for the port: pick another base
      }
    }
    ASSERT_TRUE(server_);
    server_->start();
  }

  std::optional<Reply> admin(std::size_t cam, const char* method, const std::string& target,
                             const std::string& body = {}) {
    return camsim_test::request(base_ + static_cast<int>(cam), method, target, body,
                                {{"Content-Type", "application/json"}});
  }

  std::optional<Reply> put(std::size_t cam, int id, const std::string& body) {
    return admin(cam, "PUT", "/camsim/tags/" + std::to_string(id), body);
  }

  // GET /camsim/tags's body through camera `cam`'s port.
  std::string listing(std::size_t cam) {
    const auto r = admin(cam, "GET", "/camsim/tags");
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no reply");
    return r ? r->body : "";
  }

  // Sends the head to `pose` and lets the simulated clock run until it is there.
  void aim(std::size_t cam, const Eigen::Vector3d& at, double alpha) {
    const auto& c = scene_.cameras[cam];
    const NativePose pose = ptzcov::drivers::to_native(c.cal, at - c.cal.position, alpha);
    char xml[640];
    std::snprintf(xml, sizeof xml,
                  "<tptz:AbsoluteMove><tptz:ProfileToken>Profile_1</tptz:ProfileToken>"
                  "<tptz:Position><tt:PanTilt x=\"%.17g\" y=\"%.17g\"/><tt:Zoom x=\"%.17g\"/>"
                  "</tptz:Position></tptz:AbsoluteMove>",
                  pose.pan, pose.tilt, pose.zoom);
    const auto created = std::chrono::system_clock::now() +
                         std::chrono::duration_cast<std::chrono::system_clock::duration>(
                             std::chrono::duration<double>(c.clock_offset_s));
    const auto r = camsim_test::request(
        base_ + static_cast<int>(cam), "POST", "/onvif/ptz_service",
        ptzcov::soap::build_envelope(
            xml, ptzcov::soap::security_header_xml(
                     ptzcov::soap::make_username_token(kUser, kPassword, created))));
    ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "no reply");
    sim_time_ = sim_time_.load() + 1000.0;
  }

  // The camera's snapshot through HTTP Digest, decoded.
  cv::Mat snapshot(std::size_t cam) {
    const int port = base_ + static_cast<int>(cam);
    const auto first = camsim_test::request(port, "GET", kSnapshot);
    EXPECT_TRUE(first && first->status == 401);
    if (!first) return {};
    std::string joined, error;
    for (const auto& v : first->all("WWW-Authenticate")) joined += (joined.empty() ? "" : ", ") + v;
    const auto challenges = ptzcov::soap::parse_www_authenticate(joined, error);
    const auto chosen =
        challenges ? ptzcov::soap::select_digest_challenge(*challenges, error) : std::nullopt;
    EXPECT_TRUE(chosen.has_value()) << error;
    if (!chosen) return {};
    const auto jpeg = camsim_test::request(
        port, "GET", kSnapshot, {},
        {{"Authorization",
          ptzcov::soap::digest_authorization(*chosen, kUser, kPassword, "GET", kSnapshot, 1)}});
    EXPECT_TRUE(jpeg && jpeg->status == 200);
    if (!jpeg) return {};
    const std::vector<unsigned char> bytes(jpeg->body.begin(), jpeg->body.end());
    return cv::imdecode(bytes, cv::IMREAD_COLOR);
  }

  // Where the detector finds tag `id` in camera `cam`'s snapshot; nullopt when it does not.
  std::optional<Eigen::Vector2d> detected(std::size_t cam, int id) {
    std::optional<Eigen::Vector2d> at;
    int hits = 0;
    for (const auto& d : detector_.detect(snapshot(cam))) {
      if (d.id != id) continue;
      at = d.centre;
      ++hits;
    }
    EXPECT_LE(hits, 1) << "tag " << id << " seen twice by camera " << cam;
    return at;
  }

  // Where the camera's current pose projects a tag's centre; fails unless the whole tag,
  // white border included, is well inside the image.
  Eigen::Vector2d projected(std::size_t cam, const ptzcov::camsim::Tag& tag) {
    const auto& c = scene_.cameras[cam];
    const NativePose pose = server_->device(cam)->position();
    const double h = 0.5 * tag.size * 10.0 / 8.0;
    for (double sx : {-h, h}) {
      for (double sy : {-h, h}) {
        const auto p = ptzcov::camsim::project(
            c, pose, tag.position + tag.rotation * Eigen::Vector3d(sx, sy, 0));
        EXPECT_TRUE(p && p->x() > 4 && p->y() > 20 && p->x() < c.width - 4 && p->y() < c.height - 4)
            << "tag " << tag.id << " is not fully in camera " << cam << "'s view";
      }
    }
    return *ptzcov::camsim::project(c, pose, tag.position);
  }

  ptzcov::camsim::Scene scene_;
  std::atomic<double> sim_time_{0.0};
  int base_ = 0;
  std::unique_ptr<ptzcov::camsim::Server> server_;
  camsim_test::Detector detector_;
};

// A tag36h11 entry at `position`, face up with that yaw and pitch.
std::string tag_json(const Eigen::Vector3d& position, double yaw_deg, double pitch_deg) {
  return json{{"family", "tag36h11"},
              {"size_m", 0.35},
              {"position", {position.x(), position.y(), position.z()}},
              {"rotation", {{"yaw_deg", yaw_deg}, {"pitch_deg", pitch_deg}}}}
      .dump();
}

ptzcov::camsim::Tag parsed(const std::string& body, int id) {
  json j = json::parse(body);
  j["id"] = id;
  return ptzcov::camsim::parse_tag(j, "");
}

TEST_F(CamsimTags, ListsTheScenesTagsFromEveryPortAndItsEntriesPutBackUnchanged) {
  const std::string before = listing(0);
  const json list = json::parse(before).at("tags");
  ASSERT_EQ(list.size(), scene_.tags.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& t = scene_.tags[i];
    EXPECT_EQ(list[i].at("family"), "tag36h11");
    EXPECT_EQ(list[i].at("id"), t.id);
    EXPECT_EQ(list[i].at("size_m"), t.size);
    EXPECT_EQ(list[i].at("position"), json({t.position.x(), t.position.y(), t.position.z()}));
    const auto back = ptzcov::camsim::parse_tag(list[i], "");
    EXPECT_EQ(back.rotation, t.rotation);  // the matrix reads back exactly
    EXPECT_EQ(back.position, t.position);
  }
  EXPECT_EQ(listing(1), before);
  EXPECT_EQ(listing(2), before);
  // Replacing a tag by its own entry changes nothing, to the last bit.
  for (const auto& entry : list) {
    const auto r = put(1, entry.at("id").get<int>(), entry.dump());
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(json::parse(r->body), entry);
  }
  EXPECT_EQ(listing(2), before);
  // A new id, left out of the body (the path names it), is created and listed last.
  const auto created = put(2, 42, tag_json(Eigen::Vector3d(1.0, 2.0, 0.0), 30.0, 0.0));
  ASSERT_TRUE(created.has_value());
  EXPECT_EQ(created->status, 201) << created->body;
  const json now = json::parse(listing(0)).at("tags");
  ASSERT_EQ(now.size(), list.size() + 1);
  EXPECT_EQ(now.back().at("id"), 42);
  EXPECT_EQ(now.back().at("position"), json({1.0, 2.0, 0.0}));
  EXPECT_EQ(put(0, 42, tag_json(Eigen::Vector3d(1.5, 2.0, 0.0), 30.0, 0.0))->status, 200);
}

TEST_F(CamsimTags, MovedThroughOnePortIsSeenMovedInTheOtherCamerasSnapshots) {
  const auto original = scene_.tags[0];
  const std::string original_entry = json::parse(listing(0)).at("tags")[0].dump();
  // cam2 and cam3 look at tag 0's place with a 20-degree vertical angle of view.
  for (std::size_t cam : {1u, 2u}) aim(cam, original.position, 10.0 * kDeg);
  for (std::size_t cam : {1u, 2u}) {
    const auto at = detected(cam, original.id);
    ASSERT_TRUE(at.has_value()) << "camera " << cam;
    EXPECT_LT((*at - projected(cam, original)).norm(), 1.0) << "camera " << cam;
  }
  std::mt19937_64 rng(908);
  // Each move turns a quarter round the start, give or take, so that it is a move to see.
  std::uniform_real_distribution<double> turn(-0.4, 0.4), reach(0.15, 0.3), yaw(-180.0, 180.0),
      pitch(-20.0, 20.0);
  Eigen::Vector2d last[3];
  for (std::size_t cam : {1u, 2u}) last[cam] = projected(cam, original);
  for (int move = 0; move < 4; ++move) {
    const double a = move * std::numbers::pi / 2 + turn(rng);
    const Eigen::Vector3d position =
        original.position + reach(rng) * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    const std::string body = tag_json(position, yaw(rng), pitch(rng));
    const auto r = put(0, original.id, body);  // through cam1's port
    ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "no reply");
    const auto tag = parsed(body, original.id);
    for (std::size_t cam : {1u, 2u}) {
      const Eigen::Vector2d expected = projected(cam, tag);
      ASSERT_GT((expected - last[cam]).norm(), 10.0) << "move " << move << " too small to tell";
      last[cam] = expected;
      const auto at = detected(cam, original.id);
      ASSERT_TRUE(at.has_value()) << "move " << move << ", camera " << cam;
      EXPECT_LT((*at - expected).norm(), 1.0)
          << "move " << move << ", camera " << cam << ": decoded at " << at->transpose()
          << ", projected " << expected.transpose();
      std::printf("move %d camera %zu: decoded %.3f px from the projection\n", move, cam,
                  (*at - expected).norm());
    }
  }
  // Deleted through cam3's port: gone from both views and from the listing, tag 1 stays.
  const auto del = admin(2, "DELETE", "/camsim/tags/0");
  ASSERT_TRUE(del && del->status == 200) << (del ? del->body : "no reply");
  for (std::size_t cam : {1u, 2u}) {
    EXPECT_FALSE(detected(cam, original.id).has_value()) << "camera " << cam;
  }
  const json left = json::parse(listing(1)).at("tags");
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].at("id"), 1);
  // Put back as it was listed: created again, decoded where it started.
  const auto back = put(1, original.id, original_entry);
  ASSERT_TRUE(back && back->status == 201) << (back ? back->body : "no reply");
  for (std::size_t cam : {1u, 2u}) {
    const auto at = detected(cam, original.id);
    ASSERT_TRUE(at.has_value()) << "camera " << cam;
    EXPECT_LT((*at - projected(cam, original)).norm(), 1.0) << "camera " << cam;
  }
}

TEST_F(CamsimTags, BadTagsAreRefusedNamingTheFieldAndChangeNothing) {
  const std::string before = listing(0);
  struct Case {
    int id;
    std::string body;
    std::string error;  // what the error starts with
  };
  const std::vector<Case> cases = {
      {0, R"({"size_m": -0.2, "position": [1, 1, 0]})", "size_m: must be > 0"},
      {0, R"({"size_m": 0.2})", "position: missing"},
      {0, R"({"size_m": 0.2, "position": [1, 1]})", "position: expected 3 numbers, got 2"},
      {0, R"({"family": "tag25h9", "size_m": 0.2, "position": [1, 1, 0]})",
       "family: only tag36h11 is supported"},
      {0,
       R"({"size_m": 0.2, "position": [1, 1, 0], "rotation": {"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}})",
       "rotation.matrix: must be a rotation"},
      {0, R"({"size_m": 0.2, "position": [1, 1, 0], "rotation": {"yaw": 90}})",
       "rotation.yaw: unknown field"},
      {0, R"({"size_m": 0.2, "position": [1, 1, 0], "colour": "red"})", "colour: unknown field"},
      {0, R"({"id": 1, "size_m": 0.2, "position": [1, 1, 0]})",
       "id: must equal the id in the path (0)"},
      {587, R"({"size_m": 0.2, "position": [1, 1, 0]})",
       "id: must be an integer in 0..586 (tag36h11)"},
      {0, R"({"size_m": 0.2, "position": [1, 1, 0])", "(body): "},
      {0, R"([1, 2])", "expected an object"},
  };
  for (const auto& c : cases) {
    const auto r = put(static_cast<std::size_t>(c.id % 3), c.id, c.body);
    ASSERT_TRUE(r.has_value()) << c.body;
    EXPECT_EQ(r->status, 400) << c.body << " -> " << r->body;
    const std::string error = json::parse(r->body).at("error").get<std::string>();
    EXPECT_EQ(error.rfind(c.error, 0), 0u) << c.body << " -> " << error;
  }
  EXPECT_EQ(listing(1), before);
}

TEST_F(CamsimTags, DeletingAnAbsentIdIsNotFoundAndOtherPathsAreNoEndpoint) {
  const std::string before = listing(0);
  EXPECT_EQ(admin(0, "DELETE", "/camsim/tags/7")->status, 404);
  EXPECT_EQ(admin(1, "DELETE", "/camsim/tags/x")->status, 404);
  EXPECT_EQ(admin(1, "DELETE", "/camsim/tags/-1")->status, 404);
  EXPECT_EQ(
      admin(2, "PUT", "/camsim/tags/", tag_json(Eigen::Vector3d(1.0, 1.0, 0.0), 0.0, 0.0))->status,
      404);
  EXPECT_EQ(
      admin(2, "POST", "/camsim/tags", tag_json(Eigen::Vector3d(1.0, 1.0, 0.0), 0.0, 0.0))->status,
      404);
  EXPECT_EQ(admin(2, "GET", "/camsim/tags/1")->status, 404);
  EXPECT_EQ(listing(2), before);
  // Deleted once, then absent.
  EXPECT_EQ(admin(0, "DELETE", "/camsim/tags/1")->status, 200);
  EXPECT_EQ(admin(1, "DELETE", "/camsim/tags/1")->status, 404);
  EXPECT_EQ(json::parse(listing(2)).at("tags").size(), scene_.tags.size() - 1);
}

TEST_F(CamsimTags, SnapshotsTakenWhileATagMovesShowItWhollyAtOnePlaceOrTheOther) {
  const auto original = scene_.tags[0];
  aim(1, original.position, 10.0 * kDeg);
  const std::string at_a = tag_json(original.position + Eigen::Vector3d(0.2, 0.0, 0.0), 0.0, 0.0);
  const std::string at_b = tag_json(original.position + Eigen::Vector3d(-0.2, 0.1, 0.0), 45.0, 0.0);
  const Eigen::Vector2d a = projected(1, parsed(at_a, 0)), b = projected(1, parsed(at_b, 0));
  ASSERT_GT((a - b).norm(), 20.0);
  ASSERT_EQ(put(0, 0, at_a)->status, 200);
  std::atomic<bool> done{false};
  std::atomic<int> puts{0};
  std::thread mover([&] {
    for (int i = 0; !done; ++i) {
      const auto r = put(static_cast<std::size_t>(i % 3), 0, i % 2 ? at_a : at_b);
      if (r && r->status == 200) ++puts;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  int seen_a = 0, seen_b = 0;
  for (int shot = 0; shot < 16; ++shot) {
    const auto at = detected(1, 0);
    ASSERT_TRUE(at.has_value()) << "shot " << shot;
    const double da = (*at - a).norm(), db = (*at - b).norm();
    EXPECT_LT(std::min(da, db), 1.0) << "shot " << shot << ": decoded at " << at->transpose();
    (da < db ? seen_a : seen_b)++;
  }
  done = true;
  mover.join();
  std::printf("%d puts; tag seen %d times at A, %d at B\n", puts.load(), seen_a, seen_b);
  EXPECT_GT(puts.load(), 16);  // it moved while the shots were rendered
}

}  // namespace
