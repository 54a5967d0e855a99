/// @file json_fields.h
/// @brief Typed access to JSON fields whose errors name the file and the key path
/// (`bones[3].head[1]: expected a number`), shared by every charmix JSON reader.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/math.h"

namespace charmix {

/// A JSON value together with the file it came from and its key path.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, std::string file, std::string path)
      : v_(&value), file_(std::move(file)), path_(std::move(path)) {}

  /// Parses `text` from `file`. @throws InputError with the parser's byte position.
  static nlohmann::json parse(const std::string& text, const std::string& file);

  const nlohmann::json& json() const { return *v_; }
  const std::string& path() const { return path_; }
  bool has(const std::string& key) const { return v_->is_object() && v_->contains(key); }

  JsonField operator[](const std::string& key) const;  ///< required member
  JsonField operator[](size_t index) const;             ///< required element
  size_t size() const;                                  ///< array length (must be an array)

  double number() const;
  double number(double lo, double hi) const;  ///< with range check
  int integer() const;
  int integer(int lo, int hi) const;
  std::string string() const;
  bool boolean() const;
  Vec3 vec3() const;  ///< [x, y, z], finite
  /// Fails unless the value is a string equal to `expected`.
  void expectString(const std::string& expected) const;

  [[noreturn]] void fail(const std::string& problem) const;

 private:
  const nlohmann::json* v_;
  std::string file_, path_;
};

/// Pretty JSON for files people read and edit: arrays of scalars and any value whose
/// compact form fits in `inlineWidth` characters stay on one line; the rest is indented.
std::string dumpReadable(const nlohmann::ordered_json& value, size_t inlineWidth = 100);

inline nlohmann::json toJson(Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace charmix
