#include "io/file_bytes.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <mutex>
#include <random>
#include <set>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "io/vdb_file_id.h"

namespace charmix {

std::vector<unsigned char> readFileBytes(const std::string& path) {
  const FileView view(path);
  return std::vector<unsigned char>(view.data(), view.data() + view.size());
}

namespace {

/// This machine's name as it goes into temporary names: letters, digits, '-' and '_' only
/// (no '.', which separates the name's fields).
const std::string& hostTag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') std::strcpy(name, "host");
    std::string t = name;
    for (char& c : t)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
    return t;
  }();
  return tag;
}

/// 16 hex digits no other writer draws: a second writer on another machine of a shared
/// folder, or one whose pid matches after a restart, never picks this writer's name.
std::string randomTag() {
  static std::mutex m;
  static std::random_device rd;
  std::lock_guard<std::mutex> lock(m);
  const uint64_t r = (uint64_t(rd()) << 32) ^ uint64_t(rd());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(r));
  return hex;
}

/// Removes the temporaries in `p`'s folder left by writers that were killed (SIGKILL,
/// power loss): the files ".STEM.tmp.HOST.PID.RANDOM.EXT" written on this machine by a PID
/// that no longer runs. A live writer's are kept, and so are every other machine's: their
/// PIDs say nothing here.
void removeStaleTemps(const std::filesystem::path& p) {
  namespace fs = std::filesystem;
  // Once per folder and process: a planner writing thousands of command stamps into one
  // folder scanned it once per stamp (quadratic in the frames).
  fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  {
    static std::mutex m;
    static std::set<std::string> done;
    std::lock_guard<std::mutex> lock(m);
    if (!done.insert(dir.string()).second) return;
  }
  const std::string tag = ".tmp." + hostTag() + ".";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    // ".STEM" TAG "PID.RANDOM" ".EXT" (or no extension)
    const std::string name = it->path().filename().string();
    const size_t at = name.find(tag);
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    std::string mid = name.substr(at + tag.size());
    const size_t dot = mid.find('.');
    if (dot == 0 || dot == std::string::npos || mid.size() < dot + 17 ||
        (mid.size() > dot + 17 && mid[dot + 17] != '.') ||
        mid.find_first_not_of("0123456789") < dot ||
        mid.substr(dot + 1, 16).find_first_not_of("0123456789abcdef") != std::string::npos)
      continue;
    const long pid = std::strtol(mid.substr(0, dot).c_str(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

}  // namespace

InputFile::InputFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "is a folder, not a file");
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; it is refused below.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, "", "not a regular file (a device, FIFO or socket is never read)");
  }
  if (static_cast<unsigned long long>(st.st_size) > kMaxInputBytes) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, "", std::to_string(st.st_size) + " bytes is more than the " +
                                   std::to_string(kMaxInputBytes >> 30) + " GiB an input may hold");
  }
  size_ = static_cast<size_t>(st.st_size);
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
}

InputFile::~InputFile() { ::close(fd_); }

FileView::FileView(const std::string& path) {
  const InputFile file(path);
  const int fd = file.fd();
  // Block reads (a byte-at-a-time iterator cost more than hashing the bytes): the size
  // fstat reported is only a first guess for a file that is still growing, so reads go on
  // in doubling pieces, up to the input cap.
  size_t capacity = file.size() > 0 ? file.size() + 1 : 1 << 16;
  data_.reset(new unsigned char[capacity]);
  for (;;) {
    if (size_ == capacity) {
      if (capacity > kMaxInputBytes)
        throw InputError(path, "", "grew past the " + std::to_string(kMaxInputBytes >> 30) +
                                       " GiB an input may hold while it was read");
      std::unique_ptr<unsigned char[]> bigger(new unsigned char[capacity * 2]);
      std::memcpy(bigger.get(), data_.get(), size_);
      data_ = std::move(bigger);
      capacity *= 2;
    }
    const ssize_t n = ::read(fd, data_.get() + size_, capacity - size_);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "", std::string("read failed: ") + std::strerror(errno));
    }
    if (n == 0) break;
    size_ += static_cast<size_t>(n);
  }
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  // A hidden sibling that keeps the extension, for libraries that pick the format by it.
  std::filesystem::path p(path_);
  removeStaleTemps(p);
  temp_ = (p.parent_path() / ("." + p.stem().string() + ".tmp." + hostTag() + "." +
                              std::to_string(::getpid()) + "." + randomTag() +
                              p.extension().string()))
              .string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());  // this writer's own name: nobody else's
}

void AtomicFile::write(const std::string& data, bool sync) {
  int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path_, std::string("cannot create: ") + std::strerror(errno));
  size_t off = 0;
  while (off < data.size()) {
    ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      throw IoError(path_, std::string("write failed: ") + std::strerror(e));
    }
    off += static_cast<size_t>(n);
  }
  if (sync && ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw IoError(path_, std::string("flush failed: ") + std::strerror(e));
  }
  if (::close(fd) != 0) throw IoError(path_, std::string("close failed: ") + std::strerror(errno));
  synced_ = true;
}

void AtomicFile::commit() {
  // Libraries (OpenVDB, OpenImageIO) close without fsync: flush before the rename, so
  // the new name never points at blocks still in flight. write() has already.
  if (!synced_) {
    int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw IoError(path_, std::string("cannot reopen: ") + std::strerror(errno));
    const bool synced = ::fsync(fd) == 0;
    const int err = errno;
    ::close(fd);
    if (!synced) throw IoError(path_, std::string("flush failed: ") + std::strerror(err));
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw IoError(path_, std::string("cannot move into place: ") + std::strerror(errno));
  committed_ = true;
}

void writeFileAtomic(const std::string& path, const std::string& data) {
  AtomicFile f(path);
  f.write(data);
  f.commit();
}

std::string pathForFile(const std::string& target, const std::string& referencingFile) {
  namespace fs = std::filesystem;
  fs::path t(target);
  if (t.is_absolute()) return target;
  std::error_code ec;
  fs::path base = fs::absolute(fs::path(referencingFile), ec).parent_path();
  fs::path abs = fs::absolute(t, ec);
  fs::path rel = fs::relative(abs, base, ec);
  return ec || rel.empty() ? abs.string() : rel.string();
}

std::string resolvePath(const std::string& stored, const std::string& referencingFile) {
  namespace fs = std::filesystem;
  fs::path s(stored);
  if (s.is_absolute()) return stored;
  std::error_code ec;
  fs::path beside = fs::path(referencingFile).parent_path() / s;
  if (fs::exists(beside, ec)) return beside.lexically_normal().string();
  return fs::exists(s, ec) ? stored : beside.lexically_normal().string();
}

namespace {

std::string lowerExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool startsWith(const std::string& s, const char* magic, size_t n) {
  return s.size() >= n && std::memcmp(s.data(), magic, n) == 0;
}

}  // namespace

bool writtenByCharmix(const std::string& path, const std::string& marker) {
  const InputFile file(path);
  const std::string ext = lowerExtension(path);
  // A charmix VDB carries a hash of its own bytes as its id (vdb_file_id.h): proof, where a
  // word inside the file is not. A damaged one (kMismatch) was still charmix's.
  if (ext == ".vdb") {
    const VdbFileId id = checkVdbFileId(file.fd(), path);
    return id == VdbFileId::kMatches || id == VdbFileId::kMismatch;
  }
  std::string head(4096, '\0');
  ssize_t n;
  while ((n = ::pread(file.fd(), head.data(), head.size(), 0)) < 0 && errno == EINTR) {}
  head.resize(n > 0 ? size_t(n) : 0);
  // Binary formats: the format's magic, then the tag charmix's writer puts in its header.
  if (ext == ".exr")
    return startsWith(head, "\x76\x2f\x31\x01", 4) &&
           head.find(std::string("charmix:version\0string", 23)) != std::string::npos;
  if (ext == ".png")
    return startsWith(head, "\x89PNG\r\n\x1a\n", 8) &&
           head.find(std::string(kPngSoftwareText, sizeof kPngSoftwareText - 1)) !=
               std::string::npos;
  if (ext == ".glb")
    return startsWith(head, "glTF", 4) && head.find("\"generator\":\"charmix") != std::string::npos;
  // Text formats: the format tag (a JSON "format" value, a PLY comment), in a file of that
  // format. No tag, no proof.
  if (marker.empty()) return false;
  if (ext == ".ply" && !startsWith(head, "ply", 3)) return false;
  if (ext == ".json" && head.find_first_not_of(" \t\r\n") != head.find('{')) return false;
  return head.find(marker) != std::string::npos;
}

void checkReplaceable(const std::string& path, const std::string& marker, bool force) {
  std::error_code ec;
  if (force || !std::filesystem::exists(path, ec)) return;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a folder");
  bool ours = false;
  try {
    ours = writtenByCharmix(path, marker);
  } catch (const InputError&) {
    ours = false;  // a device, a FIFO, an unreadable file: not one charmix wrote
  }
  if (!ours) throw IoError(path, "exists and was not written by charmix; pass --force to replace it");
}

}  // namespace charmix
