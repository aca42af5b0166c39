// DensityBook: the API's edits of the density, their validation, events and the persisted form.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/density_book.hpp"
#include "ptzcov/daemon/service_error.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ServiceError& e) {
    return e.field() + " (" + e.code() + ")";
  }
  return "(accepted)";
}

TEST(DensityBook, StartsFromTheConfiguredDensityWithIds) {
  coverage::Density d;
  d.base = 0.5;
  d.gaussians.push_back({Eigen::Vector3d(1, 2, 0), 0.8, 10});
  const DensityBook book(d);
  ASSERT_EQ(book.gaussians().size(), 1u);
  EXPECT_EQ(book.gaussians()[0].id, "g1");
  const coverage::Density e = book.effective();
  EXPECT_EQ(e.base, 0.5);
  EXPECT_EQ(e(Eigen::Vector3d(1, 2, 0)), d(Eigen::Vector3d(1, 2, 0)));
}

TEST(DensityBook, RejectsBadDocumentsNamingTheFieldAndChangesNothing) {
  DensityBook book;
  book.replace(
      json::parse(R"({"base": 1, "gaussians": [{"mean": [1,1,1], "sigma": 1, "weight": 2}]})"));
  const json before = book.to_json();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"([])", " (invalid)"},
      {R"({"base": -1})", "base (invalid)"},
      {R"({"base": "1"})", "base (invalid)"},
      {R"({"base": 1, "extra": 2})", "extra (invalid)"},
      {R"({"gaussians": {}})", "gaussians (invalid)"},
      {R"({"gaussians": [{"mean": [1,1], "sigma": 1, "weight": 1}]})",
       "gaussians[0].mean (invalid)"},
      {R"({"gaussians": [{"mean": [1,"x",1], "sigma": 1, "weight": 1}]})",
       "gaussians[0].mean[1] (invalid)"},
      {R"({"gaussians": [{"mean": [1,1,1], "sigma": 0, "weight": 1}]})",
       "gaussians[0].sigma (invalid)"},
      {R"({"gaussians": [{"mean": [1,1,1], "sigma": true, "weight": 1}]})",
       "gaussians[0].sigma (invalid)"},
      {R"({"gaussians": [{"mean": [1,1,1], "sigma": 1}]})", "gaussians[0].weight (invalid)"},
      {R"({"gaussians": [{"mean": [1,1,1], "sigma": 1, "weight": 1, "id": "a b"}]})",
       "gaussians[0].id (invalid)"},
      {R"({"gaussians": [{"mean": [1,1,1], "sigma": 1, "weight": 1, "id": "x"},
                         {"mean": [1,1,1], "sigma": 1, "weight": 1, "id": "x"}]})",
       "gaussians[1].id (conflict)"},
  };
  for (const auto& [doc, field] : cases) {
    EXPECT_EQ(field_of([&] { book.replace(json::parse(doc)); }), field) << doc;
    EXPECT_EQ(book.to_json(), before) << doc;
  }
  EXPECT_EQ(field_of([&] {
              book.add_event(json::parse(R"({"position": [1,1,1], "sigma": 1,
      "weight": 1, "ttl_s": -1})"),
                             0);
            }),
            "ttl_s (invalid)");
  EXPECT_EQ(field_of([&] {
              book.add_event(json::parse(R"({"position": [1,1,1], "sigma": 1,
      "weight": 1})"),
                             0);
            }),
            "ttl_s (invalid)");
  EXPECT_EQ(field_of([&] { book.remove_gaussian("nope"); }), " (not_found)");
  EXPECT_EQ(book.to_json(), before);
}

TEST(DensityBook, WhatGetReturnsCanBePutBackAndKeepsTheEvents) {
  DensityBook book;
  book.add_gaussian(json::parse(R"({"mean": [1,2,3], "sigma": 0.5, "weight": 4})"));
  book.add_event(json::parse(R"({"position": [3,2,1], "sigma": 0.5, "weight": 6, "ttl_s": 9})"), 5);
  json doc = book.to_json();
  doc.erase("next_id");
  doc["base"] = 2.0;
  doc["events"] = json::array();  // ignored: a PUT never removes events
  // What GET /density adds: the tags' components, found by the cameras, never PUT.
  doc["tags"] = json::parse(R"([{"id": "tag36h11:0", "source": "tag", "mean": [1, 1, 0]}])");
  book.replace(doc);
  EXPECT_EQ(book.base(), 2.0);
  EXPECT_EQ(book.gaussians().size(), 1u);
  EXPECT_EQ(book.gaussians()[0].id, "g1");
  EXPECT_EQ(book.events().size(), 1u);
}

TEST(DensityBook, GaussiansAndEventsAddUpAndEventsExpire) {
  DensityBook book;
  book.replace(json::parse(R"({"base": 1})"));
  const auto& g = book.add_gaussian(json::parse(R"({"mean": [1,2,3], "sigma": 0.5, "weight": 4})"));
  EXPECT_EQ(g.id, "g1");
  const auto& e = book.add_event(
      json::parse(R"({"position": [3,2,1], "sigma": 0.5, "weight": 6, "ttl_s": 2.5})"), 1000);
  EXPECT_EQ(e.id, "e2");
  EXPECT_EQ(e.expires_at_ms, 3500);
  EXPECT_EQ(book.next_expiry_ms(), 3500);
  const Eigen::Vector3d at(3, 2, 1);
  EXPECT_NEAR(book.effective()(at), 1 + 6 + 4 * std::exp(-8 / 0.5), 1e-12);
  EXPECT_FALSE(book.expire(3499));
  EXPECT_TRUE(book.expire(3500));
  EXPECT_TRUE(book.events().empty());
  EXPECT_FALSE(book.next_expiry_ms().has_value());
  EXPECT_NEAR(book.effective()(at), 1 + 4 * std::exp(-8 / 0.5), 1e-12);
  book.remove_gaussian("g1");
  EXPECT_EQ(book.effective()(at), 1.0);
}

TEST(DensityBook, PersistedFormRoundTripsAndIdsAreNotReused) {
  DensityBook book;
  book.add_gaussian(json::parse(R"({"mean": [1,2,3], "sigma": 0.5, "weight": 4})"));
  book.add_event(json::parse(R"({"position": [3,2,1], "sigma": 0.5, "weight": 6, "ttl_s": 9})"), 5);
  book.remove_gaussian("g1");
  DensityBook back = DensityBook::from_json(book.to_json());
  EXPECT_EQ(back.to_json(), book.to_json());
  EXPECT_EQ(back.add_gaussian(json::parse(R"({"mean": [0,0,0], "sigma": 1, "weight": 1})")).id,
            "g3");
  EXPECT_THROW(DensityBook::from_json(json::parse(R"({"base": 1})")), std::invalid_argument);
}

// The site bounds what a density may hold, so that every iteration stays finite: a weight of
// 1e308 used to be accepted and froze the loop. The limits come from the grid.
TEST(DensityBook, ComponentsBeyondTheSitesLimitsAreRefusedNamingTheField) {
  const coverage::Grid grid(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 6, 4),
                            Eigen::Vector3i(10, 12, 8));
  const DensityLimits limits = DensityLimits::of(grid);
  EXPECT_DOUBLE_EQ(limits.min_sigma, 0.25);  // half of 0.5 m, the finest spacing
  EXPECT_DOUBLE_EQ(limits.max_sigma, 10.0 * std::sqrt(77.0));
  DensityBook book;
  book.replace(json::parse(R"({"base": 1, "gaussians": [{"mean": [1,1,1], "sigma": 1,
                               "weight": 2}]})"),
               limits);
  const json before = book.to_json();
  const auto gaussian = [](double sigma, double weight) {
    return json{{"mean", {1, 1, 1}}, {"sigma", sigma}, {"weight", weight}};
  };
  EXPECT_EQ(field_of([&] { book.add_gaussian(gaussian(1, 1e308), limits); }), "weight (invalid)");
  EXPECT_EQ(field_of([&] { book.add_gaussian(gaussian(0.1, 1), limits); }), "sigma (invalid)");
  EXPECT_EQ(field_of([&] { book.add_gaussian(gaussian(1e6, 1), limits); }), "sigma (invalid)");
  json event = gaussian(1, 1e9);
  event.erase("mean");
  event["position"] = {1, 1, 1};
  event["ttl_s"] = 5;
  EXPECT_EQ(field_of([&] { book.add_event(event, 0, limits); }), "weight (invalid)");
  EXPECT_EQ(field_of([&] {
              book.replace({{"base", 1e300}, {"gaussians", json::array()}}, limits);
            }),
            "base (invalid)");
  EXPECT_EQ(field_of([&] {
              book.replace({{"gaussians", {gaussian(1, 1), gaussian(1, 2e6)}}}, limits);
            }),
            "gaussians[1].weight (invalid)");
  EXPECT_EQ(book.to_json(), before);
  EXPECT_EQ(field_of([&] { book.add_gaussian(gaussian(0.25, 1e6), limits); }), "(accepted)");
  try {
    book.add_gaussian(gaussian(1, 1e308), limits);
  } catch (const ServiceError& e) {
    EXPECT_NE(std::string(e.what()).find("<= 1e+06"), std::string::npos) << e.what();
  }
  // A coarser grid (a new configuration, 1 m cells) no longer admits the 0.25 m Gaussian.
  const DensityLimits coarser = DensityLimits::of(
      coverage::Grid(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 6, 4), Eigen::Vector3i(5, 6, 4)));
  EXPECT_EQ(field_of([&] { book.check(coarser); }), "gaussians[1].sigma (invalid)");
  EXPECT_EQ(field_of([&] { book.check(limits); }), "(accepted)");
}

}  // namespace
}  // namespace ptzcov::daemon
