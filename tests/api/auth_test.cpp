// Roles on the REST routes, and the stream's token carriers: a Sec-WebSocket-Protocol entry
// (echoed back, as browsers require) or the token query parameter; wrong ones are refused at the
// handshake, before any state is sent.
#include <gtest/gtest.h>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

using nlohmann::json;

TEST(ApiAuth, RolesAreOrdered) {
  Harness h({});
  json density = h.get("/api/v1/density").json();
  density.erase("events");  // GET shows them; PUT replaces base and Gaussians only
  const json config = h.get("/api/v1/config").json();
  EXPECT_EQ(h.get("/api/v1/state", kViewer).status, 200);
  EXPECT_EQ(h.get("/api/v1/metrics", kViewer).status, 200);
  EXPECT_EQ(h.send("PUT", "/api/v1/density", density, kViewer).status, 403);
  EXPECT_EQ(h.send("PUT", "/api/v1/density", density, kOperator).status, 200);
  EXPECT_EQ(h.send("PUT", "/api/v1/density", density, kAdmin).status, 200);
  EXPECT_EQ(h.send("POST", "/api/v1/control/pause", nullptr, kOperator).status, 200);
  EXPECT_EQ(h.send("PUT", "/api/v1/config", config, kOperator).status, 403);
  // The config as GET returns it (no passwords) is accepted back: passwords are kept.
  const auto put = h.send("PUT", "/api/v1/config", config, kAdmin);
  EXPECT_EQ(put.status, 200) << put.body;
  EXPECT_TRUE(put.json().at("cameras").at(0).at("password_set").get<bool>());
}

TEST(ApiAuth, BearerSchemeIsCaseInsensitive) {
  Harness h({});
  EXPECT_EQ(request(h.port(), "GET", "/api/v1/state", {}, {{"Authorization", "bearer " + kViewer}})
                .status,
            200);
  EXPECT_EQ(request(h.port(), "GET", "/api/v1/state", {}, {{"Authorization", "BEARER  " + kViewer}})
                .status,
            200);
  EXPECT_EQ(request(h.port(), "GET", "/api/v1/state", {}, {{"Authorization", "Bearer"}}).status,
            401);
}

void expect_state_first(WsClient& ws) {
  const auto first = ws.read(std::chrono::seconds(10));
  ASSERT_TRUE(first) << ws.error();
  const json m = json::parse(*first);
  EXPECT_EQ(m.at("type"), "state");
  EXPECT_EQ(m.at("state").at("cameras").size(), 3u);
}

TEST(ApiAuth, StreamTokenInTheSubprotocol) {
  Harness h({});
  WsClient ws(h.port(), {.protocols = {"bearer." + kViewer}});
  ASSERT_TRUE(ws.open()) << ws.error();
  EXPECT_EQ(ws.accepted_protocol(), "bearer." + kViewer);
  expect_state_first(ws);

  WsClient named(h.port(), {.protocols = {"ptzcov.v1", "bearer." + kAdmin}});
  ASSERT_TRUE(named.open()) << named.error();
  EXPECT_EQ(named.accepted_protocol(), "ptzcov.v1");
  expect_state_first(named);
}

TEST(ApiAuth, StreamTokenInTheQuery) {
  Harness h({});
  WsClient ws(h.port(), {.target = "/api/v1/stream?token=" + kOperator});
  ASSERT_TRUE(ws.open()) << ws.error();
  EXPECT_EQ(ws.accepted_protocol(), "");
  expect_state_first(ws);
  WsClient header(h.port(), {.headers = bearer(kViewer)});
  ASSERT_TRUE(header.open()) << header.error();
  expect_state_first(header);
}

TEST(ApiAuth, WrongStreamTokensAreRefusedAtTheHandshake) {
  Harness h({});
  WsClient none(h.port(), {});
  EXPECT_FALSE(none.open());
  EXPECT_EQ(none.refused_status(), 401);
  WsClient bad_protocol(h.port(), {.protocols = {"bearer.not-the-right-token-123"}});
  EXPECT_FALSE(bad_protocol.open());
  EXPECT_EQ(bad_protocol.refused_status(), 401);
  WsClient bad_query(h.port(), {.target = "/api/v1/stream?token=not-the-right-token-123"});
  EXPECT_FALSE(bad_query.open());
  EXPECT_EQ(bad_query.refused_status(), 401);
  // A plain GET of the stream is not an upgrade.
  EXPECT_EQ(h.get("/api/v1/stream").status, 426);
}

}  // namespace
}  // namespace ptzcov::api_test
