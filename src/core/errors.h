/// @file errors.h
/// @brief The library's typed exceptions. Each `main` catches them once and maps them to
/// distinct exit codes, so scripts and build graphs can tell bad input from a full disk.
#pragma once

#include <stdexcept>
#include <string>

namespace charmix {

/// Exit codes shared by every executable.
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,     ///< a bug: an invariant broke
  kExitBadInput = 2,     ///< unreadable or invalid input, bad flags
  kExitUnsupported = 3,  ///< valid input that uses a feature charmix does not handle
  kExitWriteFailed = 4,  ///< an output could not be written
};

/// An error about one input file; `what()` reads "FILE: FIELD: problem" (field optional).
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& problem)
      : std::runtime_error(compose(file, field, problem)), file_(file), field_(field) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 protected:
  static std::string compose(const std::string& file, const std::string& field,
                             const std::string& problem) {
    std::string s = file.empty() ? std::string() : file + ": ";
    if (!field.empty()) s += field + ": ";
    return s + problem;
  }

 private:
  std::string file_, field_;
};

/// Valid input that needs a feature charmix does not implement (exit 3).
class UnsupportedError : public InputError {
 public:
  using InputError::InputError;
};

/// Bad flags or settings (exit 2).
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be written (exit 4).
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& file, const std::string& problem)
      : std::runtime_error(file + ": " + problem) {}
};

}  // namespace charmix
