// Cryptomatte ids: MurmurHash3_x86_32 against its published test vectors, the float
// conversion rule and the specification's own manifest examples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "io/cryptomatte.h"

namespace charmix {
namespace {

TEST(Cryptomatte, MurmurHash3MatchesPublishedVectors) {
  EXPECT_EQ(murmurHash3("", 0), 0u);
  EXPECT_EQ(murmurHash3("", 1), 0x514e28b7u);
  EXPECT_EQ(murmurHash3("", 0xffffffffu), 0x81f16f39u);
  EXPECT_EQ(murmurHash3("abc", 0), 0xb3dd93fau);                 // tail of 3 bytes
  EXPECT_EQ(murmurHash3("aaaa", 0x9747b28c), 0x5a97808au);       // one whole block
  EXPECT_EQ(murmurHash3("Hello, world!", 0x9747b28c), 0x24884cbau);
  EXPECT_EQ(murmurHash3("The quick brown fox jumps over the lazy dog", 0), 0x2e4ff723u);
}

TEST(Cryptomatte, ManifestMatchesTheSpecificationExamples) {
  // The specification's example manifests: {"bunny":"13851a76", "default":"42c9679f"} and
  // {"bunny_porcelain_mat":"b24b26d4"}.
  nlohmann::json m = nlohmann::json::parse(cryptomatteManifest({"bunny", "default", "bunny_porcelain_mat", ""}));
  EXPECT_EQ(m.size(), 3u);
  EXPECT_EQ(m["bunny"], "13851a76");
  EXPECT_EQ(m["default"], "42c9679f");
  EXPECT_EQ(m["bunny_porcelain_mat"], "b24b26d4");
  const float id = cryptomatteId("bunny");
  uint32_t bits;
  std::memcpy(&bits, &id, 4);
  EXPECT_EQ(bits, 0x13851a76u);
}

TEST(Cryptomatte, ConversionClampsTheExponentAndKeepsSignAndMantissa) {
  EXPECT_EQ(cryptomatteBits(0x00000000u), 0x00800000u);  // exponent 0 -> 1: no zero, no denormal
  EXPECT_EQ(cryptomatteBits(0x80123456u), 0x80923456u);
  EXPECT_EQ(cryptomatteBits(0x7f800000u), 0x7f000000u);  // exponent 255 -> 254: no inf
  EXPECT_EQ(cryptomatteBits(0xffffffffu), 0xff7fffffu);  // no NaN
  EXPECT_EQ(cryptomatteBits(0x3f800001u), 0x3f800001u);  // in range: unchanged
  for (uint32_t h : {0u, 0x7f800000u, 0xffffffffu, 0x807fffffu}) {
    const uint32_t b = cryptomatteBits(h);
    float f;
    std::memcpy(&f, &b, 4);
    EXPECT_TRUE(std::isnormal(f)) << std::hex << h;
  }
}

TEST(Cryptomatte, KeyIsTheFirstSevenHexDigitsOfTheLayerHash) {
  EXPECT_EQ(cryptomatteHex(0x0000abcdu), "0000abcd");
  EXPECT_EQ(cryptomatteKey("CryptoObject"), cryptomatteHex(murmurHash3("CryptoObject")).substr(0, 7));
  EXPECT_EQ(cryptomatteKey("CryptoObject").size(), 7u);
}

}  // namespace
}  // namespace charmix
