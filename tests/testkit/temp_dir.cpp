#include "testkit/temp_dir.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace charmix::testing {

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "charmix-test-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) std::abort();
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

int runCommand(const std::string& command, std::string* out, std::string* err) {
  TempDir d;
  std::string full = command + " >" + d.file("out") + " 2>" + d.file("err") + " </dev/null";
  int status = std::system(full.c_str());
  if (out) *out = readText(d.file("out"));
  if (err) *err = readText(d.file("err"));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace charmix::testing
