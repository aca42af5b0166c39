// ArgReader: what each flag form reads as, and the one-line error each misuse gets.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "ptzcov/cli/args.hpp"

namespace {

using ptzcov::cli::ArgReader;
using ptzcov::cli::UsageError;

ArgReader read(const std::vector<std::string_view>& args) {
  return ArgReader(args, {"--n", "--x", "--name"}, {"--scene", "-h"});
}

std::string error_of(const std::vector<std::string_view>& args) {
  try {
    const ArgReader r = read(args);
    (void)r.number("--x");
    (void)r.integer("--n", -5, 5);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(ArgReader, ValuesFlagsAndPositionalsInAnyOrder) {
  const ArgReader r =
      read({"in.json", "--n", "3", "--scene", "--x=2.5", "-", "--name=a=b", "--n=-4"});
  EXPECT_EQ(r.positional(), (std::vector<std::string>{"in.json", "-"}));
  EXPECT_TRUE(r.has("--scene"));
  EXPECT_FALSE(r.has("-h"));
  EXPECT_EQ(r.integer("--n", -5, 5), -4);  // the last one wins
  EXPECT_EQ(r.number("--x"), 2.5);
  EXPECT_EQ(r.value("--name"), "a=b");  // split at the first '=' only
  EXPECT_FALSE(r.value("--missing").has_value());
  EXPECT_FALSE(read({}).number("--x").has_value());
}

TEST(ArgReader, AValueMayLookLikeAFlag) {
  EXPECT_EQ(read({"--name", "--scene"}).value("--name"), "--scene");
}

TEST(ArgReader, EachMisuseNamesTheOptionAndTheReason) {
  EXPECT_EQ(error_of({"--bogus"}), "--bogus: unknown option");
  EXPECT_EQ(error_of({"--scene=1"}), "--scene: unknown option");
  EXPECT_EQ(error_of({"--n"}), "--n: needs a value");
  EXPECT_EQ(error_of({"--x", "1e999"}), "--x: expected a finite number, got '1e999'");
  EXPECT_EQ(error_of({"--x", "nan"}), "--x: expected a finite number, got 'nan'");
  EXPECT_EQ(error_of({"--x", "2m"}), "--x: expected a finite number, got '2m'");
  EXPECT_EQ(error_of({"--n", "2.0"}), "--n: expected an integer, got '2.0'");
  EXPECT_EQ(error_of({"--n", "6"}), "--n: must be in [-5, 5]");
  EXPECT_EQ(error_of({"--n", "-5", "--x", "-0.5"}), "");
}

}  // namespace
