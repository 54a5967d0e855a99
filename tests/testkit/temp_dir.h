/// @file temp_dir.h
/// @brief A fresh folder per test under the system temp dir, removed afterwards.
#pragma once

#include <string>

namespace charmix::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Runs a shell command line, capturing stderr into `*err` (may be null); returns the exit code.
int runCommand(const std::string& command, std::string* out, std::string* err);

/// Bytes of a file as a string.
std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);

}  // namespace charmix::testing
