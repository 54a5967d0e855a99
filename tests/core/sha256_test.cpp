#include <gtest/gtest.h>

#include <string>

#include "core/sha256.h"

namespace charmix {
namespace {

std::string hashOf(const std::string& s) {
  Sha256 h;
  h.update(s.data(), s.size());
  return h.hexDigest();
}

TEST(Sha256, MatchesFipsVectors) {
  EXPECT_EQ(hashOf(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hashOf("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hashOf("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, SplitUpdatesEqualOneUpdate) {
  std::string s(1000, 'x');
  Sha256 h;
  h.update(s.data(), 3);
  h.update(s.data() + 3, 997);
  EXPECT_EQ(h.hexDigest(), hashOf(s));
}

}  // namespace
}  // namespace charmix
