// ptzcovd's configuration: the commented example and camsim's printed config parse; bad
// configurations report every problem by field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/config.hpp"

namespace ptzcov {
namespace {

using nlohmann::json;

TEST(Config, CommentedExampleParses) {
  const auto config =
      daemon::load_config_file(std::string(PTZCOV_SOURCE_DIR) + "/config/ptzcovd.example.json");
  ASSERT_EQ(config.cameras.size(), 1u);
  EXPECT_EQ(config.cameras[0].id, "cam1");
  EXPECT_EQ(config.cameras[0].url, "http://127.0.0.1:8081/onvif/device_service");
  EXPECT_EQ(config.api.host, "127.0.0.1");
  EXPECT_EQ(config.api.port, 8080);
  EXPECT_EQ(config.grid.cell_count(), 50 * 65 * 40);
  EXPECT_DOUBLE_EQ(config.cameras[0].params.kappa, 15.0);
  // Its tags section is the demo's: 0.35 m tag36h11, the paper's (33).
  EXPECT_TRUE(config.tags.enabled);
  EXPECT_EQ(config.tags.size_of("tag36h11", 0), 0.35);
  EXPECT_EQ(config.tags.weight, 10.0);
  EXPECT_EQ(config.tags.sigma, 0.8);
  EXPECT_TRUE(config.tags.scan_on_start);
}

// The tags section is checked with the rest: every problem, by field; none means no tags.
TEST(Config, TagsSectionIsValidatedByFieldWithTheRest) {
  json doc =
      json::parse(std::ifstream(std::string(PTZCOV_SOURCE_DIR) + "/config/ptzcovd.example.json"),
                  nullptr, true, /*ignore_comments=*/true);
  doc.erase("tags");
  EXPECT_FALSE(daemon::parse_config(doc).tags.enabled);
  doc["tags"] = json::parse(R"({"size_m": 0.2, "recheck_period_s": 2})");
  const auto tags = daemon::parse_config(doc).tags;
  EXPECT_TRUE(tags.enabled);
  EXPECT_EQ(tags.recheck_period_s, 2.0);
  doc["tags"]["density"] = {{"sigma", -1}};
  doc["api"] = {{"max_connections", 0}};
  try {
    daemon::parse_config(doc);
    FAIL() << "accepted";
  } catch (const daemon::ConfigError& e) {
    std::vector<std::string> fields;
    for (const auto& p : e.problems()) fields.push_back(p.field);
    EXPECT_EQ(fields, (std::vector<std::string>{"api.max_connections", "tags.density.sigma"}));
  }
}

// The simulator's printed configuration is a valid daemon configuration (a real process).
TEST(Config, CamsimPrintedConfigParses) {
  const std::string cmd = std::string(PTZCOV_BIN) + " camsim " + PTZCOV_SOURCE_DIR +
                          "/config/demo-scene.json --print-config";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  ASSERT_EQ(::pclose(pipe), 0);
  const auto config = daemon::parse_config(json::parse(text));
  ASSERT_EQ(config.cameras.size(), 3u);
  for (const auto& cam : config.cameras) {
    EXPECT_EQ(cam.user, "admin");
    EXPECT_EQ(cam.url.rfind("http://127.0.0.1:", 0), 0u);
  }
}

json valid() {
  return json::parse(R"({
    "environment": {"min": [0, 0, 0], "max": [5, 6, 4], "resolution": [10, 12, 8]},
    "model": {"sensing": "limited", "R": 4, "kappa": 3, "sigma": 1, "lambda": 2, "epsilon": 0.01},
    "density": {"base": 1, "gaussians": []},
    "cameras": [
      {"id": "a", "position": [0.2, 1, 3.8], "url": "http://127.0.0.1:9001/onvif/device_service",
       "calibration": {"mount": {"yaw_deg": 0},
                       "pan": {"native": [-1, 1], "angle_deg": [-170, 170]},
                       "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
                       "zoom": {"table": [[0, 30], [1, 3]]}}},
      {"id": "b", "position": [4.8, 1, 3.8], "url": "http://127.0.0.1:9002/onvif/device_service",
       "calibration": {"mount": {"yaw_deg": 180},
                       "pan": {"native": [0, 1], "angle_deg": [-90, 90]},
                       "tilt": {"native": [0, 1], "angle_deg": [-90, -10]},
                       "zoom": {"table": [[0, 25], [1, 2.5]]}}}
    ]})");
}

TEST(Config, ValidMinimalConfigUsesDefaults) {
  const auto config = daemon::parse_config(valid());
  EXPECT_EQ(config.cameras.size(), 2u);
  EXPECT_EQ(config.cameras[1].driver, "onvif");
  EXPECT_DOUBLE_EQ(config.loop.io_timeout_s, 3.0);
  EXPECT_EQ(config.api.port, 8080);
}

TEST(Config, EveryProblemIsListedByField) {
  json c = valid();
  c["model"]["R"] = -1;
  c["cameras"][0]["url"] = "ftp://camera";
  c["cameras"][1]["id"] = "a";
  c["cameras"][1]["calibration"]["zoom"]["table"] = json::array({json::array({0, 30})});
  c["loop"] = {{"io_timeout_s", 0}};
  c["api"] = {{"listen", "localhost"}, {"colour", "blue"}};
  c["extra"] = 1;
  try {
    daemon::parse_config(c);
    FAIL() << "accepted a bad configuration";
  } catch (const daemon::ConfigError& e) {
    std::vector<std::string> fields;
    for (const auto& p : e.problems()) fields.push_back(p.field);
    for (const char* want : {"model.R", "cameras[0].url", "loop.io_timeout_s", "extra"}) {
      EXPECT_NE(std::find(fields.begin(), fields.end(), want), fields.end())
          << want << " in " << e.what();
    }
    // The calibration problem is named inside camera 1's calibration.
    EXPECT_NE(std::string(e.what()).find("cameras[1].calibration"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("api."), std::string::npos) << e.what();
    EXPECT_GE(e.problems().size(), 6u) << e.what();
  }
}

// A member whose value is refused is reported once, for its value, never also as unknown; a
// member nobody reads is named with the list of the ones the section knows.
TEST(Config, RefusedValuesAreNotAlsoUnknownAndUnknownOnesListTheKnown) {
  json c = valid();
  c["cameras"][0]["kappa"] = "fifteen";
  c["cameras"][0]["lambda"] = -1;
  c["cameras"][0]["zoom"] = 2;
  c["api"] = {{"max_connections", 1.5}, {"tls", {{"certificate", 7}}}};
  c["loop"] = {{"retry_min_s", 5}, {"retry_max_s", 2}};
  c["colour"] = "blue";
  try {
    daemon::parse_config(c);
    FAIL() << "accepted a bad configuration";
  } catch (const daemon::ConfigError& e) {
    std::vector<std::string> fields;
    for (const auto& p : e.problems()) fields.push_back(p.field);
    const std::vector<std::string> want = {"cameras[0].kappa", "cameras[0].lambda",
                                           "cameras[0].zoom",  "api.max_connections",
                                           "loop.retry_max_s", "colour"};
    for (const auto& f : want)
      EXPECT_EQ(std::count(fields.begin(), fields.end(), f), 1) << f << " in " << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find("cameras[0].zoom: unknown field (known: id, driver, url"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("colour: unknown field (known: environment, model, density, cameras"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("cameras[0].kappa: expected a number, got string"), std::string::npos)
        << what;
    EXPECT_NE(what.find("cameras[0].lambda: must be >= 0"), std::string::npos) << what;
  }
}

TEST(Config, DuplicateIdsAndOutsidePositionsAreRejected) {
  json c = valid();
  c["cameras"][1]["id"] = "a";
  c["cameras"][0]["position"] = {-1, 1, 3.8};
  try {
    daemon::parse_config(c);
    FAIL();
  } catch (const daemon::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cameras[1].id: duplicate"), std::string::npos) << what;
    EXPECT_NE(what.find("cameras[0].position: outside the environment"), std::string::npos) << what;
  }
}

// The ONVIF driver speaks plain HTTP only: an https:// camera would pass the check and then be
// refused on every connect, so the check refuses it, naming the field and why.
TEST(Config, HttpsCameraUrlIsRefusedByTheCheck) {
  json c = valid();
  c["cameras"][1]["url"] = "https://127.0.0.1:9443/onvif/device_service";
  try {
    daemon::parse_config(c);
    FAIL() << "accepted an https:// camera URL the driver cannot use";
  } catch (const daemon::ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_EQ(e.problems()[0].field, "cameras[1].url");
    EXPECT_NE(e.problems()[0].reason.find("TLS"), std::string::npos) << e.what();
  }
}

// "digest" picks the HTTP Digest an ONVIF camera's driver answers; anything else is named.
TEST(Config, CameraDigestSettingIsAnyOrSha256) {
  json c = valid();
  EXPECT_EQ(daemon::parse_config(c).cameras[1].digest, "any");
  c["cameras"][1]["digest"] = "sha256";
  EXPECT_EQ(daemon::parse_config(c).cameras[1].digest, "sha256");
  for (const json& bad : {json("md5"), json("SHA-256"), json(true)}) {
    c["cameras"][1]["digest"] = bad;
    try {
      daemon::parse_config(c);
      FAIL() << "accepted \"digest\": " << bad.dump();
    } catch (const daemon::ConfigError& e) {
      ASSERT_EQ(e.problems().size(), 1u) << e.what();
      EXPECT_EQ(e.problems()[0].field, "cameras[1].digest");
      EXPECT_NE(e.problems()[0].reason.find(bad.is_string() ? "\"sha256\"" : "expected a string"),
                std::string::npos)
          << e.what();
    }
  }
  c["cameras"][1]["digest"] = "sha256";
  c["cameras"][1]["driver"] = "fake";
  c["cameras"][1].erase("url");
  try {
    daemon::parse_config(c);
    FAIL() << "accepted \"digest\" on a fake camera";
  } catch (const daemon::ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_EQ(e.problems()[0].field, "cameras[1].digest");
    EXPECT_NE(e.problems()[0].reason.find("only for"), std::string::npos) << e.what();
  }
}

// The api section's bounds are ApiConfig's own: the file check and the server (which extends the
// struct) refuse the same values with the same field names.
TEST(Config, ApiBoundsAreTheOptionsOwn) {
  json c = valid();
  c["api"] = {{"max_body_bytes", 100}, {"max_connections", 0}, {"idle_timeout_s", 1}};
  try {
    daemon::parse_config(c);
    FAIL() << "accepted api bounds ApiConfig refuses";
  } catch (const daemon::ConfigError& e) {
    std::vector<std::string> fields;
    for (const auto& p : e.problems()) fields.push_back(p.field);
    EXPECT_EQ(fields, (std::vector<std::string>{"api.max_body_bytes", "api.max_connections"}))
        << e.what();
  }
  daemon::ApiConfig api;
  EXPECT_TRUE(api.problems().empty());
  api.max_body_bytes = 100;
  api.tls_key = "/nonexistent/key.pem";
  std::vector<std::string> fields;
  for (const auto& p : api.problems()) fields.push_back(p.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"api.max_body_bytes", "api.tls", "api.tls.key"}));
}

// The connection-exhaustion settings are checked like the others: each refused value names its
// field and the reason, and good values are taken.
TEST(Config, PerPeerLimitAndHeadDeadlineAreCheckedByField) {
  const auto problems_of = [](const json& api) {
    json c = valid();
    c["api"] = api;
    try {
      daemon::parse_config(c);
    } catch (const daemon::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(problems_of({{"max_connections_per_peer", 0}}),
            "api.max_connections_per_peer: expected an integer in [1, 100000]");
  EXPECT_EQ(
      problems_of({{"max_connections_per_peer", 2.5}}).rfind("api.max_connections_per_peer: ", 0),
      0u);
  EXPECT_EQ(problems_of({{"header_timeout_s", -1}}), "api.header_timeout_s: must be > 0");
  EXPECT_EQ(problems_of({{"header_timeout_s", "soon"}}).rfind("api.header_timeout_s: ", 0), 0u);

  json c = valid();
  c["api"] = {{"max_connections_per_peer", 8}, {"header_timeout_s", 1.5}};
  const auto parsed = daemon::parse_config(c);
  EXPECT_EQ(parsed.api.max_connections_per_peer, 8);
  EXPECT_EQ(parsed.api.header_timeout_s, 1.5);
  const daemon::ApiConfig defaults;
  EXPECT_EQ(defaults.max_connections_per_peer, 32);
  EXPECT_EQ(defaults.header_timeout_s, 5.0);
  daemon::ApiConfig bad;
  bad.header_timeout_s = std::numeric_limits<double>::infinity();
  ASSERT_EQ(bad.problems().size(), 1u);
  EXPECT_EQ(bad.problems()[0].field, "api.header_timeout_s");
}

TEST(Config, TwoDimensionalEnvironmentIsRejected) {
  json c = valid();
  c["environment"] = {{"min", {0, 0}}, {"max", {1, 1}}, {"resolution", {4, 4}}};
  EXPECT_THROW(daemon::parse_config(c), daemon::ConfigError);
}

// environment.obstacles in the config file: a camera's mount inside a box and boxes covering
// every cell centre are problems by field, with the rest.
TEST(Config, ObstaclesRefuseACameraInsideAndCoveringEveryCell) {
  json doc =
      json::parse(std::ifstream(std::string(PTZCOV_SOURCE_DIR) + "/config/ptzcovd.example.json"),
                  nullptr, true, /*ignore_comments=*/true);
  const auto fields = [&](const char* boxes) {
    doc["environment"]["obstacles"] = json::parse(boxes);
    std::vector<std::string> out;
    try {
      const auto config = daemon::parse_config(doc);
      out.push_back("accepted " + std::to_string(config.obstacles.size()));
    } catch (const daemon::ConfigError& e) {
      for (const auto& p : e.problems()) out.push_back(p.field + ": " + p.reason);
    }
    return out;
  };
  // cam1 stands at [0.15, 1.0833, 3.85].
  EXPECT_EQ(fields(R"([{"min": [1, 1, 0], "max": [2, 2, 1]}])"),
            std::vector<std::string>{"accepted 1"});
  EXPECT_EQ(
      fields(R"([{"min": [1, 1, 0], "max": [2, 2, 1]}, {"min": [0.15, 1, 3], "max": [1, 2, 4]}])"),
      std::vector<std::string>{"cameras[0].position: inside environment.obstacles[1] (a "
                               "camera must stand outside every obstacle)"});
  // The last free cell centres (z = 3.95) covered by a second box; the camera is below them.
  EXPECT_EQ(
      fields(
          R"([{"min": [0, 0, 0], "max": [5, 6.5, 3.8]}, {"min": [0, 0, 3.9], "max": [5, 6.5, 4]}])"),
      std::vector<std::string>{"accepted 2"});
  const auto covered = fields(
      R"([{"min": [0, 0, 0], "max": [5, 6.5, 3.8]}, {"min": [0, 0, 3.8], "max": [5, 6.5, 4]}])");
  ASSERT_EQ(covered.size(), 2u);
  EXPECT_EQ(covered[0],
            "environment.obstacles: cover every cell centre of the environment (nothing is left to "
            "cover)");
  EXPECT_EQ(covered[1].rfind("cameras[0].position: inside environment.obstacles[1]", 0), 0u)
      << covered[1];
}

}  // namespace
}  // namespace ptzcov
