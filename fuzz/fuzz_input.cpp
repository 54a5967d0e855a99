#include "fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace charmix::fuzz {
namespace {

std::string& scratchDir() {
  static std::string dir;
  return dir;
}

void removeScratch() {
  std::error_code ec;
  if (!scratchDir().empty()) std::filesystem::remove_all(scratchDir(), ec);
}

}  // namespace

std::string scratchPath(const std::string& name) {
  static const std::string dir = [] {  // also kept in scratchDir() for the exit hook
    std::error_code ec;
    std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("charmix-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d, ec);
    scratchDir() = d.string();
    std::atexit(removeScratch);
    return d.string();
  }();
  return dir + "/" + name;
}

std::string writeInput(const std::string& name, const uint8_t* data, size_t size) {
  std::string path = scratchPath(name);
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace charmix::fuzz
