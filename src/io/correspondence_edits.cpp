#include "io/correspondence_edits.h"

#include "io/file_bytes.h"
#include "io/json_fields.h"

namespace charmix {

CorrespondenceEdits readCorrespondenceEdits(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  JsonField root(doc, path, "");
  root["format"].expectString(kCorrespondenceEditsFormat);
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "format" && it.key() != "pairs") root[it.key()].fail("unknown key");
  CorrespondenceEdits e;
  e.file = path;
  JsonField pairs = root["pairs"];
  for (size_t i = 0; i < pairs.size(); ++i) {
    JsonField p = pairs[i];
    for (auto it = p.json().begin(); it != p.json().end(); ++it)
      if (it.key() != "source" && it.key() != "target") p[it.key()].fail("unknown key");
    auto name = [](const JsonField& f) -> std::string {
      const nlohmann::json& j = f.json();
      if (j.is_null()) return "";
      if (j.is_array()) {
        if (j.empty()) return "";
        if (j.size() > 1) f.fail("an edit pairs single bones (one name or none per side)");
        return f[0].string();
      }
      std::string s = f.string();
      if (s.empty()) f.fail("empty bone name");
      return s;
    };
    CorrespondenceEdit ed;
    ed.source = name(p["source"]);
    ed.target = name(p["target"]);
    ed.field = p.path().empty() ? "pairs[" + std::to_string(i) + "]" : p.path();
    if (ed.source.empty() && ed.target.empty()) p.fail("names no bone on either side");
    e.pairs.push_back(ed);
  }
  return e;
}

std::string correspondenceEditsText(const CorrespondenceEdits& edits) {
  nlohmann::ordered_json doc;
  doc["format"] = kCorrespondenceEditsFormat;
  doc["pairs"] = nlohmann::ordered_json::array();
  for (const CorrespondenceEdit& e : edits.pairs) {
    nlohmann::ordered_json p;
    p["source"] = e.source.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(e.source);
    p["target"] = e.target.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(e.target);
    doc["pairs"].push_back(p);
  }
  return dumpReadable(doc);
}

void writeCorrespondenceEdits(const std::string& path, const CorrespondenceEdits& edits) {
  writeFileAtomic(path, correspondenceEditsText(edits));
}

}  // namespace charmix
