// /metrics: every line is a comment or `name{labels} value` in the text exposition format,
// families are typed, the counters move with the requests, and labels stay bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

struct Sample {
  std::string name, labels;
  double value;
};

bool name_char(char c, bool first, bool colon) {
  const bool alpha =
      (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || (colon && c == ':');
  return alpha || (!first && c >= '0' && c <= '9');
}

// A metric (colon: true) or label name at the front of `s`; consumed. Empty when there is none.
std::string take_name(std::string_view& s, bool colon) {
  std::size_t n = 0;
  while (n < s.size() && name_char(s[n], n == 0, colon)) ++n;
  std::string out(s.substr(0, n));
  s.remove_prefix(n);
  return out;
}

// `name{label="value",...} value`, the exposition format's sample line (no timestamp).
std::optional<Sample> parse_sample(std::string_view s) {
  Sample out;
  out.name = take_name(s, true);
  if (out.name.empty()) return std::nullopt;
  if (!s.empty() && s.front() == '{') {
    const std::string_view start = s.substr(1);
    s.remove_prefix(1);
    for (;;) {
      if (take_name(s, false).empty() || s.size() < 2 || s[0] != '=' || s[1] != '"')
        return std::nullopt;
      s.remove_prefix(2);
      while (!s.empty() && s.front() != '"')
        s.remove_prefix(s.front() == '\\' && s.size() > 1 ? 2 : 1);
      if (s.empty()) return std::nullopt;
      s.remove_prefix(1);  // the closing quote
      if (!s.empty() && s.front() == ',') {
        s.remove_prefix(1);
        continue;
      }
      if (s.empty() || s.front() != '}') return std::nullopt;
      out.labels = std::string(start.substr(0, start.size() - s.size()));
      s.remove_prefix(1);
      break;
    }
  }
  if (s.size() < 2 || s.front() != ' ') return std::nullopt;
  const std::string v(s.substr(1));
  if (v == "+Inf") {
    out.value = HUGE_VAL;
  } else if (v == "-Inf") {
    out.value = -HUGE_VAL;
  } else if (v == "NaN") {
    out.value = NAN;
  } else {
    char* end = nullptr;
    out.value = std::strtod(v.c_str(), &end);
    if (v.empty() || end != v.c_str() + v.size()) return std::nullopt;
  }
  return out;
}

// Parses the page, failing the test on any malformed line.
std::vector<Sample> parse(const std::string& text, std::map<std::string, std::string>& types) {
  static const std::set<std::string> kTypes{"counter", "gauge", "histogram", "summary", "untyped"};
  std::vector<Sample> out;
  EXPECT_TRUE(!text.empty() && text.back() == '\n');
  std::size_t start = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end == std::string::npos ? text.size() : end + 1;
    if (line.rfind("# TYPE ", 0) == 0) {
      std::string_view rest = std::string_view(line).substr(7);
      const std::string name = take_name(rest, true);
      const bool ok = !name.empty() && rest.size() > 1 && rest.front() == ' ' &&
                      kTypes.count(std::string(rest.substr(1)));
      EXPECT_TRUE(ok) << "malformed TYPE line: [" << line << "]";
      if (ok) types[name] = std::string(rest.substr(1));
    } else if (line.rfind("# HELP ", 0) == 0) {
      std::string_view rest = std::string_view(line).substr(7);
      EXPECT_FALSE(take_name(rest, true).empty()) << line;
    } else if (auto sample = parse_sample(line)) {
      out.push_back(std::move(*sample));
    } else {
      ADD_FAILURE() << "malformed line: [" << line << "]";
    }
  }
  return out;
}

double find(const std::vector<Sample>& samples, const std::string& name,
            const std::string& labels = "") {
  for (const auto& s : samples)
    if (s.name == name && s.labels == labels) return s.value;
  return 0.0;
}

TEST(ApiMetrics, ParseAndCountRequests) {
  Harness h({});
  const auto first = h.get("/api/v1/metrics");
  ASSERT_EQ(first.status, 200);
  EXPECT_EQ(*first.header("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  std::map<std::string, std::string> types;
  const auto before = parse(first.body, types);
  for (const char* name :
       {"ptzcov_iterations_total", "ptzcov_coverage_H", "ptzcov_cameras_online",
        "ptzcov_cameras_total", "ptzcov_camera_io_errors_total", "ptzcov_paused",
        "ptzcov_converged", "ptzcov_last_iteration_seconds", "ptzcov_websocket_clients",
        "ptzcov_websocket_dropped_total", "ptzcov_http_requests_total",
        "ptzcov_http_request_duration_seconds", "ptzcov_http_connections"}) {
    EXPECT_TRUE(types.count(name)) << name << " has no TYPE line";
  }
  EXPECT_EQ(types["ptzcov_iterations_total"], "counter");
  EXPECT_EQ(types["ptzcov_http_request_duration_seconds"], "histogram");
  EXPECT_EQ(find(before, "ptzcov_cameras_total"), 3);
  // Every sample belongs to a typed family (histograms through their suffixes).
  for (const auto& s : before) {
    std::string family = s.name;
    for (const char* suffix : {"_bucket", "_sum", "_count"}) {
      const std::string sfx = suffix;
      if (!types.count(family) && family.size() > sfx.size() &&
          family.compare(family.size() - sfx.size(), sfx.size(), sfx) == 0) {
        family.resize(family.size() - sfx.size());
      }
    }
    EXPECT_TRUE(types.count(family)) << s.name;
  }

  const std::string config_label = R"(method="GET",route="/api/v1/config",status="200")";
  const std::string miss_label = R"(method="GET",route="unmatched",status="404")";
  const double configs = find(before, "ptzcov_http_requests_total", config_label);
  const double misses = find(before, "ptzcov_http_requests_total", miss_label);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(h.get("/api/v1/config").status, 200);
  EXPECT_EQ(h.get("/api/v1/nope-d41d8cd98f").status, 404);
  EXPECT_EQ(h.get("/api/v1/also-nope-8f00b204e9").status, 404);
  EXPECT_EQ(h.get("/api/v1/cameras/zz-e4f9c").status, 404);

  types.clear();
  const auto page = h.get("/api/v1/metrics").body;
  const auto after = parse(page, types);
  EXPECT_EQ(find(after, "ptzcov_http_requests_total", config_label), configs + 3);
  EXPECT_EQ(find(after, "ptzcov_http_requests_total", miss_label), misses + 2);
  EXPECT_EQ(find(after, "ptzcov_http_requests_total",
                 R"(method="GET",route="/api/v1/cameras/{id}",status="404")"),
            1);
  // A request is counted by the time its client has the answer, even when the metrics are asked
  // at once on another connection.
  for (int i = 1; i <= 20; ++i) {
    EXPECT_EQ(h.get("/api/v1/config").status, 200);
    types.clear();
    EXPECT_EQ(find(parse(h.get("/api/v1/metrics").body, types), "ptzcov_http_requests_total",
                   config_label),
              configs + 3 + i);
  }
  // Raw paths never become labels.
  EXPECT_EQ(page.find("d41d8cd98f"), std::string::npos);
  EXPECT_EQ(page.find("e4f9c"), std::string::npos);

  // The histogram of /config: cumulative buckets, +Inf equal to the count.
  const std::string route = R"(route="/api/v1/config")";
  double previous = 0;
  std::set<std::string> les;
  for (const auto& s : after) {
    if (s.name != "ptzcov_http_request_duration_seconds_bucket" ||
        s.labels.rfind(route + ",", 0) != 0)
      continue;
    EXPECT_GE(s.value, previous) << s.labels;
    previous = s.value;
    les.insert(s.labels);
  }
  EXPECT_GE(les.size(), 2u);
  const double count = find(after, "ptzcov_http_request_duration_seconds_count", route);
  EXPECT_GE(count, 3);
  EXPECT_EQ(find(after, "ptzcov_http_request_duration_seconds_bucket", route + R"(,le="+Inf")"),
            count);
  EXPECT_GT(find(after, "ptzcov_http_request_duration_seconds_sum", route), 0);
}

}  // namespace
}  // namespace ptzcov::api_test
