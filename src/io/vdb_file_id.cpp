#include "io/vdb_file_id.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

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

bool hasUuidHeader(const unsigned char* bytes, size_t size) {
  return size >= kUuidOffset + kUuidSize && std::memcmp(bytes, kMagic, 4) == 0 &&
         looksLikeUuid(bytes + kUuidOffset);
}

/// Streams the file open on `fd`, from its start, through `hash`: every byte but the
/// UUID field's (the id is the hash of all the others), in 1 MiB pieces into one buffer
/// (reading a whole 7.6 MB parts file into a fresh buffer, its pages faulted in, cost
/// more than hashing it). The header, up to the UUID's end, is copied to `header`; returns how many
/// of its bytes the file had. `fail(why)` must throw.
template <class Hash, class Fail>
size_t hashOutsideUuid(int fd, Hash& hash, unsigned char* header, const Fail& fail) {
  constexpr size_t kPiece = size_t(1) << 20;
  std::unique_ptr<unsigned char[]> piece(new unsigned char[kPiece]);
  size_t offset = 0, headerHave = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, piece.get(), kPiece, static_cast<off_t>(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::string("cannot read: ") + std::strerror(errno));
    }
    if (n == 0) break;
    for (size_t i = 0; i < size_t(n);) {
      const size_t at = offset + i;
      if (at < kUuidOffset + kUuidSize) {
        const size_t upto = std::min(size_t(n) - i, kUuidOffset + kUuidSize - at);
        std::memcpy(header + at, piece.get() + i, upto);
        headerHave = at + upto;
        if (at < kUuidOffset) hash.update(piece.get() + i, std::min(upto, kUuidOffset - at));
        i += upto;
      } else {
        hash.update(piece.get() + i, size_t(n) - i);
        i = size_t(n);
      }
    }
    offset += size_t(n);
  }
  return headerHave;
}

}  // namespace

void stampVdbFileId(const std::string& path, const std::string& name) {
  const std::string& shown = name.empty() ? path : name;
  int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) throw IoError(shown, std::string("cannot reopen: ") + std::strerror(errno));
  struct Closer {  // closes on every way out, an exception included
    int& fd;
    ~Closer() {
      if (fd >= 0) ::close(fd);
    }
  } closer{fd};
  auto fail = [&](const std::string& why) { throw IoError(shown, why); };
  ContentHash h;
  unsigned char header[kUuidOffset + kUuidSize];
  const size_t headerHave = hashOutsideUuid(fd, h, header, fail);
  if (!hasUuidHeader(header, headerHave))
    fail("the file written is not an OpenVDB file with a UUID header (a full disk or a file "
         "size limit?)");
  const std::string uuid = asUuid(h.hexDigest());
  const ssize_t n = ::pwrite(fd, uuid.data(), kUuidSize, static_cast<off_t>(kUuidOffset));
  const int err = errno;
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0 || n != static_cast<ssize_t>(kUuidSize))
    throw IoError(shown, std::string("cannot rewrite the file id: ") + std::strerror(err));
}

VdbFileId checkVdbFileId(int fd, const std::string& path) {
  auto fail = [&](const std::string& why) { throw InputError(path, "", why); };
  // The header first: a file without charmix's id is not worth hashing.
  unsigned char header[kUuidOffset + kUuidSize];
  ssize_t got;
  while ((got = ::pread(fd, header, sizeof header, 0)) < 0 && errno == EINTR) {}
  if (got < 0) fail(std::string("cannot read: ") + std::strerror(errno));
  if (!hasUuidHeader(header, size_t(got))) return VdbFileId::kNone;
  const std::string stored(reinterpret_cast<const char*>(header + kUuidOffset), kUuidSize);
  if (stored[14] != '8') return VdbFileId::kForeign;  // the UUID's version digit
  ContentHash h;
  hashOutsideUuid(fd, h, header, fail);
  if (asUuid(h.hexDigest()) == stored) return VdbFileId::kMatches;
  // A file from before the content hash is checked the slow way, and only then.
  Sha256 sha;
  hashOutsideUuid(fd, sha, header, fail);
  return asUuid(sha.hexDigest().substr(0, 32)) == stored ? VdbFileId::kMatches : VdbFileId::kMismatch;
}

}  // namespace charmix
