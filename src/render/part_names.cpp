#include "render/part_names.h"

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"
#include "io/rig_json.h"
#include "io/unified_json.h"

namespace charmix {

std::vector<std::string> readPartNames(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  const std::string format = doc.is_object() && doc.contains("format") && doc["format"].is_string()
                                 ? doc["format"].get<std::string>()
                                 : std::string();
  std::vector<std::string> names;
  if (format == kUnifiedFormat) {
    for (const auto& b : readUnifiedJson(path).skeleton.bones) names.push_back(b.name);
  } else if (format == kRigFormat) {
    for (const auto& b : readRigJson(path).skeleton.bones) names.push_back(b.name);
  } else {
    throw InputError(path, "format",
                     std::string("expected \"") + kUnifiedFormat + "\" or \"" + kRigFormat + "\"");
  }
  return names;
}

}  // namespace charmix
