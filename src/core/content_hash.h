/// @file content_hash.h
/// @brief A fast 128-bit content hash for file ids and integrity checks of charmix's own
/// outputs (several GB/s; SHA-256 runs at ~0.1 GB/s here, which cost a blend frame more
/// than reading its parts). Not cryptographic: it detects truncation and damage, not
/// tampering. Fixed by this file: the same bytes give the same digest on every build.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace charmix {

class ContentHash {
 public:
  void update(const void* data, size_t size);
  /// Finishes the hash; the object is spent afterwards. 32 lowercase hex digits.
  std::string hexDigest();

 private:
  void block(const uint8_t* p);
  // Four lanes of 64 bits, one 8-byte word each per 32-byte block.
  std::array<uint64_t, 4> lane_{0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL,
                                0xa4093822299f31d0ULL, 0x082efa98ec4e6c89ULL};
  std::array<uint8_t, 32> buf_{};
  size_t used_ = 0;
  uint64_t total_ = 0;
};

}  // namespace charmix
