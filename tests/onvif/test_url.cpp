// URL parsing and rebasing of advertised addresses (ptzcov_http, used by every driver).
#include <gtest/gtest.h>

#include "ptzcov/http/url.hpp"

using namespace ptzcov::http;

TEST(Url, ParsesHostPortAndTarget) {
  std::string error;
  auto u = parse_url("http://127.0.0.1:8080/onvif/device_service", error);
  ASSERT_TRUE(u) << error;
  EXPECT_EQ(u->host, "127.0.0.1");
  EXPECT_EQ(u->port, 8080);
  EXPECT_EQ(u->target, "/onvif/device_service");
  u = parse_url("HTTP://cam?x=1#frag", error);
  ASSERT_TRUE(u) << error;
  EXPECT_EQ(u->port, 80);
  EXPECT_EQ(u->target, "/?x=1");
  u = parse_url("http://user:pw@[::1]:81", error);
  ASSERT_TRUE(u) << error;
  EXPECT_EQ(u->host, "::1");
  EXPECT_EQ(u->to_string(), "http://[::1]:81/");
}

TEST(Url, RejectsBadInput) {
  std::string error;
  EXPECT_FALSE(parse_url("127.0.0.1:80", error));
  EXPECT_FALSE(parse_url("https://127.0.0.1/", error));
  EXPECT_NE(error.find("https"), std::string::npos);
  EXPECT_FALSE(parse_url("http://127.0.0.1:0/", error));
  EXPECT_FALSE(parse_url("http://127.0.0.1:99999/", error));
  EXPECT_FALSE(parse_url("http://:80/", error));
  EXPECT_FALSE(parse_url("http://[::1/", error));
}
