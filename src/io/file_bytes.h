/// @file file_bytes.h
/// @brief Whole-file reads and crash-safe writes: outputs go to a temporary file in the
/// destination folder and are renamed into place only once complete, so build graphs
/// never see half a file.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace charmix {

/// The largest input file any stage reads (4 GiB): checked before anything is allocated.
inline constexpr unsigned long long kMaxInputBytes = 4ull << 30;

/// The bytes of `path` (a FileView's, copied). @throws InputError when it cannot be opened or read.
std::vector<unsigned char> readFileBytes(const std::string& path);

/// An input file open for reading: its descriptor, closed on destruction.
class InputFile {
 public:
  /// @throws InputError naming the file when it is not a regular file (a folder, device,
  /// FIFO or socket), is larger than kMaxInputBytes, or cannot be opened.
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  int fd() const { return fd_; }
  /// The size fstat reported when the file was opened.
  size_t size() const { return size_; }

 private:
  int fd_ = -1;
  size_t size_ = 0;
};

/// A whole file's bytes, read-only, for large inputs that are only looked at: read into a
/// buffer that is not zeroed first (filling a vector zeroes it, and reading an 8 MB parts
/// file so cost a blend frame 9 % of its CPU). Not a mapping: a file cut short by another
/// process while it is read would end the process with SIGBUS instead of an error.
class FileView {
 public:
  /// @throws InputError when it cannot be opened or read.
  explicit FileView(const std::string& path);
  FileView(const FileView&) = delete;
  FileView& operator=(const FileView&) = delete;
  const unsigned char* data() const { return data_.get(); }
  size_t size() const { return size_; }

 private:
  std::unique_ptr<unsigned char[]> data_;
  size_t size_ = 0;
};

/// A file being written: `tempPath()` is a unique hidden sibling of `path` with the same
/// extension, ".STEM.tmp.HOST.PID.RANDOM.EXT" (write it yourself, or with write());
/// commit() fsyncs it and renames it over `path`; the destructor removes the temporary if
/// not committed, so a failed or interrupted writer leaves the old file or none. Creating
/// one removes temporaries of `path` that a dead process of this machine left; other
/// machines' (on a shared folder) and live writers' are never touched.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }
  const std::string& tempPath() const { return temp_; }
  /// Writes `data` to the temporary file (replacing what it held), checking every write,
  /// the fsync and the close. `sync` false skips the fsync here and in commit(), for small
  /// files that are cheaper to remake than to make durable (a planner's command stamps).
  /// @throws IoError.
  void write(const std::string& data, bool sync = true);
  /// Renames the temporary into place. @throws IoError.
  void commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
  bool synced_ = false;  ///< write() wrote and closed the temporary (and fsynced it if asked)
};

/// Writes `data` to `path` atomically. @throws IoError.
void writeFileAtomic(const std::string& path, const std::string& data);

/// How a file that references `target` stores its path: relative to the referencing file's
/// folder (so a folder of stage outputs can move as one), absolute if `target` is.
std::string pathForFile(const std::string& target, const std::string& referencingFile);

/// The path a file stored with pathForFile(), resolved: relative paths against the
/// referencing file's folder, falling back to the working folder for files written by
/// hand relative to it.
std::string resolvePath(const std::string& stored, const std::string& referencingFile);

/// The `tEXt` chunk every PNG charmix writes carries ("Software", NUL, "charmix").
inline constexpr char kPngSoftwareText[] = "tEXtSoftware\0charmix";

/// Whether the existing file at `path` was written by charmix, by its format (the
/// extension): a `.vdb` whose id is the hash charmix derives from its bytes; an `.exr`
/// with charmix's `charmix:version` header attribute; a `.png` with its kPngSoftwareText
/// chunk; a `.glb` whose generator is charmix; any other file (JSON, PLY) with `marker`
/// (its charmix format tag) in its first 4 KiB. @throws InputError when it cannot be read.
bool writtenByCharmix(const std::string& path, const std::string& marker);

/// Refuses to replace a file a user made: an existing `path` may be replaced only when
/// `force` is set or writtenByCharmix(path, marker). @throws IoError naming the file
/// otherwise.
void checkReplaceable(const std::string& path, const std::string& marker, bool force);

}  // namespace charmix
