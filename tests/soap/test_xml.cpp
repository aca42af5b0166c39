// The XML DOM: namespaces, text, attributes, every shared fixture, and hostile input.
#include <gtest/gtest.h>

#include <random>

#include "fixtures.hpp"
#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/xml.hpp"
#include "ptzcov/soap/xml_writer.hpp"

using namespace ptzcov::soap;
namespace fs = std::filesystem;

TEST(Xml, NamespacesTextAndAttributes) {
  std::string error;
  const Document doc = Document::parse(
      R"(<a:root xmlns:a="urn:a" xmlns:b="urn:b"><b:x k="v&amp;w" b:k="nsv"> hi &lt;there&gt; </b:x><a:x/><x/></a:root>)",
      error);
  ASSERT_TRUE(doc) << error;
  const Element root = doc.root();
  EXPECT_TRUE(root.is("urn:a", "root"));
  EXPECT_EQ(root.children().size(), 3u);
  const Element bx = root.child("urn:b", "x");
  ASSERT_TRUE(bx);
  EXPECT_EQ(bx.trimmed_text(), "hi <there>");
  EXPECT_EQ(bx.attr("k").value_or(""), "v&w");
  EXPECT_EQ(bx.attr("urn:b", "k").value_or(""), "nsv");
  EXPECT_FALSE(bx.attr("missing"));
  EXPECT_TRUE(root.child("urn:a", "x"));
  EXPECT_EQ(root.children(kAnyNs, "x").size(), 3u);
  EXPECT_EQ(root.child("", "x").ns(), "");
  EXPECT_FALSE(root.child("urn:c", "x"));
  EXPECT_EQ(bx.lookup_namespace("b").value_or(""), "urn:b");
  EXPECT_EQ(bx.parent().local_name(), "root");
  EXPECT_FALSE(Element().child(kAnyNs, "x"));  // empty views are safe to chain
}

TEST(Xml, EveryOnvifFixtureParses) {
  int parsed = 0;
  for (const auto& dir : {"agsh-onvif", "bosch-flexidome-5100i"}) {
    for (const auto& entry : fs::directory_iterator(ptzcov::test::onvif_fixtures() / dir)) {
      const std::string name = entry.path().filename().string();
      if (name == "SOURCE.txt" || entry.path().extension() == ".json") continue;
      const std::string bytes =
          ptzcov::test::render_template(ptzcov::test::read_file(entry.path()));
      std::string error;
      const Document doc = Document::parse(bytes, error);
      ++parsed;
      if (name.find("_request.xml") != std::string::npos && !doc) {
        // The capturing client re-serialised some requests with a duplicated xmlns attribute:
        // genuinely not well-formed, and rejecting them is the right answer.
        EXPECT_NE(error.find("Attribute xmlns redefined"), std::string::npos) << name << error;
        continue;
      }
      EXPECT_TRUE(doc) << name << ": " << error;
      if (doc) {
        EXPECT_EQ(doc.root().local_name(), "Envelope") << name;
      }
    }
  }
  EXPECT_EQ(parsed, 78 + 36);  // 78 agsh files minus SOURCE.txt, plus 18 request/response pairs
}

TEST(Xml, RefusesDtdsAndEntityBombs) {
  std::string error;
  const char* bomb =
      R"(<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;">]><lolz>&lol2;</lolz>)";
  EXPECT_FALSE(Document::parse(bomb, error));
  EXPECT_NE(error.find("document type"), std::string::npos);
  EXPECT_FALSE(Document::parse(R"(<!DOCTYPE x SYSTEM "http://127.0.0.1:1/x.dtd"><x/>)", error));
  EXPECT_FALSE(Document::parse("<a>&undefined;</a>", error));
}

TEST(Xml, RejectsGarbageAndOversizedInput) {
  std::string error;
  EXPECT_FALSE(Document::parse("", error));
  EXPECT_EQ(error, "empty document");
  EXPECT_FALSE(Document::parse("<a><b></a>", error));
  EXPECT_NE(error.find("XML parse error"), std::string::npos);
  EXPECT_FALSE(Document::parse(std::string(100, 'x'), error, ParseLimits{64}));
  EXPECT_NE(error.find("exceeds"), std::string::npos);
  EXPECT_FALSE(Document::parse(std::string(100000, '<'), error));
  // Deep nesting past libxml2's limit fails cleanly instead of exhausting the stack.
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "<a>";
  EXPECT_FALSE(Document::parse(deep, error));
  std::mt19937 rng(42);
  for (int round = 0; round < 200; ++round) {
    std::string junk(static_cast<std::size_t>(rng() % 512), '\0');
    for (auto& c : junk) c = static_cast<char>(rng());
    (void)Document::parse("<a>" + junk, error);  // must simply not crash
  }
}

TEST(XmlWriter, EscapesAndRoundTrips) {
  XmlWriter w;
  w.open("p:r").attr("xmlns:p", "urn:p").attr("q", "a\"b<c&'\n");
  w.leaf("p:t", "x < y & z > w").open("p:e").close();
  w.close();
  EXPECT_EQ(
      w.str(),
      R"(<p:r xmlns:p="urn:p" q="a&quot;b&lt;c&amp;&apos;&#10;"><p:t>x &lt; y &amp; z &gt; w</p:t><p:e/></p:r>)");
  std::string error;
  const Document doc = Document::parse(w.str(), error);
  ASSERT_TRUE(doc) << error;
  EXPECT_EQ(doc.root().attr("q").value_or(""), "a\"b<c&'\n");
  EXPECT_EQ(doc.root().child("urn:p", "t").text(), "x < y & z > w");
  EXPECT_EQ(escape_text(std::string("a\x01z")), "az");  // not representable in XML 1.0
}
