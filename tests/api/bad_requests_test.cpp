// Bad requests, table-driven: each gets the documented status and exactly the error JSON
// {"error": {"code", "message", "field"}}, and none of them changes anything: GET /config,
// GET /density and every file in the state directory are byte-identical afterwards.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

using nlohmann::json;

struct Case {
  std::string name;
  std::string method, target;
  Headers headers;
  std::string body;
  int status;
  std::string code;
  std::optional<std::string> field;  // checked when set
  std::string raw;                   // when set: sent as raw bytes instead
  std::string expect_header;         // a header that must be present ("Name: value" or "Name")
};

Headers with(const std::string& token, const std::string& type = "application/json") {
  Headers h = bearer(token);
  if (!type.empty()) h.emplace_back("Content-Type", type);
  return h;
}

const std::string kGaussian = R"({"mean": [1, 2, 0], "sigma": 0.5, "weight": 2})";

std::string raw_get(const std::string& target) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
}

// Checks the exact error shape; returns the error object.
json check_error_body(const std::string& body, const std::string& name) {
  json doc;
  try {
    doc = json::parse(body);
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": body is not JSON: " << body;
    return {};
  }
  EXPECT_TRUE(doc.is_object() && doc.size() == 1 && doc.contains("error")) << name << ": " << body;
  const json e = doc.value("error", json::object());
  EXPECT_EQ(e.size(), 3u) << name << ": " << body;
  for (const char* key : {"code", "message", "field"}) {
    EXPECT_TRUE(e.contains(key) && e[key].is_string()) << name << ": " << key << " in " << body;
  }
  EXPECT_FALSE(e.value("message", std::string()).empty()) << name;
  return e;
}

TEST(ApiBadRequests, EachGetsItsErrorAndChangesNothing) {
  Harness h({});
  const std::string config_before = h.get("/api/v1/config").body;
  const std::string density_before = h.get("/api/v1/density").body;
  const std::string files_before = snapshot_files(h.state_dir());
  const auto saves_before = h.service().metrics().state_saves;
  ASSERT_FALSE(files_before.empty());

  json config_doc = json::parse(config_before);
  json unknown_config = config_doc;
  unknown_config["colour"] = "red";
  json typed_config = config_doc;
  typed_config["environment"] = "big";
  json camera = config_doc["cameras"][0];
  camera["id"] = "cam9";
  json flat_camera = camera;
  flat_camera["position"] = {1.0, 2.0};
  const std::string big(std::size_t{3} << 19, 'x');  // 1.5 MiB > the 1 MiB default
  const std::string big_header(20 << 10, 'h');       // 20 KiB > the 16 KiB default

  const std::vector<Case> cases = {
      // Authentication and roles.
      {"no token",
       "GET",
       "/api/v1/config",
       {},
       "",
       401,
       "unauthorized",
       "",
       "",
       "WWW-Authenticate"},
      {"unknown token", "PUT", "/api/v1/density", with("not-a-valid-token-at-all"), kGaussian, 401,
       "unauthorized", "", "", "WWW-Authenticate"},
      {"not a bearer scheme",
       "GET",
       "/api/v1/state",
       {{"Authorization", "Basic YWRtaW46YWRtaW4="}},
       "",
       401,
       "unauthorized"},
      {"viewer writes density", "PUT", "/api/v1/density", with(kViewer), R"({"base": 1})", 403,
       "forbidden", ""},
      {"viewer posts an event", "POST", "/api/v1/events", with(kViewer),
       R"({"position": [1, 1, 0], "sigma": 1, "weight": 1, "ttl_s": 5})", 403, "forbidden"},
      {"viewer pauses", "POST", "/api/v1/control/pause", with(kViewer, ""), "", 403, "forbidden"},
      {"operator writes config", "PUT", "/api/v1/config", with(kOperator), config_before, 403,
       "forbidden"},
      {"operator adds a camera", "POST", "/api/v1/cameras", with(kOperator), camera.dump(), 403,
       "forbidden"},
      {"operator deletes a camera", "DELETE", "/api/v1/cameras/cam1", with(kOperator, ""), "", 403,
       "forbidden"},
      // Bodies.
      {"malformed JSON", "PUT", "/api/v1/density", with(kOperator), R"({"base": 1,)", 400,
       "malformed_json", ""},
      {"NaN literal", "PUT", "/api/v1/density", with(kOperator), R"({"base": NaN})", 400,
       "malformed_json"},
      {"Infinity literal", "POST", "/api/v1/density/gaussians", with(kOperator),
       R"({"mean": [1, 2, 0], "sigma": Infinity, "weight": 1})", 400, "malformed_json"},
      {"number beyond double", "PUT", "/api/v1/density", with(kOperator), R"({"base": 1e999})", 400,
       "invalid", "base"},
      {"number beyond double, nested", "PUT", "/api/v1/density", with(kOperator),
       R"({"base": 1, "gaussians": [{"mean": [1, 2, 0], "sigma": 1, "weight": 1}, {"mean": [1, 2, 0], "sigma": 1, "weight": -1e400}]})",
       400, "invalid", "gaussians[1].weight"},
      {"empty body", "PUT", "/api/v1/density", with(kOperator), "", 400, "malformed_json"},
      {"body not an object", "PUT", "/api/v1/density", with(kOperator), "[1, 2]", 400, "invalid"},
      {"wrong type", "PUT", "/api/v1/density", with(kOperator), R"({"base": "high"})", 400,
       "invalid", "base"},
      {"wrong type in a Gaussian", "POST", "/api/v1/density/gaussians", with(kOperator),
       R"({"mean": [1, 2, 0], "sigma": "wide", "weight": 1})", 400, "invalid", "sigma"},
      {"2-D mean in a 3-D site", "POST", "/api/v1/density/gaussians", with(kOperator),
       R"({"mean": [1, 2], "sigma": 0.5, "weight": 2})", 400, "invalid", "mean"},
      {"2-D event position", "POST", "/api/v1/events", with(kOperator),
       R"({"position": [1, 2], "sigma": 0.5, "weight": 2, "ttl_s": 10})", 400, "invalid",
       "position"},
      {"negative sigma", "POST", "/api/v1/density/gaussians", with(kOperator),
       R"({"mean": [1, 2, 0], "sigma": -1, "weight": 2})", 400, "invalid", "sigma"},
      {"unknown density field", "PUT", "/api/v1/density", with(kOperator),
       R"({"base": 1, "colour": "red"})", 400, "invalid", "colour"},
      {"unknown Gaussian field", "POST", "/api/v1/density/gaussians", with(kOperator),
       R"({"mean": [1, 2, 0], "sigma": 0.5, "weight": 2, "shape": "round"})", 400, "invalid",
       "shape"},
      {"unknown config field", "PUT", "/api/v1/config", with(kAdmin), unknown_config.dump(), 400,
       "invalid"},
      {"config section of the wrong type", "PUT", "/api/v1/config", with(kAdmin),
       typed_config.dump(), 400, "invalid"},
      {"2-D camera position", "POST", "/api/v1/cameras", with(kAdmin), flat_camera.dump(), 400,
       "invalid", "position"},
      {"taken camera id", "POST", "/api/v1/cameras", with(kAdmin), config_doc["cameras"][0].dump(),
       409, "conflict", "id"},
      {"text/plain body", "PUT", "/api/v1/density", with(kOperator, "text/plain"), R"({"base": 1})",
       415, "unsupported_media_type"},
      {"no content type", "POST", "/api/v1/density/gaussians", with(kOperator, ""), kGaussian, 415,
       "unsupported_media_type"},
      {"unknown camera", "PUT", "/api/v1/cameras/nope", with(kAdmin), camera.dump(), 404,
       "not_found"},
      {"unknown Gaussian", "DELETE", "/api/v1/density/gaussians/nope", with(kOperator, ""), "", 404,
       "not_found"},
      {"bad coverage format", "GET", "/api/v1/coverage?format=gif", with(kViewer, ""), "", 400,
       "invalid", "format"},
      {"bad PNG width", "GET", "/api/v1/coverage?format=png&width=wide", with(kViewer, ""), "", 400,
       "invalid", "width"},
      // Limits.
      {"oversized body",
       "",
       "",
       {},
       "",
       413,
       "payload_too_large",
       "",
       "PUT /api/v1/density HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + kOperator +
           "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(big.size()) +
           "\r\n\r\n" + big},
      {"oversized chunked body",
       "",
       "",
       {},
       "",
       413,
       "payload_too_large",
       "",
       "PUT /api/v1/density HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + kOperator +
           "\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n" +
           [&] {
             std::string chunks;
             for (int i = 0; i < 24; ++i)
               chunks += "10000\r\n" + std::string(0x10000, 'y') + "\r\n";
             return chunks + "0\r\n\r\n";
           }()},
      {"oversized header",
       "",
       "",
       {},
       "",
       431,
       "header_too_large",
       "",
       "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-Big: " + big_header + "\r\n\r\n"},
      {"not HTTP", "", "", {}, "", 400, "bad_request", "", "HELLO THERE\r\n\r\n"},
      // Routing.
      {"unknown route", "GET", "/api/v1/nope", with(kViewer, ""), "", 404, "not_found"},
      {"unknown version", "GET", "/api/v2/state", with(kViewer, ""), "", 404, "not_found"},
      {"trailing slash", "GET", "/api/v1/cameras/", with(kViewer, ""), "", 404, "not_found"},
      {"wrong method", "DELETE", "/api/v1/config", with(kAdmin, ""), "", 405, "method_not_allowed",
       "", "", "Allow: GET, PUT"},
      {"PATCH density", "PATCH", "/api/v1/density", with(kAdmin), R"({"base": 2})", 405,
       "method_not_allowed", "", "", "Allow: GET, PUT"},
      {"POST state", "POST", "/api/v1/state", with(kAdmin, ""), "", 405, "method_not_allowed", "",
       "", "Allow: GET"},
      {"GET a control", "GET", "/api/v1/control/pause", with(kAdmin, ""), "", 405,
       "method_not_allowed", "", "", "Allow: POST"},
      {"POST a static file",
       "POST",
       "/index.html",
       {},
       "x",
       405,
       "method_not_allowed",
       "",
       "",
       "Allow: GET"},
      // Path traversal on static files, several encodings.
      {"dot-dot", "", "", {}, "", 400, "invalid_path", "", raw_get("/../secret.txt")},
      {"encoded dot-dot", "", "", {}, "", 400, "invalid_path", "", raw_get("/%2e%2e/secret.txt")},
      {"upper-case encoding, encoded slash",
       "",
       "",
       {},
       "",
       400,
       "invalid_path",
       "",
       raw_get("/%2E%2E%2Fsecret.txt")},
      {"dot-dot below a directory",
       "",
       "",
       {},
       "",
       400,
       "invalid_path",
       "",
       raw_get("/sub/..%2f..%2fsecret.txt")},
      {"mixed encoding",
       "",
       "",
       {},
       "",
       400,
       "invalid_path",
       "",
       raw_get("/sub/.%2e/.%2E/secret.txt")},
      {"backslash", "", "", {}, "", 400, "invalid_path", "", raw_get("/..%5csecret.txt")},
      {"raw backslash",
       "",
       "",
       {},
       "",
       400,
       "invalid_path",
       "",
       raw_get("/sub\\..\\..\\secret.txt")},
      {"NUL", "", "", {}, "", 400, "invalid_path", "", raw_get("/index.html%00.txt")},
      {"absolute path", "", "", {}, "", 400, "invalid_path", "", raw_get("//etc/passwd")},
      {"absolute-form target",
       "",
       "",
       {},
       "",
       400,
       "invalid_path",
       "",
       raw_get("http://127.0.0.1/../secret.txt")},
      {"bad percent-encoding", "", "", {}, "", 400, "invalid_path", "", raw_get("/%zz")},
      {"double encoding is not decoded twice",
       "",
       "",
       {},
       "",
       404,
       "not_found",
       "",
       raw_get("/%252e%252e/secret.txt")},
      {"missing file", "", "", {}, "", 404, "not_found", "", raw_get("/missing.js")},
  };

  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    HttpReply reply;
    if (!c.raw.empty()) {
      const std::string received = raw_exchange(h.port(), c.raw, std::chrono::seconds(15));
      const auto parsed = parse_reply(received);
      ASSERT_TRUE(parsed) << "no HTTP response: [" << received.substr(0, 200) << "]";
      reply = *parsed;
    } else {
      reply = request(h.port(), c.method, c.target, c.body, c.headers);
    }
    EXPECT_EQ(reply.status, c.status) << reply.body;
    const auto* type = reply.header("Content-Type");
    EXPECT_TRUE(type && *type == "application/json") << (type ? *type : "no Content-Type");
    const json e = check_error_body(reply.body, c.name);
    EXPECT_EQ(e.value("code", std::string()), c.code) << reply.body;
    if (c.field) {
      EXPECT_EQ(e.value("field", std::string("?")), *c.field) << reply.body;
    }
    if (!c.expect_header.empty()) {
      const auto colon = c.expect_header.find(": ");
      const std::string name = c.expect_header.substr(0, colon);
      const auto* value = reply.header(name);
      ASSERT_TRUE(value) << "no " << name << " header";
      if (colon != std::string::npos) {
        EXPECT_EQ(*value, c.expect_header.substr(colon + 2));
      }
    }
  }

  EXPECT_EQ(h.get("/api/v1/config").body, config_before);
  EXPECT_EQ(h.get("/api/v1/density").body, density_before);
  EXPECT_EQ(snapshot_files(h.state_dir()), files_before);
  EXPECT_EQ(h.service().metrics().state_saves, saves_before);
}

// The "no tokens configured" refusal says how to configure them, and spares only /health and
// the static files.
TEST(ApiBadRequests, WithoutTokensEverythingButHealthIsRefused) {
  Harness h({.tokens = false});
  for (const auto& [method, target] :
       std::vector<std::pair<std::string, std::string>>{{"GET", "/api/v1/state"},
                                                        {"GET", "/api/v1/metrics"},
                                                        {"POST", "/api/v1/control/pause"}}) {
    SCOPED_TRACE(method + " " + target);
    const auto r = request(h.port(), method, target, {}, bearer(kAdmin));
    EXPECT_EQ(r.status, 401);
    const json e = check_error_body(r.body, target);
    EXPECT_EQ(e.value("code", std::string()), "unauthorized");
    EXPECT_NE(e.value("message", std::string()).find("--token-file"), std::string::npos) << r.body;
    EXPECT_TRUE(r.header("WWW-Authenticate"));
  }
  EXPECT_EQ(request(h.port(), "GET", "/api/v1/health").status, 200);
  EXPECT_EQ(request(h.port(), "GET", "/").status, 200);
  WsClient ws(h.port(), {.target = "/api/v1/stream?token=" + kAdmin});
  EXPECT_FALSE(ws.open());
  EXPECT_EQ(ws.refused_status(), 401);
}

}  // namespace
}  // namespace ptzcov::api_test
