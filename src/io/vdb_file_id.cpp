#include "io/vdb_file_id.h"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/errors.h"
#include "core/content_hash.h"
#include "core/sha256.h"
#include "io/file_bytes.h"

namespace charmix {
namespace {

// OpenVDB header: int64 magic, uint32 file version, uint32 x2 library version, char
// has-grid-offsets, then the UUID as 36 ASCII characters (8-4-4-4-12 hex digits).
constexpr size_t kUuidOffset = 8 + 4 + 4 + 4 + 1;
constexpr size_t kUuidSize = 36;
constexpr unsigned char kMagic[4] = {0x20, 0x42, 0x44, 0x56};  // " BDV", little-endian int64

bool looksLikeUuid(const unsigned char* p) {
  for (size_t i = 0; i < kUuidSize; ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash ? p[i] != '-' : !std::isxdigit(p[i])) return false;
  }
  return true;
}

/// A version-8 UUID (RFC 9562) from 32 hex digits.
std::string asUuid(std::string hex) {
  hex[12] = '8';  // version 8 (custom)
  hex[16] = "89ab"[std::strtol(hex.substr(16, 1).c_str(), nullptr, 16) & 3];  // variant 10
  return hex.substr(0, 8) + "-" + hex.substr(8, 4) + "-" + hex.substr(12, 4) + "-" +
         hex.substr(16, 4) + "-" + hex.substr(20, 12);
}

/// The version-8 UUID of `bytes`: the content hash of every byte outside the UUID field.
std::string contentId(const std::vector<unsigned char>& bytes) {
  ContentHash h;
  h.update(bytes.data(), kUuidOffset);
  h.update(bytes.data() + kUuidOffset + kUuidSize, bytes.size() - kUuidOffset - kUuidSize);
  return asUuid(h.hexDigest());
}

/// The id files written before the content hash carried: the same from SHA-256.
std::string legacyContentId(const std::vector<unsigned char>& bytes) {
  Sha256 sha;
  sha.update(bytes.data(), kUuidOffset);
  sha.update(bytes.data() + kUuidOffset + kUuidSize, bytes.size() - kUuidOffset - kUuidSize);
  return asUuid(sha.hexDigest().substr(0, 32));
}

bool hasUuidHeader(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= kUuidOffset + kUuidSize && std::memcmp(bytes.data(), kMagic, 4) == 0 &&
         looksLikeUuid(bytes.data() + kUuidOffset);
}

}  // namespace

void stampVdbFileId(const std::string& path) {
  std::vector<unsigned char> bytes;
  try {
    bytes = readFileBytes(path);
  } catch (const InputError& e) {
    throw IoError(path, std::string("cannot reread: ") + e.what());
  }
  if (!hasUuidHeader(bytes)) throw IoError(path, "not an OpenVDB file with a UUID header");
  const std::string uuid = contentId(bytes);
  int fd = ::open(path.c_str(), O_WRONLY);
  if (fd < 0) throw IoError(path, std::string("cannot reopen: ") + std::strerror(errno));
  ssize_t n = ::pwrite(fd, uuid.data(), kUuidSize, static_cast<off_t>(kUuidOffset));
  int err = errno;
  if (::close(fd) != 0 || n != static_cast<ssize_t>(kUuidSize))
    throw IoError(path, std::string("cannot rewrite the file id: ") + std::strerror(err));
}

VdbFileId checkVdbFileId(const std::vector<unsigned char>& bytes) {
  if (!hasUuidHeader(bytes)) return VdbFileId::kNone;
  const char* stored = reinterpret_cast<const char*>(bytes.data() + kUuidOffset);
  if (stored[14] != '8') return VdbFileId::kForeign;  // the UUID's version digit
  if (contentId(bytes).compare(0, kUuidSize, stored, kUuidSize) == 0) return VdbFileId::kMatches;
  // A file from before the content hash is checked the slow way, and only then.
  return legacyContentId(bytes).compare(0, kUuidSize, stored, kUuidSize) == 0 ? VdbFileId::kMatches
                                                                               : VdbFileId::kMismatch;
}

}  // namespace charmix
