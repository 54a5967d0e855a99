#include "io/cryptomatte.h"

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

namespace charmix {
namespace {

uint32_t rotl(uint32_t x, int r) { return (x << r) | (x >> (32 - r)); }

}  // namespace

uint32_t murmurHash3(const std::string& text, uint32_t seed) {
  constexpr uint32_t c1 = 0xcc9e2d51, c2 = 0x1b873593;
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  const size_t len = text.size(), blocks = len / 4;
  uint32_t h = seed;
  for (size_t i = 0; i < blocks; ++i) {
    // Little-endian 4-byte words, whatever the host's byte order.
    const unsigned char* p = bytes + 4 * i;
    uint32_t k = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
    k = rotl(k * c1, 15) * c2;
    h = rotl(h ^ k, 13) * 5 + 0xe6546b64;
  }
  const unsigned char* tail = bytes + 4 * blocks;
  uint32_t k = 0;
  switch (len & 3) {
    case 3: k ^= uint32_t(tail[2]) << 16; [[fallthrough]];
    case 2: k ^= uint32_t(tail[1]) << 8; [[fallthrough]];
    case 1:
      k ^= tail[0];
      h ^= rotl(k * c1, 15) * c2;
  }
  h ^= uint32_t(len);
  h ^= h >> 16;
  h *= 0x85ebca6b;
  h ^= h >> 13;
  h *= 0xc2b2ae35;
  h ^= h >> 16;
  return h;
}

uint32_t cryptomatteBits(uint32_t hash) {
  uint32_t exponent = (hash >> 23) & 0xffu;
  if (exponent == 0) exponent = 1;
  if (exponent == 255) exponent = 254;
  return (hash & 0x807fffffu) | exponent << 23;
}

float cryptomatteId(const std::string& name) {
  const uint32_t bits = cryptomatteBits(murmurHash3(name));
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

std::string cryptomatteHex(uint32_t bits) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08x", unsigned(bits));
  return buf;
}

std::string cryptomatteKey(const std::string& layerName) {
  return cryptomatteHex(murmurHash3(layerName)).substr(0, 7);
}

std::string cryptomatteManifest(const std::vector<std::string>& names) {
  nlohmann::json m = nlohmann::json::object();
  for (const std::string& n : names)
    if (!n.empty()) m[n] = cryptomatteHex(cryptomatteBits(murmurHash3(n)));
  return m.dump();
}

}  // namespace charmix
