// DensityBook: the API's edits of the density, their validation, events and the persisted form.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ptzcov::daemon
