/// @file body_parts.h
/// @brief Body parts of a character's bones ("arm.L", "head", "tail", ...) and the
/// convention that says which parts of two characters may pair: a part meets its
/// counterpart of the same family and level, the nearest level of its family when the
/// other lacks that level, and goes to void when the other lacks the family. Labels of a
/// pair (tests/data/labels/tags) and the correspondence costs' body-part term
/// (correspond/body_plan.h) both read it.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace charmix {

struct LabelGroup {
  std::vector<std::string> bones;   ///< bone names of this character
  std::vector<std::string> accept;  ///< groups of the other character a partner may lie in
  bool voidOk = false;
};

struct CorrespondenceLabels {
  std::string file;            ///< the label file, for messages
  std::string source, target;  ///< character names (the bundled folders' names)
  bool identity = false;       ///< same skeleton: the answer is the identity by bone name
  std::map<std::string, LabelGroup> sourceGroups, targetGroups;
  /// Bones without geometry (tag "helper" or "helper:PART" in a bone-tag file) -> the
  /// group they belong to ("" for none): never scored; as a partner, one that belongs to a
  /// group counts as a bone of it, one that belongs to none counts as no partner.
  std::map<std::string, std::string> sourceHelpers, targetHelpers;
};

inline constexpr const char* kBoneTagsFormat = "charmix.bone-tags/1";

/// One character's bones, each tagged with the body part it belongs to (format
/// "charmix.bone-tags/1", tests/data/labels/tags; the convention is in that folder's
/// README). Tags: "spine", "abdomen", "neck", "head", head parts ("jaw", "ear.L"),
/// "tail", "fin" (unpaired), limbs by side ("arm.L", "hand.L", "finger.L", "leg.L",
/// "foot.L", "leg.front.L", "foot.front.L", "leg.back.L", "foot.back.L", "wing.L",
/// "fin.L", an eight-legged body's "leg1.L".."leg4.L"), "prop" (a carried object) and "helper" or
/// "helper:PART" (a bone without geometry; PART the tag of the part it moves, if any).
struct BoneTags {
  std::string file;       ///< the tag file, for messages
  std::string character;  ///< the bundled folder's name
  std::map<std::string, std::string> tags;  ///< bone name -> tag
};

/// Where a tag sits in a body: its family ("fore.L", "hind.R", "head", "trunk", "tail",
/// "fin", "prop", "helper"), its level within the family (0 a limb or neck, 1 its end: a
/// hand, a foot, a head; 2 what the end carries: fingers, toes, a jaw, ears) and whether
/// it is known. Eight legs: legs 1-2 are fore limbs, 3-4 hind limbs; wings and paired fins
/// are fore limbs.
struct TagRole {
  std::string family;
  int level = 0;
  bool known = false;
};
TagRole tagRole(const std::string& tag);

/// The labels of the ordered pair (a, b) derived from their tags by the convention of
/// tests/data/labels/tags/README.md: a body part pairs with the parts of the other
/// character in the same family and level; without one, with the nearest level of the
/// family (a hand with an arm), and then it may also go to void; a family the other lacks
/// must go to void; more limbs of a family than the other has (eight legs against four) may go to
/// void; helpers are not scored; props may go to void.
CorrespondenceLabels deriveLabels(const BoneTags& a, const BoneTags& b);

}  // namespace charmix
