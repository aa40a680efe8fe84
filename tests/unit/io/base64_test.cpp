// Base64 as glTF data URIs use it: both alphabets, padding, and a bad character named where it is.

#include "toonamp/io/base64.h"

#include <gtest/gtest.h>

namespace toonamp::io {
namespace {

TEST(Base64, DecodesBothAlphabetsAndPadding) {
  std::string out;
  ASSERT_TRUE(decode_base64("aGVsbG8=", out).ok());
  EXPECT_EQ(out, "hello");
  ASSERT_TRUE(decode_base64("-_-_", out).ok());  // URL-safe: 62 63 62 63
  EXPECT_EQ(out, std::string("\xfb\xff\xbf", 3));
  ASSERT_TRUE(decode_base64("+/+/", out).ok());
  EXPECT_EQ(out, std::string("\xfb\xff\xbf", 3));
}

TEST(Base64, ABadCharacterIsAParseErrorNamingItsPlace) {
  std::string out;
  Status st = decode_base64("aGVs#G8=", out);
  EXPECT_EQ(st.code(), StatusCode::kParse);
  EXPECT_EQ(st.message(), "base64: '#' at 4 is not in the alphabet");
  st = decode_base64("aGVsbG8=x", out);
  EXPECT_EQ(st.message(), "base64: 'x' at 8 follows the padding");
  st = decode_base64(std::string("aG\x01V", 4), out);
  EXPECT_EQ(st.message(), "base64: byte 1 at 2 is not in the alphabet");
}

}  // namespace
}  // namespace toonamp::io
