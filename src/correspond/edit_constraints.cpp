#include "correspond/edit_constraints.h"

#include <map>

#include "core/errors.h"

namespace charmix {
MatchConstraints resolveEdits(const CorrespondenceEdits& edits, const Skeleton& source,
                              const Skeleton& target) {
  MatchConstraints c;
  std::map<int, std::string> usedS, usedD;  // bone -> field that used it
  std::vector<std::string> pairField;
  // A named bone of one side, checked: it exists and no earlier edit used it.
  auto resolve = [&](const std::string& name, const Skeleton& sk, std::map<int, std::string>& used,
                     const std::string& editField, const std::string& side) {
    if (name.empty()) return -1;
    const std::string field = editField + "." + side;
    int b = sk.find(name);
    if (b < 0)
      throw InputError(edits.file, field, "no bone '" + name + "' in the " + side + " skeleton");
    if (used.count(b))
      throw InputError(edits.file, field, "bone '" + name + "' is already used by " + used[b]);
    used[b] = editField;
    return b;
  };
  for (const CorrespondenceEdit& e : edits.pairs) {
    int s = resolve(e.source, source, usedS, e.field, "source");
    int d = resolve(e.target, target, usedD, e.field, "target");
    if (s >= 0 && d >= 0) {
      c.pairs.push_back({s, d});
      pairField.push_back(e.field);
    } else if (s >= 0) {
      c.sourceVoid.push_back(s);
    } else {
      c.targetVoid.push_back(d);
    }
  }
  // A hierarchical correspondence keeps ancestry: pairs (s1, d1), (s2, d2) need
  // s1 above s2 exactly when d1 is above d2.
  for (size_t i = 0; i < c.pairs.size(); ++i)
    for (size_t j = 0; j < c.pairs.size(); ++j) {
      if (i == j) continue;
      auto [s1, d1] = c.pairs[i];
      auto [s2, d2] = c.pairs[j];
      if (source.isAncestor(s1, s2) != target.isAncestor(d1, d2))
        throw InputError(edits.file, pairField[j],
                         "pair ('" + source.bones[s2].name + "', '" + target.bones[d2].name +
                             "') breaks the hierarchy with " + pairField[i] + " ('" +
                             source.bones[s1].name + "', '" + target.bones[d1].name + "')");
    }
  return c;
}

}  // namespace charmix
