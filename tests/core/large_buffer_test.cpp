#include "core/large_buffer.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace charmix {
namespace {

TEST(LargeBuffer, BigBuffersStartOnAHugePageAndHoldWhatIsWritten) {
  for (size_t n : {size_t(100), size_t(3) << 20, (size_t(4) << 20) + 5}) {  // floats
    LargeBuffer<float> b(n);
    ASSERT_TRUE(b);
    EXPECT_EQ(b.size(), n);
    if (n * sizeof(float) >= (size_t(2) << 20)) {
      EXPECT_EQ(reinterpret_cast<uintptr_t>(b.get()) % (size_t(2) << 20), 0u) << n;
    }
    for (size_t i = 0; i < n; ++i) b[i] = float(i % 1000);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) sum += b[i];
    double expect = 0;
    for (size_t i = 0; i < n; ++i) expect += double(i % 1000);
    EXPECT_EQ(sum, expect) << n;
  }
}

TEST(LargeBuffer, MovesOwnership) {
  LargeBuffer<int> a(size_t(1) << 20);  // 4 MiB: mapped
  a[5] = 7;
  LargeBuffer<int> b = std::move(a);
  EXPECT_FALSE(a);
  EXPECT_EQ(a.size(), 0u);
  EXPECT_EQ(b[5], 7);
  LargeBuffer<int> c(10);
  c = std::move(b);  // frees c's own, takes b's
  EXPECT_EQ(c[5], 7);
  EXPECT_EQ(c.size(), size_t(1) << 20);
  LargeBuffer<int> empty(0);
  EXPECT_FALSE(empty);
}

}  // namespace
}  // namespace charmix
