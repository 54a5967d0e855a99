#include "io/vdb_file_id.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/errors.h"
#include "core/content_hash.h"
#include "core/sha256.h"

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
std::string contentId(const unsigned char* bytes, size_t size) {
  ContentHash h;
  h.update(bytes, kUuidOffset);
  h.update(bytes + kUuidOffset + kUuidSize, size - kUuidOffset - kUuidSize);
  return asUuid(h.hexDigest());
}

/// The id files written before the content hash carried: the same from SHA-256.
std::string legacyContentId(const unsigned char* bytes, size_t size) {
  Sha256 sha;
  sha.update(bytes, kUuidOffset);
  sha.update(bytes + kUuidOffset + kUuidSize, size - kUuidOffset - kUuidSize);
  return asUuid(sha.hexDigest().substr(0, 32));
}

bool hasUuidHeader(const unsigned char* bytes, size_t size) {
  return size >= kUuidOffset + kUuidSize && std::memcmp(bytes, kMagic, 4) == 0 &&
         looksLikeUuid(bytes + kUuidOffset);
}

}  // namespace

void stampVdbFileId(const std::string& path) {
  // Streamed through the hash in 1 MiB pieces on one descriptor: reading the whole file
  // into a fresh buffer first (its pages zeroed and faulted in) cost a 7.6 MB parts file
  // 40 ms, more than hashing it.
  std::vector<unsigned char> piece(size_t(1) << 20);
  int fd = ::open(path.c_str(), O_RDWR);
  if (fd < 0) throw IoError(path, std::string("cannot reopen: ") + std::strerror(errno));
  struct Closer {  // closes on every way out, an exception included
    int& fd;
    ~Closer() {
      if (fd >= 0) ::close(fd);
    }
  } closer{fd};
  auto fail = [&](const std::string& why) { throw IoError(path, why); };
  ContentHash h;
  size_t offset = 0;
  unsigned char header[kUuidOffset + kUuidSize];
  size_t headerHave = 0;
  for (;;) {
    const ssize_t n = ::read(fd, piece.data(), piece.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::string("cannot reread: ") + std::strerror(errno));
    }
    if (n == 0) break;
    // Every byte but the UUID field's goes into the hash, as contentId() does.
    for (size_t i = 0; i < size_t(n);) {
      const size_t at = offset + i;
      if (at < kUuidOffset + kUuidSize) {
        const size_t upto = std::min(size_t(n) - i, kUuidOffset + kUuidSize - at);
        std::memcpy(header + at, piece.data() + i, upto);
        headerHave = at + upto;
        if (at < kUuidOffset) h.update(piece.data() + i, std::min(upto, kUuidOffset - at));
        i += upto;
      } else {
        h.update(piece.data() + i, size_t(n) - i);
        i = size_t(n);
      }
    }
    offset += size_t(n);
  }
  if (!hasUuidHeader(header, headerHave)) fail("not an OpenVDB file with a UUID header");
  const std::string uuid = asUuid(h.hexDigest());
  const ssize_t n = ::pwrite(fd, uuid.data(), kUuidSize, static_cast<off_t>(kUuidOffset));
  const int err = errno;
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0 || n != static_cast<ssize_t>(kUuidSize))
    throw IoError(path, std::string("cannot rewrite the file id: ") + std::strerror(err));
}

VdbFileId checkVdbFileId(const unsigned char* bytes, size_t size) {
  if (!hasUuidHeader(bytes, size)) return VdbFileId::kNone;
  const char* stored = reinterpret_cast<const char*>(bytes + kUuidOffset);
  if (stored[14] != '8') return VdbFileId::kForeign;  // the UUID's version digit
  if (contentId(bytes, size).compare(0, kUuidSize, stored, kUuidSize) == 0) return VdbFileId::kMatches;
  // A file from before the content hash is checked the slow way, and only then.
  return legacyContentId(bytes, size).compare(0, kUuidSize, stored, kUuidSize) == 0 ? VdbFileId::kMatches
                                                                               : VdbFileId::kMismatch;
}

}  // namespace charmix
