// printable(): camera text made safe to keep and log: escaped controls, kept UTF-8, a bounded
// length cut at a character boundary that says how much was cut.
#include <gtest/gtest.h>

#include <string>

#include "ptzcov/drivers/printable.hpp"

namespace ptzcov {
namespace {

using drivers::printable;

TEST(Printable, EscapesControlsAndKeepsUtf8) {
  EXPECT_EQ(printable("Sender: ter:InvalidArgVal"), "Sender: ter:InvalidArgVal");
  EXPECT_EQ(printable("bad\n<0>forged emergency"), "bad\\n<0>forged emergency");
  EXPECT_EQ(printable(std::string("a\0b\x1b[31m\x7f\t\r", 11)), "a\\x00b\\x1B[31m\\x7F\\t\\r");
  EXPECT_EQ(printable("Zoom h\xC3\xB6her \xE2\x86\x92 \xF0\x9F\x93\xB7"),
            "Zoom h\xC3\xB6her \xE2\x86\x92 \xF0\x9F\x93\xB7");
  // Not UTF-8: a lone continuation byte, a truncated sequence, an overlong '/', a surrogate.
  EXPECT_EQ(printable("\x80|\xC3|\xC0\xAF|\xED\xA0\x80"), "\\x80|\\xC3|\\xC0\\xAF|\\xED\\xA0\\x80");
}

TEST(Printable, LongTextIsCutAtACharacterBoundaryAndSaysHowMuch) {
  const std::string reason(200 * 1024, 'x');
  const std::string out = printable(reason);
  EXPECT_LE(out.size(), drivers::kMaxPrintableBytes);
  const std::string tail = " more bytes)";
  ASSERT_GT(out.size(), tail.size());
  EXPECT_EQ(out.substr(out.size() - tail.size()), tail);
  const auto kept = out.find("... (");
  ASSERT_NE(kept, std::string::npos);
  EXPECT_EQ(std::stoul(out.substr(kept + 5)), reason.size() - kept) << out;

  // Multi-byte characters and escapes are never split.
  std::string wide;
  for (int i = 0; i < 100; ++i) wide += "\xE2\x86\x92\n";
  const std::string cut = printable(wide, 40);
  EXPECT_LE(cut.size(), 40u);
  std::string_view head(cut);
  head = head.substr(0, head.find("... ("));
  while (!head.empty()) {  // whole characters only: arrows and escaped newlines
    const std::string_view piece = head.substr(0, 1) == "\\" ? "\\n" : "\xE2\x86\x92";
    ASSERT_EQ(head.substr(0, piece.size()), piece) << cut;
    head.remove_prefix(piece.size());
  }
  EXPECT_EQ(printable("short", 40), "short");
  EXPECT_EQ(printable(std::string(40, 'y'), 40), std::string(40, 'y'));  // exactly fits
}

}  // namespace
}  // namespace ptzcov
