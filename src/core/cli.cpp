#include "core/cli.h"

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <new>
#include <sstream>

#include <tbb/global_control.h>

#include <memory>

#include "core/errors.h"

namespace charmix {
namespace {

/// The process-wide TBB limit set by --threads; lives until exit.
std::unique_ptr<tbb::global_control>& threadLimit() {
  static std::unique_ptr<tbb::global_control> limit;
  return limit;
}

}  // namespace

CommandLine::CommandLine(std::string program, std::string summary,
                         std::vector<std::string> positionals, std::vector<OptionSpec> options)
    : program_(std::move(program)),
      summary_(std::move(summary)),
      positionalNames_(std::move(positionals)),
      options_(std::move(options)) {
  // Every executable takes --threads (render declares its own, with the same meaning).
  bool hasThreads = false;
  for (const OptionSpec& o : options_) hasThreads = hasThreads || o.name == "threads";
  if (!hasThreads) options_.push_back({"threads", "N", "0", "worker threads, 0 = all cores"});
  options_.push_back({"help", "", "", "print this text and exit"});
}

const OptionSpec& CommandLine::spec(const std::string& name) const {
  for (const OptionSpec& o : options_)
    if (o.name == name) return o;
  throw ConfigError("unknown option --" + name + " (see --help)");
}

bool CommandLine::parse(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), val;
      bool inlineValue = false;
      auto eq = name.find('=');
      if (eq != std::string::npos) {
        val = name.substr(eq + 1);
        name = name.substr(0, eq);
        inlineValue = true;
      }
      const OptionSpec& o = spec(name);
      if (o.value.empty()) {
        if (inlineValue) throw ConfigError("--" + name + " takes no value");
        val = "1";
      } else if (!inlineValue) {
        if (i + 1 >= argc) throw ConfigError("--" + name + " needs a value " + o.value);
        val = argv[++i];
      }
      if (values_.count(name)) throw ConfigError("--" + name + " given twice");
      values_[name] = val;
    } else if (a == "-o") {
      if (i + 1 >= argc) throw ConfigError("-o needs a value");
      if (values_.count("output")) throw ConfigError("-o/--output given twice");
      spec("output");
      values_["output"] = argv[++i];
    } else if (a.size() > 1 && a[0] == '-') {
      throw ConfigError("unknown option " + a + " (see --help)");
    } else {
      positional_.push_back(a);
    }
  }
  if (values_.count("help")) {
    std::cout << usage();
    return false;
  }
  if (positional_.size() != positionalNames_.size()) {
    std::ostringstream s;
    s << "expected " << positionalNames_.size() << " argument(s)";
    for (const auto& p : positionalNames_) s << " " << p;
    s << ", got " << positional_.size() << " (see --help)";
    throw ConfigError(s.str());
  }
  const int threads = integer("threads", 0, 1024);
  if (threads > 0)
    threadLimit() = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  return true;
}

std::string CommandLine::usage() const {
  std::ostringstream s;
  s << "usage: " << program_;
  for (const auto& p : positionalNames_) s << " " << p;
  s << " [options]\n\n" << summary_ << "\n\noptions:\n";
  auto leftOf = [](const OptionSpec& o) {
    return "  " + std::string(o.name == "output" ? "-o, " : "") + "--" + o.name +
           (o.value.empty() ? "" : " " + o.value);
  };
  size_t column = 28;  // the help texts start in one column, past the longest option
  for (const OptionSpec& o : options_) column = std::max(column, leftOf(o).size() + 2);
  for (const OptionSpec& o : options_) {
    const std::string left = leftOf(o);
    s << left << std::string(column - left.size(), ' ') << o.help;
    if (!o.defaultValue.empty()) s << " (default: " << o.defaultValue << ")";
    s << "\n";
  }
  return s.str();
}

bool CommandLine::flag(const std::string& name) const {
  spec(name);
  return values_.count(name) > 0;
}

std::string CommandLine::value(const std::string& name) const {
  const OptionSpec& o = spec(name);
  auto it = values_.find(name);
  return it != values_.end() ? it->second : o.defaultValue;
}

double CommandLine::number(const std::string& name, double lo, double hi) const {
  std::string v = value(name);
  size_t used = 0;
  double d;
  try {
    d = std::stod(v, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != v.size()) throw ConfigError("--" + name + ": '" + v + "' is not a number");
  if (!(d >= lo && d <= hi))
    throw ConfigError("--" + name + ": " + v + " is outside [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  return d;
}

int CommandLine::integer(const std::string& name, int lo, int hi) const {
  std::string v = value(name);
  size_t used = 0;
  long d = 0;
  try {
    d = std::stol(v, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != v.size())
    throw ConfigError("--" + name + ": '" + v + "' is not a whole number");
  if (d < lo || d > hi)
    throw ConfigError("--" + name + ": " + v + " is outside [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  return static_cast<int>(d);
}

int guardedMain(const std::string& program, const std::function<int()>& body) {
  // Keep freed memory for reuse instead of handing it back: the stages allocate and free
  // large blocks (dense part blocks, lattices) in turn, and every page handed back costs a
  // fault when touched again (voxelize: 40% fewer page faults, ~15% less CPU).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  auto report = [&](const std::string& msg) {
    std::string line = msg;
    for (char& c : line)
      if (c == '\n' || c == '\r') c = ' ';
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), line.c_str());
  };
  try {
    return body();
  } catch (const UnsupportedError& e) {
    report(std::string("unsupported: ") + e.what());
    return kExitUnsupported;
  } catch (const InputError& e) {
    report(e.what());
    return kExitBadInput;
  } catch (const ConfigError& e) {
    report(e.what());
    return kExitBadInput;
  } catch (const IoError& e) {
    report(e.what());
    return kExitWriteFailed;
  } catch (const std::bad_alloc&) {
    report("out of memory");
    return kExitInternal;
  } catch (const std::exception& e) {
    report(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}

}  // namespace charmix
