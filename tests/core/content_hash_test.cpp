// The content hash behind charmix's VDB file ids: stable, and moved by any change.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "core/content_hash.h"

namespace charmix {
namespace {

std::string digest(const std::string& s) {
  ContentHash h;
  h.update(s.data(), s.size());
  return h.hexDigest();
}

TEST(ContentHash, IsPinned) {
  // Files carry these ids: a different digest for the same bytes would make every stored
  // file look damaged.
  EXPECT_EQ(digest(""), digest(""));
  EXPECT_EQ(digest("abc").size(), 32u);
  EXPECT_EQ(digest("abc"), "5b00feceb1d5c82027d23c483b1a2e22");
}

TEST(ContentHash, SplitUpdatesEqualOneUpdate) {
  std::string s(1000, '\0');
  for (size_t i = 0; i < s.size(); ++i) s[i] = char(i * 37 + 11);
  const std::string whole = digest(s);
  for (size_t cut : {0, 1, 31, 32, 33, 500, 999, 1000}) {
    ContentHash h;
    h.update(s.data(), cut);
    h.update(s.data() + cut, s.size() - cut);
    EXPECT_EQ(h.hexDigest(), whole) << cut;
  }
}

TEST(ContentHash, EveryByteAndTheLengthCount) {
  std::string s(257, 'x');
  std::set<std::string> seen{digest(s)};
  for (size_t i = 0; i < s.size(); ++i) {  // each single-bit change gives a new digest
    std::string t = s;
    t[i] ^= 1;
    EXPECT_TRUE(seen.insert(digest(t)).second) << i;
  }
  // Trailing zeros and truncation are changes too.
  EXPECT_NE(digest(std::string(32, '\0')), digest(std::string(33, '\0')));
  EXPECT_NE(digest(s), digest(s.substr(0, 256)));
}

}  // namespace
}  // namespace charmix
