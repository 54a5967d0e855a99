/// @file cli.h
/// @brief One table of options per executable that both parses `--x v` / `--x=v` and
/// prints the usage text, and the guarded `main` wrapper that maps exceptions to exit codes.
/// Every table also gets `--threads N` (0 = all cores): parse() caps TBB's worker count for
/// the rest of the process.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace charmix {

struct OptionSpec {
  std::string name;          ///< without dashes: "resolution"
  std::string value;         ///< value placeholder ("N"); empty for a boolean flag
  std::string defaultValue;  ///< shown in usage; empty for none
  std::string help;
};

class CommandLine {
 public:
  /// `positionals` names the positional arguments for the usage line ("CHARACTER").
  CommandLine(std::string program, std::string summary, std::vector<std::string> positionals,
              std::vector<OptionSpec> options);

  /// Parses argv. Returns false when --help was given (usage already printed).
  /// @throws ConfigError on unknown flags, missing values, wrong positional counts.
  bool parse(int argc, const char* const* argv);

  std::string usage() const;
  bool flag(const std::string& name) const;
  bool given(const std::string& name) const { return values_.count(name) > 0; }
  /// The option's value, or its default.
  std::string value(const std::string& name) const;
  double number(const std::string& name, double lo, double hi) const;
  int integer(const std::string& name, int lo, int hi) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  const OptionSpec& spec(const std::string& name) const;
  std::string program_, summary_;
  std::vector<std::string> positionalNames_;
  std::vector<OptionSpec> options_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

/// Runs `body`, printing any error as one line "PROGRAM: error: ..." on stderr and
/// returning the matching ExitCode (2 bad input or flags, 3 unsupported, 4 write failed).
int guardedMain(const std::string& program, const std::function<int()>& body);

}  // namespace charmix
