#include "io/vdb_file_check.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "io/vdb_file_id.h"

namespace charmix {
namespace {

// The OpenVDB file layout (io/Archive, io/File, io/GridDescriptor, MetaMap): a header,
// the file's metadata, a grid count, then per grid a descriptor (name, type, instance
// parent, then the int64 byte offsets of the grid, its data blocks and its end) directly
// followed by the grid, the next descriptor starting at that grid's end.
constexpr int64_t kMagic = 0x56444220;  // " BDV"
constexpr uint32_t kFirstVersion = 218;  // UUID stored as 36 ASCII characters
constexpr uint32_t kLastVersion = 224;   // OpenVDB 10
constexpr uint32_t kSelectiveCompression = 220, kNodeMaskCompression = 222;

/// A bounded reader over the file: a read past the end is an InputError naming what was
/// being read. Reads the few bytes of each header and descriptor where they lie (pread):
/// the grids between them are only hashed, streamed (vdb_file_id.h), as reading the
/// whole file into memory first cost a blend frame 25-33 ms for its two 7-9 MB parts files.
class Cursor {
 public:
  Cursor(int fd, uint64_t size, const std::string& path) : fd_(fd), size_(size), path_(path) {}
  size_t pos() const { return pos_; }
  size_t size() const { return size_; }

  void need(uint64_t n, const std::string& what) const {
    if (n > size_ - pos_)
      throw InputError(path_, what,
                       "truncated: the file has " + std::to_string(size_) +
                           " bytes, reading it needs at least " + std::to_string(pos_ + n));
  }
  template <typename T>
  T read(const std::string& what) {
    T v;
    bytes(&v, sizeof(T), what);
    return v;
  }
  /// OpenVDB's string: uint32 length, then the characters.
  std::string readString(const std::string& what) {
    const uint32_t n = read<uint32_t>(what);
    need(n, what);  // before allocating: a corrupt length may say 4 GB
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }
  void skip(uint64_t n, const std::string& what) {
    need(n, what);
    pos_ += n;
  }
  void seek(int64_t to, const std::string& what) {
    if (to < 0 || static_cast<uint64_t>(to) > size_)
      throw InputError(path_, what,
                       "truncated: offset " + std::to_string(to) + " is past the end (" +
                           std::to_string(size_) + " bytes)");
    pos_ = static_cast<size_t>(to);
  }

 private:
  void bytes(void* out, size_t n, const std::string& what) {
    need(n, what);
    for (size_t got = 0; got < n;) {
      const ssize_t r = ::pread(fd_, static_cast<char*>(out) + got, n - got, static_cast<off_t>(pos_ + got));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) throw InputError(path_, what, std::string("read failed: ") + std::strerror(errno));
      if (r == 0)  // cut short since it was measured
        throw InputError(path_, what, "truncated: the file ends at byte " + std::to_string(pos_ + got));
      got += size_t(r);
    }
    pos_ += n;
  }

  int fd_;
  uint64_t size_;
  const std::string& path_;
  size_t pos_ = 0;
};

/// MetaMap: uint32 count, then per entry its name, type name and uint32 byte size.
void skipMetadata(Cursor& c, const std::string& what) {
  const uint32_t count = c.read<uint32_t>(what);
  for (uint32_t i = 0; i < count; ++i) {  // each entry consumes bytes: bounded by the file
    const std::string name = c.readString(what);
    c.readString(what + " " + name);
    c.skip(c.read<uint32_t>(what + " " + name), what + " " + name);
  }
}

}  // namespace

void checkVdbFile(const std::string& path) {
  const InputFile file(path);
  const int fd = file.fd();
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
  const uint64_t size = st.st_size > 0 ? static_cast<uint64_t>(st.st_size) : 0;
  Cursor c(fd, size, path);
  if (size < 8)
    throw InputError(path, "", "truncated: " + std::to_string(size) +
                                   " bytes, too short for an OpenVDB header");
  if (c.read<int64_t>("header") != kMagic)
    throw InputError(path, "", "not an OpenVDB file (no VDB magic number)");
  const uint32_t version = c.read<uint32_t>("header");
  if (version > kLastVersion)
    throw UnsupportedError(path, "header", "OpenVDB file format " + std::to_string(version) +
                                               " is newer than this OpenVDB reads");
  if (version < kFirstVersion)
    throw UnsupportedError(path, "header", "OpenVDB file format " + std::to_string(version) +
                                               " predates the ones charmix reads");
  c.skip(8, "header");  // library major and minor version
  const bool gridOffsets = c.read<char>("header") != 0;
  if (version >= kSelectiveCompression && version < kNodeMaskCompression)
    c.skip(1, "header");  // file-wide compression flag
  c.skip(36, "header");   // UUID
  if (!gridOffsets)
    throw UnsupportedError(path, "header",
                           "an OpenVDB stream without grid offsets (write it with io::File)");

  skipMetadata(c, "file metadata");
  const int32_t grids = c.read<int32_t>("grid count");
  if (grids < 0) throw InputError(path, "grid count", "negative (" + std::to_string(grids) + ")");
  for (int32_t i = 0; i < grids; ++i) {
    const std::string what = "grid descriptor " + std::to_string(i);
    const std::string name = c.readString(what);
    const std::string grid = "grid " + name;
    c.readString(grid + " type");
    c.readString(grid + " instance parent");
    const int64_t start = c.read<int64_t>(grid + " offsets");
    const int64_t blocks = c.read<int64_t>(grid + " offsets");
    const int64_t end = c.read<int64_t>(grid + " offsets");
    if (start != static_cast<int64_t>(c.pos()) || blocks < start || end < blocks)
      throw InputError(path, grid + " offsets",
                       "inconsistent (start " + std::to_string(start) + ", blocks " +
                           std::to_string(blocks) + ", end " + std::to_string(end) +
                           ", descriptor ends at " + std::to_string(c.pos()) + ")");
    if (static_cast<uint64_t>(end) > c.size())
      throw InputError(path, grid,
                       "truncated: the grid ends at byte " + std::to_string(end) +
                           ", the file has " + std::to_string(c.size()) + " bytes");
    c.seek(end, grid);
  }
  // The layout is checked first so that a truncated file is reported with where it was
  // cut; the id then catches what the layout cannot see: bytes changed inside a grid.
  if (checkVdbFileId(fd, path) == VdbFileId::kMismatch)
    throw InputError(path, "",
                     "corrupt: its bytes do not match the checksum charmix stored in its "
                     "file id (truncated or modified after it was written)");
}

void verifyWrittenVdb(const std::string& tempPath, const std::string& path) {
  try {
    checkVdbFile(tempPath);
  } catch (const InputError& e) {
    throw IoError(path, std::string("the file written does not read back whole (a full disk or a "
                                    "file size limit?): ") + e.what());
  }
}

}  // namespace charmix
