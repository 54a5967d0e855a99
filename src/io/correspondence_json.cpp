#include "io/correspondence_json.h"

#include <cmath>
#include <set>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"

namespace charmix {

std::string pairKind(size_t s, size_t t) {
  if (s == 1 && t == 1) return "one_to_one";
  if ((s == 1 && t >= 2) || (t == 1 && s >= 2)) return "one_to_many";
  if ((s == 1 && t == 0) || (s == 0 && t == 1)) return "one_to_void";
  return "";
}

void writeCorrespondenceJson(const std::string& path, const Correspondence& c) {
  using ojson = nlohmann::ordered_json;
  // Rig paths relative to this file's folder, so the folder of outputs can move.
  auto side = [&path](const CorrespondenceSide& s) {
    return ojson{{"name", s.name}, {"file", pathForFile(s.file, path)}, {"bones", s.bones}};
  };
  ojson pairs = ojson::array();
  for (const CorrespondencePair& p : c.pairs) {
    ojson j{{"kind", p.kind}, {"source", p.source}, {"target", p.target}};
    if (p.cost >= 0) j["cost"] = std::round(p.cost * 1e4) / 1e4;  // readable, stable
    pairs.push_back(j);
  }
  ojson doc{{"format", kCorrespondenceFormat},
            {"source", side(c.source)},
            {"target", side(c.target)},
            {"pairs", pairs}};
  writeFileAtomic(path, dumpReadable(doc));
}

Correspondence readCorrespondenceJson(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  JsonField root(doc, path, "");
  root["format"].expectString(kCorrespondenceFormat);
  Correspondence c;
  auto side = [&path](const JsonField& f) {
    CorrespondenceSide s;
    s.name = f["name"].string();
    s.file = resolvePath(f["file"].string(), path);
    s.bones = f["bones"].integer(0, 1 << 20);
    return s;
  };
  c.source = side(root["source"]);
  c.target = side(root["target"]);
  JsonField pairs = root["pairs"];
  std::set<std::string> seenS, seenT;
  for (size_t i = 0; i < pairs.size(); ++i) {
    JsonField p = pairs[i];
    CorrespondencePair cp;
    cp.kind = p["kind"].string();
    auto names = [](const JsonField& f, std::set<std::string>& seen) {
      std::vector<std::string> v;
      for (size_t k = 0; k < f.size(); ++k) {
        std::string n = f[k].string();
        if (!seen.insert(n).second) f[k].fail("bone '" + n + "' is already in another pair");
        v.push_back(n);
      }
      return v;
    };
    cp.source = names(p["source"], seenS);
    cp.target = names(p["target"], seenT);
    if (p.has("cost")) cp.cost = p["cost"].number(0, 1e30);
    std::string kind = pairKind(cp.source.size(), cp.target.size());
    if (kind.empty())
      p.fail("a pair needs one bone on one side and one or more (or none) on the other");
    if (cp.kind != kind) p["kind"].fail("is '" + cp.kind + "' but the sides make it '" + kind + "'");
    c.pairs.push_back(cp);
  }
  return c;
}

void checkCovers(const Correspondence& c, const Skeleton& source, const Skeleton& target,
                 const std::string& file) {
  auto check = [&](const Skeleton& sk, bool isSource) {
    const char* which = isSource ? "source" : "target";
    std::vector<int> count(sk.size(), 0);
    for (size_t i = 0; i < c.pairs.size(); ++i)
      for (const std::string& n : isSource ? c.pairs[i].source : c.pairs[i].target) {
        int b = sk.find(n);
        std::string field = "pairs[" + std::to_string(i) + "]." + which;
        if (b < 0) throw InputError(file, field, "no bone '" + n + "' in the " + which + " skeleton");
        if (++count[b] > 1) throw InputError(file, field, "bone '" + n + "' appears twice");
      }
    for (int b = 0; b < sk.size(); ++b)
      if (count[b] == 0)
        throw InputError(file, "pairs", std::string(which) + " bone '" + sk.bones[b].name +
                                            "' is in no pair");
  };
  check(source, true);
  check(target, false);
}

}  // namespace charmix
