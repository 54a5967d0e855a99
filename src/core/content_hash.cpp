#include "core/content_hash.h"

#include <algorithm>
#include <cstring>

namespace charmix {
namespace {

constexpr uint64_t kMulA = 0x9e3779b97f4a7c15ULL;  // odd constants with well-mixed bits
constexpr uint64_t kMulB = 0xc2b2ae3d27d4eb4fULL;

uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

/// A 64-bit finaliser: every input bit flips about half the output bits.
uint64_t avalanche(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

uint64_t load64(const uint8_t* p) {  // little-endian, whatever the host
  uint64_t v;
  std::memcpy(&v, p, 8);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap64(v);
#endif
  return v;
}

}  // namespace

void ContentHash::block(const uint8_t* p) {
  for (int l = 0; l < 4; ++l) lane_[l] = rotl(lane_[l] + load64(p + 8 * l) * kMulB, 31) * kMulA;
}

void ContentHash::update(const void* data, size_t size) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  total_ += size;
  if (used_ > 0) {
    const size_t take = std::min(size, buf_.size() - used_);
    std::memcpy(buf_.data() + used_, p, take);
    used_ += take, p += take, size -= take;
    if (used_ < buf_.size()) return;
    block(buf_.data());
    used_ = 0;
  }
  for (; size >= 32; p += 32, size -= 32) block(p);
  std::memcpy(buf_.data(), p, size);
  used_ = size;
}

std::string ContentHash::hexDigest() {
  // The tail, zero-padded, then the length: inputs that differ only in trailing zeros or
  // in length hash apart.
  std::memset(buf_.data() + used_, 0, buf_.size() - used_);
  block(buf_.data());
  uint8_t len[32] = {};
  for (int i = 0; i < 8; ++i) len[i] = uint8_t(total_ >> (8 * i));
  block(len);
  const uint64_t a = avalanche(lane_[0] ^ rotl(lane_[1], 17) ^ rotl(lane_[2], 41) ^ lane_[3] * kMulA);
  const uint64_t b = avalanche(lane_[1] ^ rotl(lane_[2], 23) ^ rotl(lane_[3], 47) ^ lane_[0] * kMulB);
  static const char* hex = "0123456789abcdef";
  std::string out(32, '0');
  for (int i = 0; i < 16; ++i) {
    out[i] = hex[(a >> (60 - 4 * i)) & 15];
    out[16 + i] = hex[(b >> (60 - 4 * i)) & 15];
  }
  return out;
}

}  // namespace charmix
