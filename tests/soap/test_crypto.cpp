// Known-answer tests for the hash, hex and Base64 helpers.
#include <gtest/gtest.h>

#include "ptzcov/soap/crypto.hpp"

using namespace ptzcov::soap;

TEST(Crypto, HashesMatchFips180AndRfc1321Vectors) {
  EXPECT_EQ(to_hex(md5("abc")), "900150983cd24fb0d6963f7d28e17f72");
  EXPECT_EQ(to_hex(sha1("abc")), "a9993e364706816aba3e25717850c26c9cd0d89d");
  EXPECT_EQ(to_hex(sha256("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(to_hex(md5("")), "d41d8cd98f00b204e9800998ecf8427e");
}

TEST(Crypto, Base64RoundTripsRfc4648Vectors) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    EXPECT_EQ(base64_encode(std::string_view(plain)), encoded);
    EXPECT_EQ(base64_decode(encoded).value_or("<fail>"), plain);
  }
}

TEST(Crypto, Base64RejectsMalformedInput) {
  EXPECT_FALSE(base64_decode("Zm9"));                                 // not a multiple of 4
  EXPECT_FALSE(base64_decode("Zm=v"));                                // padding in the middle
  EXPECT_FALSE(base64_decode("Z==="));                                // too much padding
  EXPECT_FALSE(base64_decode("Zm9v!A=="));                            // alien character
  EXPECT_EQ(base64_decode(" Zm9v\r\nYmFy ").value_or(""), "foobar");  // whitespace skipped
}

TEST(Crypto, RandomBytesHaveRequestedLengthAndDiffer) {
  const auto a = random_bytes(16);
  const auto b = random_bytes(16);
  ASSERT_EQ(a.size(), 16u);
  EXPECT_NE(a, b);
}

TEST(Crypto, ConstantTimeEquals) {
  EXPECT_TRUE(constant_time_equals("abc", "abc"));
  EXPECT_FALSE(constant_time_equals("abc", "abd"));
  EXPECT_FALSE(constant_time_equals("abc", "abcd"));
}
