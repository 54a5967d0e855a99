#include "shot/plan_text.h"

#include <cstdio>

namespace charmix {

std::string unplannableWord(const std::string& word) {
  for (char ch : word) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", c);
      const std::string name = c == '\n'   ? "a newline"
                               : c == '\r' ? "a carriage return"
                               : c == '\t' ? "a tab"
                                           : "the control character " + std::string(code);
      return "holds " + name +
             ", which no build.ninja, Makefile or job script line can carry";
    }
  }
  return "";
}

std::string unplannablePath(const std::string& path) {
  std::string why = unplannableWord(path);
  if (!why.empty()) return why;
  for (char c : path)
    if (std::string(";=|%*?[]()\\").find(c) != std::string::npos)
      return std::string("holds '") + c +
             "', which a Makefile cannot quote in a file name (rename the file or folder)";
  if (!path.empty() && path[0] == '~') return "starts with '~', which make expands to a home folder";
  if (!path.empty() && path.back() == '&') return "ends in '&', which make reads as a grouped target";
  return "";
}

std::string visibleText(const std::string& text) {
  std::string s;
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '\n') s += "\\n";
    else if (c == '\r') s += "\\r";
    else if (c == '\t') s += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02x", c);
      s += code;
    } else s += ch;
  }
  return s;
}

std::string ninjaPath(const std::string& p) {
  std::string s;
  for (char c : p) {
    if (c == '$' || c == ' ' || c == ':') s += '$';
    s += c;
  }
  return s;
}

std::string ninjaValue(const std::string& v) {
  std::string s;
  for (char c : v) s += c == '$' ? std::string("$$") : std::string(1, c);
  return s;
}

std::string makePath(const std::string& p) {
  std::string s;
  for (char c : p) {
    if (c == ' ' || c == ':' || c == '#') s += '\\';
    if (c == '$') s += '$';
    s += c;
  }
  return s;
}

std::string makeRecipe(const std::string& shellLine) { return ninjaValue(shellLine); }

std::string unsbatchableValue(const std::string& value) {
  if (std::string why = unplannableWord(value); !why.empty()) return why;
  if (value.find('"') != std::string::npos) return "holds '\"', which an #SBATCH line cannot quote";
  return "";
}

std::string sbatchValue(const std::string& v) { return "\"" + v + "\""; }

}  // namespace charmix
