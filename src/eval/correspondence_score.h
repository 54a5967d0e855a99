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

#include "core/body_parts.h"
#include "io/correspondence_json.h"

namespace charmix {

inline constexpr const char* kCorrespondenceLabelsFormat = "charmix.correspondence-labels/1";

/// Reads and checks a bone-tag file: the format and that every tag is known.
/// @throws InputError naming the file and the key path.
BoneTags readBoneTags(const std::string& path);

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
