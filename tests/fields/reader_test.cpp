// The JSON reader: every refusal names the field by its JSON path, and an object's reads are its
// list of fields (the rest are refused as unknown, naming the known ones).
#include <gtest/gtest.h>

#include <functional>

#include "ptzcov/fields/reader.hpp"

namespace ptzcov {
namespace {

namespace f = fields;
using nlohmann::json;

// "field: reason" of the refusal, or "accepted".
std::string refusal(const std::function<void()>& read) {
  try {
    read();
  } catch (const f::FieldError& e) {
    EXPECT_EQ(std::string(e.what()),
              e.field().empty() ? e.reason() : e.field() + ": " + e.reason());
    return e.what();
  }
  return "accepted";
}

TEST(FieldsReader, ValuesAreCheckedAndNamed) {
  EXPECT_EQ(f::number(json(2.5), "a"), 2.5);
  EXPECT_EQ(refusal([] { f::number(json("x"), "a.b"); }), "a.b: expected a number, got string");
  EXPECT_EQ(refusal([] { f::positive(json(0), "r"); }), "r: must be > 0");
  EXPECT_EQ(refusal([] { f::non_negative(json(-1e-300), "w"); }), "w: must be >= 0");
  EXPECT_EQ(f::integer(json(4.0), "n"), 4);  // an integral float counts
  EXPECT_EQ(refusal([] { f::integer(json(4.5), "n"); }), "n: expected an integer, got number");
  EXPECT_EQ(refusal([] { f::integer(json(70000), "port", 1, 65535); }),
            "port: expected an integer in [1, 65535]");
  EXPECT_EQ(refusal([] { f::integer(json(18446744073709551615ull), "n"); }),
            "n: expected an integer, got number");
  EXPECT_EQ(refusal([] { f::boolean(json(1), "on"); }), "on: expected true or false, got number");
  EXPECT_EQ(refusal([] { f::vector(json::parse("[1, 2]"), "p", 3); }),
            "p: expected 3 numbers, got 2");
  EXPECT_EQ(refusal([] { f::vec3(json::parse(R"([1, "y", 3])"), "p"); }),
            "p[1]: expected a number, got string");
  EXPECT_EQ(f::join("", "k"), "k");
  EXPECT_EQ(f::index(f::join("cameras", "x"), 2), "cameras.x[2]");
}

TEST(FieldsReader, AnObjectsReadsAreItsFields) {
  const json doc = json::parse(R"({"a": 1, "b": "two", "c": {"d": true}, "typo": 0})");
  f::Object j(doc, "root");
  EXPECT_EQ(j.number("a"), 1.0);
  std::string b;
  j.read_string("b", b);
  EXPECT_EQ(b, "two");
  double absent = 7.0;
  j.read_positive("e", absent);  // optional and absent: unchanged, but known
  EXPECT_EQ(absent, 7.0);
  f::Object c = j.object("c");
  bool d = false;
  c.read_boolean("d", d);
  EXPECT_TRUE(d);
  c.finish();
  EXPECT_EQ(refusal([&] { j.finish(); }), "root.typo: unknown field (known: a, b, e, c)");
  EXPECT_EQ(refusal([&] { j.at("zz"); }), "root.zz: missing");
  j.allow_unknown();
  EXPECT_EQ(refusal([&] { j.finish(); }), "accepted");
  EXPECT_EQ(refusal([] { f::Object(json::array(), ""); }), "expected an object, got array");
}

TEST(FieldsReader, ParseNamesTheDocumentAndTakesCommentsWhenAsked) {
  EXPECT_EQ(f::parse("// c\n{\"a\": 1}", "file.json", true)["a"], 1);
  const std::string bad = refusal([] { f::parse("// c\n{\"a\": 1}", "file.json"); });
  EXPECT_EQ(bad.rfind("file.json: malformed JSON", 0), 0u) << bad;
  const std::string huge = refusal([] { f::parse(R"({"a": 1e999})", "body"); });
  EXPECT_EQ(huge.rfind("body: malformed JSON", 0), 0u) << huge;
}

// Nesting is bounded before parsing: brackets inside strings (escaped quotes included) and
// inside comments do not count, and a 100 000-deep document is refused without being built.
TEST(FieldsReader, NestingBeyondTheLimitIsRefusedBeforeParsing) {
  const auto nested = [](int depth, const std::string& open, const std::string& close) {
    std::string text;
    for (int i = 0; i < depth; ++i) text += open;
    for (int i = 0; i < depth; ++i) text += close;
    return text;
  };
  EXPECT_EQ(f::parse(nested(f::kMaxDepth, "[", "]"), "body").size(), 1u);
  EXPECT_EQ(refusal([&] { f::parse(nested(f::kMaxDepth + 1, "[", "]"), "body"); }),
            "body: nested deeper than 64 levels (the limit)");
  EXPECT_EQ(refusal([&] { f::parse(nested(100000, "{\"a\":", "}") + "", "body"); }),
            "body: nested deeper than 64 levels (the limit)");
  const std::string brackets(200, '[');
  EXPECT_EQ(f::parse("{\"s\": \"" + brackets + "\\\"" + brackets + "\"}", "body")["s"]
                .get<std::string>()
                .size(),
            401u);
  EXPECT_EQ(f::parse("// " + brackets + "\n/* " + brackets + " */ [1]", "file", true)[0], 1);
  EXPECT_EQ(refusal([&] { f::check_depth("[[[", "x", false, 2); }),
            "x: nested deeper than 2 levels (the limit)");
  EXPECT_NO_THROW(f::check_depth("[[]][[]]", "x", false, 2));
}

}  // namespace
}  // namespace ptzcov
