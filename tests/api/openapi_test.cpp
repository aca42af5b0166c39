// The OpenAPI document matches the router: every route and method the router has is in it with
// the same role and body, and it has nothing the router lacks; it is OpenAPI 3.0.x and every
// $ref resolves.
#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "ptzcov/api/routes.hpp"

namespace ptzcov::api {
namespace {

using nlohmann::json;

const json& document() {
  static const json doc = json::parse(openapi_document());
  return doc;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

TEST(ApiOpenApi, IsOpenApi30) {
  const json& doc = document();
  ASSERT_TRUE(doc.at("openapi").is_string());
  EXPECT_EQ(doc.at("openapi").get<std::string>().rfind("3.0.", 0), 0u);
  EXPECT_EQ(doc.at("servers").at(0).at("url"), std::string(kApiPrefix));
  EXPECT_TRUE(doc.at("components").at("securitySchemes").contains("bearer"));
}

TEST(ApiOpenApi, EveryRouteIsDocumentedWithItsRoleAndBody) {
  const json& paths = document().at("paths");
  for (const auto& r : route_table()) {
    SCOPED_TRACE(r.method + " " + r.path);
    ASSERT_EQ(r.path.rfind(std::string(kApiPrefix), 0), 0u);
    const std::string path = r.path.substr(kApiPrefix.size());
    ASSERT_TRUE(paths.contains(path));
    ASSERT_TRUE(paths.at(path).contains(lower(r.method)));
    const json& op = paths.at(path).at(lower(r.method));
    EXPECT_EQ(op.at("x-ptzcov-role"), r.role ? daemon::to_string(*r.role) : "none");
    EXPECT_EQ(op.at("security").empty(), !r.role.has_value());
    EXPECT_EQ(op.contains("requestBody"), r.json_body);
    if (r.json_body) {
      EXPECT_TRUE(op.at("requestBody").at("content").contains("application/json"));
    }
    const json& responses = op.at("responses");
    if (r.role) {
      EXPECT_TRUE(responses.contains("401"));
      EXPECT_TRUE(responses.contains("403"));
    }
    if (r.json_body) {
      for (const char* code : {"400", "413", "415"}) EXPECT_TRUE(responses.contains(code)) << code;
    }
    bool success = false;
    for (auto it = responses.begin(); it != responses.end(); ++it) success |= it.key()[0] < '4';
    EXPECT_TRUE(success) << "no success response";
  }
}

TEST(ApiOpenApi, DocumentsNothingTheRouterLacks) {
  std::set<std::pair<std::string, std::string>> routes;
  for (const auto& r : route_table()) routes.emplace(lower(r.method), r.path);
  EXPECT_EQ(routes.size(), route_table().size()) << "duplicate routes";
  const std::set<std::string> methods{"get",   "put",  "post",    "delete",
                                      "patch", "head", "options", "trace"};
  for (const auto& [path, item] : document().at("paths").items()) {
    for (const auto& [key, op] : item.items()) {
      if (!methods.count(key)) continue;
      EXPECT_TRUE(routes.count({key, std::string(kApiPrefix) + path}))
          << key << " " << path << " is documented but not routed";
    }
  }
}

void check_refs(const json& j, const json& doc, const std::string& where) {
  if (j.is_object()) {
    if (const auto it = j.find("$ref"); it != j.end()) {
      const std::string ref = *it;
      ASSERT_EQ(ref.rfind("#/", 0), 0u) << where;
      EXPECT_TRUE(doc.contains(json::json_pointer(ref.substr(1)))) << ref << " at " << where;
    }
    for (const auto& [k, v] : j.items()) check_refs(v, doc, where + "/" + k);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      check_refs(j[i], doc, where + "/" + std::to_string(i));
  }
}

TEST(ApiOpenApi, EveryReferenceResolves) {
  check_refs(document(), document(), "");
}

TEST(ApiOpenApi, TheErrorSchemaIsTheOneTheServerSends) {
  const json& error = document().at("components").at("schemas").at("Error");
  const json& inner = error.at("properties").at("error");
  EXPECT_EQ(error.at("required"), json({"error"}));
  EXPECT_EQ(inner.at("required"), json({"code", "message", "field"}));
  EXPECT_FALSE(inner.at("additionalProperties").get<bool>());
}

}  // namespace
}  // namespace ptzcov::api
