#include "eval/correspondence_score.h"

#include <algorithm>
#include <set>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"

namespace charmix {
namespace {

std::map<std::string, LabelGroup> readGroups(const JsonField& f) {
  if (!f.json().is_object()) f.fail("expected an object of groups");
  std::map<std::string, LabelGroup> out;
  std::set<std::string> seen;
  for (auto it = f.json().begin(); it != f.json().end(); ++it) {
    JsonField g = f[it.key()];
    LabelGroup lg;
    JsonField bones = g["bones"];
    for (size_t i = 0; i < bones.size(); ++i) {
      lg.bones.push_back(bones[i].string());
      if (!seen.insert(lg.bones.back()).second)
        bones[i].fail("bone '" + lg.bones.back() + "' is already in another group");
    }
    if (g.has("accept")) {
      JsonField accept = g["accept"];
      for (size_t i = 0; i < accept.size(); ++i) lg.accept.push_back(accept[i].string());
    }
    if (g.has("void_ok")) lg.voidOk = g["void_ok"].boolean();
    out[it.key()] = lg;
  }
  return out;
}

void checkAccepts(const JsonField& groups, const std::map<std::string, LabelGroup>& mine,
                  const std::map<std::string, LabelGroup>& theirs) {
  for (const auto& [name, g] : mine)
    for (size_t i = 0; i < g.accept.size(); ++i)
      if (!theirs.count(g.accept[i]))
        groups[name]["accept"][i].fail("'" + g.accept[i] +
                                       "' is not a group of the other character");
}

}  // namespace

CorrespondenceLabels readCorrespondenceLabels(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  JsonField root(doc, path, "");
  root["format"].expectString(kCorrespondenceLabelsFormat);
  CorrespondenceLabels l;
  l.file = path;
  l.source = root["source"].string();
  l.target = root["target"].string();
  if (root.has("identity")) l.identity = root["identity"].boolean();
  l.sourceGroups = readGroups(root["source_groups"]);
  l.targetGroups = readGroups(root["target_groups"]);
  checkAccepts(root["source_groups"], l.sourceGroups, l.targetGroups);
  checkAccepts(root["target_groups"], l.targetGroups, l.sourceGroups);
  return l;
}

BoneTags readBoneTags(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  JsonField root(doc, path, "");
  root["format"].expectString(kBoneTagsFormat);
  BoneTags t;
  t.file = path;
  t.character = root["character"].string();
  JsonField tags = root["tags"];
  if (!tags.json().is_object()) tags.fail("expected an object of bone name -> tag");
  for (auto it = tags.json().begin(); it != tags.json().end(); ++it) {
    std::string tag = tags[it.key()].string();
    if (!tagRole(tag).known) tags[it.key()].fail("unknown tag '" + tag + "'");
    t.tags[it.key()] = tag;
  }
  return t;
}

void checkLabelsMatch(const CorrespondenceLabels& labels, const Correspondence& c) {
  std::set<std::string> src, dst;
  for (const CorrespondencePair& p : c.pairs) {
    src.insert(p.source.begin(), p.source.end());
    dst.insert(p.target.begin(), p.target.end());
  }
  auto check = [&](const std::map<std::string, LabelGroup>& groups,
                   const std::set<std::string>& bones, const char* key,
                   const std::string& character) {
    for (const auto& [name, g] : groups)
      for (size_t i = 0; i < g.bones.size(); ++i)
        if (!bones.count(g.bones[i]))
          throw InputError(
              labels.file, std::string(key) + "." + name + ".bones[" + std::to_string(i) + "]",
              "'" + g.bones[i] + "' is not a bone of " + character + " in the correspondence");
  };
  check(labels.sourceGroups, src, "source_groups", "the source (" + c.source.name + ")");
  check(labels.targetGroups, dst, "target_groups", "the target (" + c.target.name + ")");
}

LabelScore scoreCorrespondence(const CorrespondenceLabels& labels, const Correspondence& c) {
  // Partners of every bone, by name, from the pairs.
  // A helper that belongs to no part is no partner: it carries nothing to blend.
  std::map<std::string, std::vector<std::string>> partnerS, partnerD;
  auto counts = [](const std::map<std::string, std::string>& helpers, const std::string& b) {
    auto h = helpers.find(b);
    return h == helpers.end() || !h->second.empty();
  };
  for (const CorrespondencePair& p : c.pairs) {
    for (const std::string& s : p.source) {
      auto& v = partnerS[s];
      for (const std::string& d : p.target)
        if (counts(labels.targetHelpers, d)) v.push_back(d);
    }
    for (const std::string& d : p.target) {
      auto& v = partnerD[d];
      for (const std::string& s : p.source)
        if (counts(labels.sourceHelpers, s)) v.push_back(s);
    }
  }
  LabelScore score;
  auto side = [&](const std::map<std::string, LabelGroup>& mine,
                  const std::map<std::string, LabelGroup>& theirs,
                  const std::map<std::string, std::string>& theirHelpers,
                  const std::map<std::string, std::vector<std::string>>& partners,
                  const char* tag) {
    static const std::vector<std::string> none;
    for (const auto& [name, g] : mine) {
      std::set<std::string> allowed;
      for (const std::string& a : g.accept) {
        auto t = theirs.find(a);
        if (t != theirs.end()) allowed.insert(t->second.bones.begin(), t->second.bones.end());
        for (const auto& [helper, part] : theirHelpers)
          if (part == a) allowed.insert(helper);
      }
      for (const std::string& bone : g.bones) {
        auto found = partners.find(bone);
        const std::vector<std::string>& got = found != partners.end() ? found->second : none;
        bool right;
        if (g.accept.empty())
          right = got.empty();
        else if (got.empty())
          right = g.voidOk;
        else
          right = std::all_of(got.begin(), got.end(),
                              [&](const std::string& x) { return allowed.count(x) > 0; });
        ++score.bones;
        if (right) {
          ++score.bonesRight;
        } else {
          std::string w = std::string(tag) + ":" + bone + " ->";
          for (const std::string& x : got) w += " " + x;
          if (got.empty()) w += " void";
          score.wrong.push_back(w);
        }
      }
    }
  };
  side(labels.sourceGroups, labels.targetGroups, labels.targetHelpers, partnerS, "src");
  side(labels.targetGroups, labels.sourceGroups, labels.sourceHelpers, partnerD, "dst");
  auto allVoid = [](const LabelGroup& g, const std::map<std::string, std::vector<std::string>>& partners) {
    return std::none_of(g.bones.begin(), g.bones.end(), [&](const std::string& b) {
      auto f = partners.find(b);
      return f != partners.end() && !f->second.empty();
    });
  };
  // Each side's wholly void groups whose accepted groups are wholly void too; a part seen
  // lost from the source side is not counted again from the target side.
  std::set<std::string> lostSource;
  auto lostFrom = [&](const std::map<std::string, LabelGroup>& mine,
                      const std::map<std::string, LabelGroup>& theirs,
                      const std::map<std::string, std::vector<std::string>>& myPartners,
                      const std::map<std::string, std::vector<std::string>>& theirPartners,
                      bool sourceSide) {
    const char* me = sourceSide ? "src:" : "dst:";
    const char* them = sourceSide ? "dst:" : "src:";
    for (const auto& [name, g] : mine) {
      if (g.accept.empty() || g.bones.empty() || !allVoid(g, myPartners)) continue;
      std::string counterpart;
      bool bothLost = true, seen = false;
      for (const std::string& a : g.accept) {
        auto t = theirs.find(a);
        if (t == theirs.end() || t->second.bones.empty()) continue;
        bothLost = bothLost && allVoid(t->second, theirPartners);
        seen = seen || (!sourceSide && lostSource.count(a));
        counterpart += (counterpart.empty() ? std::string(them) : std::string(",") + them) + a;
      }
      if (!bothLost || counterpart.empty() || seen) continue;
      if (sourceSide) lostSource.insert(name);
      score.lost.push_back(me + name + " <-> " + counterpart);
    }
  };
  lostFrom(labels.sourceGroups, labels.targetGroups, partnerS, partnerD, true);
  lostFrom(labels.targetGroups, labels.sourceGroups, partnerD, partnerS, false);
  return score;
}

}  // namespace charmix
