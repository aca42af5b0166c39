// The "tags" section: defaults, sizes by family and id, and every bad value refused by name.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptzcov/daemon/tags_config.hpp"
#include "ptzcov/fields/field_error.hpp"

namespace {

using nlohmann::json;
using ptzcov::daemon::parse_tags;

std::string problem(const json& j) {
  try {
    parse_tags(j);
  } catch (const ptzcov::fields::FieldError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(TagsConfig, AMinimalSectionTakesThePapersDefaults) {
  const auto t = parse_tags(json{{"size_m", 0.35}});
  EXPECT_TRUE(t.enabled);
  EXPECT_EQ(t.detector.families, std::vector<std::string>{"tag36h11"});
  EXPECT_EQ(t.weight, 10.0);
  EXPECT_EQ(t.sigma, 0.8);
  EXPECT_TRUE(t.scan_on_start);
  EXPECT_EQ(t.size_of("tag36h11", 7), 0.35);
}

TEST(TagsConfig, AnIdsSizeWinsOverItsFamilysWhichWinsOverTheSections) {
  const auto t = parse_tags(json::parse(R"({
    "families": ["tag36h11", "tag25h9"], "size_m": 0.35,
    "sizes": [{"family": "tag25h9", "size_m": 0.1}, {"family": "tag25h9", "id": 3, "size_m": 0.05}],
    "detector": {"decimate": 1, "sigma": 0.8, "refine_edges": false, "threads": 2},
    "density": {"weight": 4, "sigma": 0.5}, "scan": {"on_start": false, "overlap": 0.3,
    "min_tag_pixels": 30}, "recheck_period_s": 5, "forget_after_s": 20, "workers": 2})"));
  EXPECT_EQ(t.size_of("tag36h11", 3), 0.35);
  EXPECT_EQ(t.size_of("tag25h9", 2), 0.1);
  EXPECT_EQ(t.size_of("tag25h9", 3), 0.05);
  EXPECT_EQ(t.detector.decimate, 1.0);
  EXPECT_FALSE(t.detector.refine_edges);
  EXPECT_EQ(t.detector.threads, 2);
  EXPECT_FALSE(t.scan_on_start);
  EXPECT_EQ(t.scan_overlap, 0.3);
  EXPECT_EQ(t.recheck_period_s, 5.0);
  EXPECT_EQ(t.workers, 2);
}

TEST(TagsConfig, BadValuesAreRefusedNamingTheField) {
  EXPECT_EQ(problem(json::object()),
            "tags.size_m: missing: the tags' edge in metres (or a tags.sizes entry for family "
            "\"tag36h11\" without an id)");
  EXPECT_EQ(problem({{"size_m", 0}}), "tags.size_m: must be > 0");
  EXPECT_EQ(problem({{"size_m", -0.2}}), "tags.size_m: must be > 0");
  EXPECT_NE(problem({{"size_m", 0.3}, {"families", {"tag99h1"}}})
                .find("tags.families[0]: unknown AprilTag family \"tag99h1\""),
            std::string::npos);
  EXPECT_EQ(problem({{"size_m", 0.3}, {"families", json::array()}}),
            "tags.families: must name at least one family");
  EXPECT_EQ(problem({{"size_m", 0.3}, {"detector", {{"decimate", 0.5}}}}),
            "tags.detector.decimate: must be in [1, 16]");
  EXPECT_EQ(problem({{"size_m", 0.3}, {"density", {{"sigma", 0}}}}),
            "tags.density.sigma: must be > 0");
  EXPECT_EQ(problem({{"size_m", 0.3}, {"scan", {{"overlap", 0.95}}}}),
            "tags.scan.overlap: must be in [0, 0.9)");
  EXPECT_EQ(problem({{"size_m", 0.3}, {"forget_after_s", 0}}), "tags.forget_after_s: must be > 0");
  EXPECT_EQ(problem({{"size_m", 0.3}, {"sizes", {{{"family", "tag25h9"}, {"size_m", 0.1}}}}}),
            "tags.sizes[0].family: not one of tags.families");
  EXPECT_NE(problem({{"size_m", 0.3}, {"colour", "red"}}).find("tags.colour"), std::string::npos);
}

}  // namespace
