/// @file sha256.h
/// @brief SHA-256 (FIPS 180-4), for source hashes that users can compare with SOURCE.txt.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace charmix {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, size_t size);
  /// Finishes the hash; the object is spent afterwards.
  std::string hexDigest();

 private:
  void block(const uint8_t* p);
  std::array<uint32_t, 8> h_;
  std::array<uint8_t, 64> buf_{};
  size_t used_ = 0;
  uint64_t bits_ = 0;
};

}  // namespace charmix
