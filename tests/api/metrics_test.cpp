// /metrics: every line is a comment or `name{labels} value` in the text exposition format,
// families are typed, the counters move with the requests, and labels stay bounded.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

struct Sample {
  std::string name, labels;
  double value;
};

// Parses the page, failing the test on any malformed line.
std::vector<Sample> parse(const std::string& text, std::map<std::string, std::string>& types) {
  static const std::regex kSample(
      R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{([a-zA-Z_][a-zA-Z0-9_]*="(\\.|[^"\\])*"(,[a-zA-Z_][a-zA-Z0-9_]*="(\\.|[^"\\])*")*)\})? (\S+)$)");
  static const std::regex kType(
      R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (counter|gauge|histogram|summary|untyped)$)");
  static const std::regex kHelp(R"(^# HELP [a-zA-Z_:][a-zA-Z0-9_:]* .*$)");
  std::vector<Sample> out;
  std::size_t start = 0;
  EXPECT_TRUE(!text.empty() && text.back() == '\n');
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end == std::string::npos ? text.size() : end + 1;
    std::smatch m;
    if (std::regex_match(line, m, kType)) {
      types[m[1]] = m[2];
    } else if (std::regex_match(line, kHelp)) {
    } else if (std::regex_match(line, m, kSample)) {
      const std::string v = m[7];
      double value = 0;
      if (v == "+Inf") {
        value = HUGE_VAL;
      } else if (v == "-Inf") {
        value = -HUGE_VAL;
      } else if (v == "NaN") {
        value = NAN;
      } else {
        std::size_t used = 0;
        value = std::stod(v, &used);
        EXPECT_EQ(used, v.size()) << line;
      }
      out.push_back({m[1], m[3], value});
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
