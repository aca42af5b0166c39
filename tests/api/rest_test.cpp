// The routes doing their job: status codes, bodies, headers, keep-alive, static files.
#include <gtest/gtest.h>

#include <functional>

#include "harness.hpp"
#include "ptzcov/api/routes.hpp"

namespace ptzcov::api_test {
namespace {

using nlohmann::json;

bool mentions_password(const json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "password" || mentions_password(*it)) return true;
    }
  } else if (j.is_array()) {
    for (const auto& x : j)
      if (mentions_password(x)) return true;
  }
  return false;
}

TEST(ApiRest, HealthNeedsNoTokenAndStateIsTheServicesText) {
  Harness h({});
  const auto health = request(h.port(), "GET", "/api/v1/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.json().at("status"), "ok");
  const auto state = h.get("/api/v1/state");
  EXPECT_EQ(state.status, 200);
  EXPECT_EQ(*state.header("Content-Type"), "application/json");
  EXPECT_EQ(state.body, *h.service().state_text());
  EXPECT_EQ(state.json().at("cameras").size(), 3u);
  const auto doc = h.get("/api/v1/openapi.json");
  EXPECT_EQ(doc.status, 200);
  EXPECT_EQ(doc.body, std::string(api::openapi_document()));
}

TEST(ApiRest, PasswordsAreNeverReturned) {
  Harness h({});
  for (const char* target : {"/api/v1/config", "/api/v1/cameras", "/api/v1/cameras/cam1"}) {
    const auto r = h.get(target);
    ASSERT_EQ(r.status, 200) << target << r.body;
    EXPECT_FALSE(mentions_password(r.json())) << target << r.body;
    EXPECT_EQ(r.body.find("ptzcov-demo"), std::string::npos) << target;
  }
  EXPECT_TRUE(h.get("/api/v1/cameras/cam1").json().at("password_set").get<bool>());
}

TEST(ApiRest, CameraLifecycle) {
  Harness h({});
  json cam = h.get("/api/v1/cameras/cam1").json();
  cam.erase("password_set");
  cam["id"] = "cam9";
  cam["url"] = "http://127.0.0.1:9/onvif/device_service";
  cam["password"] = "secret-9";
  const auto created = h.send("POST", "/api/v1/cameras", cam);
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(*created.header("Location"), "/api/v1/cameras/cam9");
  EXPECT_EQ(created.json().at("id"), "cam9");
  EXPECT_FALSE(mentions_password(created.json()));
  EXPECT_EQ(h.get("/api/v1/cameras").json().at("cameras").size(), 4u);

  cam.erase("password");
  cam["user"] = "operator";
  const auto replaced = h.send("PUT", "/api/v1/cameras/cam9", cam);
  ASSERT_EQ(replaced.status, 200) << replaced.body;
  EXPECT_EQ(replaced.json().at("user"), "operator");
  EXPECT_TRUE(replaced.json().at("password_set").get<bool>());  // kept: same url

  const auto deleted = h.send("DELETE", "/api/v1/cameras/cam9", nullptr);
  EXPECT_EQ(deleted.status, 204);
  EXPECT_TRUE(deleted.body.empty());
  EXPECT_EQ(h.get("/api/v1/cameras/cam9").status, 404);
}

TEST(ApiRest, DensityGaussiansAndEvents) {
  Harness h({});
  const auto put =
      h.send("PUT", "/api/v1/density",
             {{"base", 0.5}, {"gaussians", {{{"mean", {1, 1, 0}}, {"sigma", 0.5}, {"weight", 3}}}}},
             kOperator);
  ASSERT_EQ(put.status, 200) << put.body;
  EXPECT_EQ(put.json().at("base"), 0.5);
  EXPECT_EQ(put.json().at("gaussians").size(), 1u);

  const auto g = h.send("POST", "/api/v1/density/gaussians",
                        {{"mean", {2, 3, 0}}, {"sigma", 0.7}, {"weight", 4}}, kOperator);
  ASSERT_EQ(g.status, 201) << g.body;
  const std::string id = g.json().at("id");
  EXPECT_EQ(h.get("/api/v1/density").json().at("gaussians").size(), 2u);
  EXPECT_EQ(h.send("DELETE", "/api/v1/density/gaussians/" + id, nullptr, kOperator).status, 204);
  EXPECT_EQ(h.get("/api/v1/density").json().at("gaussians").size(), 1u);

  const auto e =
      h.send("POST", "/api/v1/events",
             {{"position", {2, 2, 0}}, {"sigma", 0.5}, {"weight", 5}, {"ttl_s", 600}}, kOperator);
  ASSERT_EQ(e.status, 201) << e.body;
  EXPECT_TRUE(e.json().contains("expires_at_ms"));
  EXPECT_EQ(h.get("/api/v1/density").json().at("events").size(), 1u);
}

TEST(ApiRest, ControlAnswersWithThePausedFlag) {
  Harness h({});
  const auto p = h.send("POST", "/api/v1/control/pause", nullptr, kOperator);
  EXPECT_EQ(p.status, 200);
  EXPECT_EQ(p.json(), json({{"paused", true}}));
  const auto s = h.send("POST", "/api/v1/control/step", nullptr, kOperator);
  EXPECT_EQ(s.status, 200);
  EXPECT_TRUE(s.json().contains("paused"));
  const auto r = h.send("POST", "/api/v1/control/resume", nullptr, kOperator);
  EXPECT_EQ(r.json(), json({{"paused", false}}));
}

TEST(ApiRest, CoverageBeforeAnyIterationIsUnavailable) {
  Harness h({});
  const auto r = h.get("/api/v1/coverage");
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(r.json().at("error").at("code"), "unavailable");
}

TEST(ApiRest, KeepAliveAndConnectionClose) {
  Harness h({});
  Connection c(h.port());
  for (int i = 0; i < 3; ++i) {
    const auto r = c.request("GET", "/api/v1/health");
    EXPECT_EQ(r.status, 200);
    EXPECT_EQ(r.header("Connection"), nullptr);  // HTTP/1.1: keep-alive is implied
  }
  const auto last = c.request("GET", "/api/v1/health", {}, {{"Connection", "close"}});
  EXPECT_EQ(last.status, 200);
  ASSERT_TRUE(last.header("Connection"));
  EXPECT_EQ(*last.header("Connection"), "close");
  EXPECT_TRUE(c.closed_within(std::chrono::seconds(10)));
}

TEST(ApiRest, ExpectContinueGetsAnInterimResponse) {
  Harness h({});
  const std::string body = R"({"mean": [1, 1, 0], "sigma": 0.5, "weight": 1})";
  const std::string received = raw_exchange(
      h.port(), "POST /api/v1/density/gaussians HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                    kOperator +
                    "\r\nContent-Type: application/json\r\nExpect: 100-continue\r\nConnection: "
                    "close\r\nContent-Length: " +
                    std::to_string(body.size()) + "\r\n\r\n" + body);
  ASSERT_EQ(received.rfind("HTTP/1.1 100 Continue\r\n", 0), 0u) << received;
  EXPECT_NE(received.find("HTTP/1.1 201 Created\r\n"), std::string::npos) << received;
}

TEST(ApiRest, StaticFilesWithTheirTypes) {
  Harness h({});
  const auto index = request(h.port(), "GET", "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(*index.header("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(index.body, "<!doctype html><title>ptzcov</title>\n");
  EXPECT_EQ(*request(h.port(), "GET", "/app.js").header("Content-Type"),
            "text/javascript; charset=utf-8");
  EXPECT_EQ(*request(h.port(), "GET", "/style.css?v=2").header("Content-Type"),
            "text/css; charset=utf-8");
  const auto dir = request(h.port(), "GET", "/sub");
  EXPECT_EQ(dir.status, 301);
  EXPECT_EQ(*dir.header("Location"), "/sub/");
  EXPECT_EQ(request(h.port(), "GET", "/sub/").body, "<p>sub</p>\n");
  EXPECT_EQ(request(h.port(), "GET", "/%73ub/index.html").body, "<p>sub</p>\n");  // %73 = s
}

TEST(ApiRest, WithoutAWebRootTheRootIsA404) {
  for (const std::string root : {"", "/nonexistent/ptzcov-web"}) {
    Harness h({.server = [root](api::ServerOptions& o) { o.web_root = root; }});
    const auto r = request(h.port(), "GET", "/");
    EXPECT_EQ(r.status, 404) << root;
    EXPECT_EQ(r.json().at("error").at("code"), "not_found");
    EXPECT_EQ(h.get("/api/v1/health").status, 200);
  }
}

// The server checks its options with the configuration's own bounds, naming the same fields.
TEST(ApiRest, StartRefusesOptionsTheConfigurationWouldRefuse) {
  Harness h({});
  api::ServerOptions options;
  options.port = 0;
  options.max_header_bytes = 100;
  api::Server server(h.service(), options);
  try {
    server.start();
    FAIL() << "started with max_header_bytes 100";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("api.max_header_bytes"), std::string::npos) << e.what();
  }
}

TEST(ApiRest, StartNamesTheAddressItCannotBind) {
  Harness h({});
  api::ServerOptions same_port;
  same_port.port = h.port();
  api::Server second(h.service(), same_port);
  try {
    second.start();
    FAIL() << "a second server bound the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(h.port())),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ptzcov::api_test
