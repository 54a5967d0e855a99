#include "core/body_parts.h"

#include <algorithm>
#include <iterator>
#include <set>

namespace charmix {

TagRole tagRole(const std::string& tag) {
  if (tag.rfind("helper:", 0) == 0) {
    const TagRole part = tagRole(tag.substr(7));
    return {"helper", 0, part.known && part.family != "helper"};
  }
  auto side = [&](const std::string& stem, std::string& s) {
    if (tag.size() == stem.size() + 2 && tag.compare(0, stem.size(), stem) == 0 &&
        tag[stem.size()] == '.' && (tag.back() == 'L' || tag.back() == 'R')) {
      s = tag.substr(tag.size() - 1);
      return true;
    }
    return false;
  };
  static const std::vector<std::pair<std::string, std::pair<std::string, int>>> limbs = {
      {"arm", {"fore", 0}},        {"leg.front", {"fore", 0}}, {"wing", {"fore", 0}},
      {"fin", {"fore", 0}},        {"leg1", {"fore", 0}},      {"leg2", {"fore", 0}},
      {"hand", {"fore", 1}},       {"foot.front", {"fore", 1}},
      {"finger", {"fore", 2}},     {"leg", {"hind", 0}},       {"leg.back", {"hind", 0}},
      {"leg3", {"hind", 0}},       {"leg4", {"hind", 0}},      {"foot", {"hind", 1}},
      {"foot.back", {"hind", 1}},  {"toe", {"hind", 2}},       {"ear", {"head", 2}}};
  std::string s;
  for (const auto& [stem, role] : limbs)
    if (side(stem, s))
      return {role.first == "head" ? "head" : role.first + "." + s, role.second, true};
  static const std::map<std::string, std::pair<std::string, int>> single = {
      {"spine", {"trunk", 0}}, {"abdomen", {"trunk", 0}}, {"neck", {"head", 0}},
      {"head", {"head", 1}},   {"jaw", {"head", 2}},      {"tail", {"tail", 0}},
      {"fin", {"fin", 0}},     {"prop", {"prop", 0}},     {"helper", {"helper", 0}}};
  auto it = single.find(tag);
  if (it != single.end()) return {it->second.first, it->second.second, true};
  return {};
}

namespace {

/// The level of `family` in `levels` that a part at `level` meets: the same level, else
/// the nearest lower one, else the nearest higher one; -1 when the family is absent.
int meetingLevel(const std::map<int, int>& levels, int level) {
  if (levels.empty()) return -1;
  if (levels.count(level)) return level;
  auto it = levels.lower_bound(level);
  if (it != levels.begin()) return std::prev(it)->first;
  return it->first;
}

std::map<std::string, LabelGroup> deriveSide(const BoneTags& mine, const BoneTags& theirs,
                                             std::map<std::string, std::string>& helpers) {
  // Groups per tag, and per family: level -> how many groups (tags) hold it.
  std::map<std::string, std::map<int, int>> myLevels, theirLevels;
  std::map<std::string, std::vector<std::string>> theirTagsOf;  // family -> tags
  std::map<std::string, LabelGroup> out;
  for (const auto& [bone, tag] : mine.tags) {
    if (tagRole(tag).family == "helper") {
      helpers[bone] = tag.size() > 7 ? tag.substr(7) : "";
      continue;
    }
    LabelGroup& g = out[tag];
    if (g.bones.empty()) ++myLevels[tagRole(tag).family][tagRole(tag).level];
    g.bones.push_back(bone);
  }
  std::set<std::string> seen;
  for (const auto& [bone, tag] : theirs.tags) {
    if (tagRole(tag).family == "helper" || !seen.insert(tag).second) continue;
    TagRole r = tagRole(tag);
    ++theirLevels[r.family][r.level];
    theirTagsOf[r.family].push_back(tag);
  }
  for (auto& [tag, g] : out) {
    const TagRole r = tagRole(tag);
    const std::map<int, int>& mineL = myLevels[r.family];
    const std::map<int, int>& theirL = theirLevels[r.family];
    for (const std::string& other : theirTagsOf[r.family]) {
      const int l = tagRole(other).level;
      // Exactly the same level, or one side's level meets the other's when it lacks it.
      if (l == r.level || meetingLevel(mineL, l) == r.level || meetingLevel(theirL, r.level) == l)
        g.accept.push_back(other);
    }
    // An eight-legged body's abdomen is its back half: a tail may take it, and it a tail.
    if (tag == "abdomen" || tag == "tail")
      for (const char* other : {"tail", "abdomen"})
        if (tag != other && theirs.tags.size() &&
            std::any_of(theirs.tags.begin(), theirs.tags.end(),
                        [&](const auto& kv) { return kv.second == other; }))
          g.accept.push_back(other);
    std::sort(g.accept.begin(), g.accept.end());
    g.accept.erase(std::unique(g.accept.begin(), g.accept.end()), g.accept.end());
    const auto same = theirL.find(r.level);
    const bool counterpart = same != theirL.end();
    const bool moreLimbs = counterpart && mineL.at(r.level) > same->second;
    g.voidOk = !g.accept.empty() && (!counterpart || moreLimbs || r.family == "prop" ||
                                     (tag == "tail" && !theirLevels.count("tail")));
  }
  return out;
}

}  // namespace

CorrespondenceLabels deriveLabels(const BoneTags& a, const BoneTags& b) {
  CorrespondenceLabels l;
  l.file = a.file + " + " + b.file;
  l.source = a.character;
  l.target = b.character;
  std::set<std::string> an, bn;
  for (const auto& kv : a.tags) an.insert(kv.first);
  for (const auto& kv : b.tags) bn.insert(kv.first);
  l.identity = an == bn && a.tags == b.tags;
  l.sourceGroups = deriveSide(a, b, l.sourceHelpers);
  l.targetGroups = deriveSide(b, a, l.targetHelpers);
  return l;
}

}  // namespace charmix
