/// @file correspondence_score.h
/// @brief Correspondence accuracy against a label file (format
/// "charmix.correspondence-labels/1", tests/data/labels): bone-level accuracy and whether
/// every labelled bone of a pair is right (supplement Table 1's measure).
///
/// Label files group each character's bones semantically ("arm.L", "torso") and say
/// which groups of the other character a group's bones may pair with (`accept`). A bone
/// is right when every partner it has lies in an accepted group; when it has no partner
/// (void) it is right only if its group accepts nothing (the other side has no such
/// part) or the group sets `void_ok` (it has more bones than its counterpart, or holds
/// a detached root such as an IK foot). Bones in no group are not scored. A pair is fully
/// right when every bone is right and no part both characters have is lost whole.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "io/correspondence_json.h"

namespace charmix {

inline constexpr const char* kCorrespondenceLabelsFormat = "charmix.correspondence-labels/1";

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

/// Reads and checks a bone-tag file: the format and that every tag is known.
/// @throws InputError naming the file and the key path.
BoneTags readBoneTags(const std::string& path);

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

/// Reads and checks a label file: the format, each group's bones (a bone in one group
/// per side) and that every `accept` names a group of the other side.
/// @throws InputError naming the file and the key path.
CorrespondenceLabels readCorrespondenceLabels(const std::string& path);

struct LabelScore {
  int bonesRight = 0, bones = 0;
  /// Parts both characters have and both lost: a group whose bones are all void while
  /// every group it accepts is wholly void too ("src:arm.L <-> dst:arm.L"). Each bone of
  /// such groups may be right by `void_ok` (a limb with more bones than its counterpart
  /// may lose some), but a limb that vanishes from both sides is not a correspondence.
  std::vector<std::string> lost;
  bool fullyRight() const { return bonesRight == bones && lost.empty(); }
  /// "src:BONE -> PARTNERS" (or "-> void") for each wrong bone, source side first.
  std::vector<std::string> wrong;
};

/// Checks that every labelled bone is a bone of the correspondence (a label file for
/// another character pair, or a misspelt name, would otherwise score as void).
/// @throws InputError naming `labels.file` and the group's key path.
void checkLabelsMatch(const CorrespondenceLabels& labels, const Correspondence& c);

/// Scores the pairs of `c` (bones by name) against the labels.
LabelScore scoreCorrespondence(const CorrespondenceLabels& labels, const Correspondence& c);

}  // namespace charmix
