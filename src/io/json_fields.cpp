#include "io/json_fields.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace charmix {

nlohmann::json JsonField::parse(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, "", "invalid JSON at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::exception& e) {  // a number beyond double range (1e999)
    std::string what = e.what();
    const size_t at = what.find("] ");
    throw InputError(file, "", "invalid JSON: " + (at == std::string::npos ? what : what.substr(at + 2)));
  }
}

void JsonField::fail(const std::string& problem) const {
  throw InputError(file_, path_.empty() ? "(top level)" : path_, problem);
}

JsonField JsonField::operator[](const std::string& key) const {
  if (!v_->is_object()) fail("expected an object");
  auto it = v_->find(key);
  std::string p = path_.empty() ? key : path_ + "." + key;
  if (it == v_->end()) throw InputError(file_, p, "missing");
  return JsonField(*it, file_, p);
}

JsonField JsonField::operator[](size_t index) const {
  if (!v_->is_array()) fail("expected an array");
  std::string p = path_ + "[" + std::to_string(index) + "]";
  if (index >= v_->size()) throw InputError(file_, p, "missing");
  return JsonField((*v_)[index], file_, p);
}

size_t JsonField::size() const {
  if (!v_->is_array()) fail("expected an array");
  return v_->size();
}

double JsonField::number() const {
  if (!v_->is_number()) fail("expected a number");
  double d = v_->get<double>();
  if (!std::isfinite(d)) fail("not finite");
  return d;
}

double JsonField::number(double lo, double hi) const {
  double d = number();
  if (d < lo || d > hi)
    fail("out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return d;
}

int JsonField::integer() const {
  if (!v_->is_number_integer()) fail("expected an integer");
  auto i = v_->get<int64_t>();
  if (i < INT32_MIN || i > INT32_MAX) fail("integer out of range");
  return static_cast<int>(i);
}

int JsonField::integer(int lo, int hi) const {
  int i = integer();
  if (i < lo || i > hi)
    fail("out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return i;
}

std::string JsonField::string() const {
  if (!v_->is_string()) fail("expected a string");
  return v_->get<std::string>();
}

bool JsonField::boolean() const {
  if (!v_->is_boolean()) fail("expected true or false");
  return v_->get<bool>();
}

Vec3 JsonField::vec3() const {
  if (!v_->is_array() || v_->size() != 3) fail("expected [x, y, z]");
  return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
}

void JsonField::expectString(const std::string& expected) const {
  std::string s = string();
  if (s != expected) fail("expected \"" + expected + "\", found \"" + s + "\"");
}

namespace {

void dumpInto(const nlohmann::ordered_json& v, int indent, size_t width, std::string& out) {
  std::string compact = v.dump();
  bool scalars = v.is_array() && std::all_of(v.begin(), v.end(), [](const auto& e) {
                   return e.is_primitive();
                 });
  if (!v.is_structured() || scalars || compact.size() + indent <= width) {
    out += compact;
    return;
  }
  const std::string pad(indent + 2, ' ');
  out += v.is_object() ? "{\n" : "[\n";
  size_t i = 0;
  for (auto it = v.begin(); it != v.end(); ++it, ++i) {
    out += pad;
    if (v.is_object()) out += nlohmann::ordered_json(it.key()).dump() + ": ";
    dumpInto(*it, indent + 2, width, out);
    out += i + 1 < v.size() ? ",\n" : "\n";
  }
  out += std::string(indent, ' ') + (v.is_object() ? "}" : "]");
}

}  // namespace

std::string dumpReadable(const nlohmann::ordered_json& value, size_t inlineWidth) {
  std::string out;
  dumpInto(value, 0, inlineWidth, out);
  return out + "\n";
}

}  // namespace charmix
