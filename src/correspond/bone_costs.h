/// @file bone_costs.h
/// @brief The cost heuristics of CharacterMixer's skeleton correspondence (supplement
/// §1.2–1.4) on skeletons normalised per character, and the switches that select the
/// paper's or the authors' variant of each term (DESIGN.md, "Deciding between the paper
/// and the authors' code").
#pragma once

#include <functional>
#include <vector>

#include "core/skeleton.h"

namespace charmix {

struct BodyPartAgreement;

/// A skeleton as the correspondence costs see it. Node i < bones is bone i of the input
/// skeleton; node `bones` is a virtual root whose children are the input's roots, so a
/// forest (the spider's IK roots, quadrupeds' foot roots) is matched as one tree.
/// Positions and lengths are divided by the rest height and centred at the head of the
/// body root (NormaliseSettings: the largest tree's root, stepped down past bones
/// without geometry), so units, size and placement do not decide a match.
struct CorrSkeleton {
  struct Node {
    int parent = -1;            ///< -1 for the virtual root
    std::vector<int> children;  ///< node indices
    int level = 0;              ///< hierarchy level (see NormaliseSettings)
    Vec3 head;                  ///< normalised head, world axes, origin at the root head
    Vec3 headInRootFrame;       ///< `head` in the body root's bone axes
    /// `head` turned about the world X axis so that +Y runs along the body (see
    /// NormaliseSettings::bodyAxisFromStance): a quadruped's forelegs then sit on the same
    /// side (+Y) as a biped's arms, and its hind legs on the side of a biped's legs.
    Vec3 headInSpineFrame;
    Vec3 tailInSpineFrame;  ///< the tail, likewise
    double length = 0;          ///< normalised length (length / height)
    Vec3 direction;             ///< unit head→tail in the parent's bone axes (0 if none)
    /// Unit head→tail in world axes (0 if none); a quadruped facing −Z is turned about Y
    /// to face +Z (the spine frame's choice), so two animals facing apart still agree.
    Vec3 worldDirection;
    /// Where the bone's middle lies along the bones from the body root's head to the far
    /// end of its longest path down (0 at the body root's head, 1 at that leaf's tail);
    /// 0 for bones not under the body root.
    double arc = 0;
    /// The part's box volume as a share of the sum over all parts (0 without geometry).
    double volumeShare = 0;
    /// Part vertices of the bone and every bone below it.
    int subtreeVertices = 0;
  };
  std::vector<Node> nodes;  ///< bones + 1
  /// The middle, along the spine frame's Y (the body axis), of the heads of the limbs'
  /// first bones: bones under the body root that hang from a fork, off the midline. A
  /// biped's arms lie above it and its legs below, a quadruped's forelegs in front and
  /// hind legs behind, wherever the rig puts its body root. 0 without such limbs.
  double limbCentre = 0;
  /// Extent of all heads and tails along world X, Y, Z, normalised (height units).
  Vec3 extent{1, 1, 1};
  /// Extent of all heads along the spine frame's axes (Node::headInSpineFrame), normalised.
  Vec3 spineExtent{1, 1, 1};
  int bones = 0;
  /// World units per normalised unit: the rest height positions and lengths were divided by.
  double height = 1;
  /// The body root (see NormaliseSettings::skipHelperRoots), -1 for an empty skeleton.
  int bodyRoot = -1;
  int virtualRoot() const { return bones; }
  bool isLeaf(int i) const { return nodes[i].children.empty(); }
  /// Euler-tour interval: j is in the subtree of i iff enter[i] <= enter[j] < leave[i].
  std::vector<int> enter, leave;
  bool inSubtree(int j, int i) const { return enter[i] <= enter[j] && enter[j] < leave[i]; }
  /// Whether bone i hangs from a fork (a bone with two or more children): a limb's first
  /// bone.
  bool hangsFromFork(int i) const {
    const int p = nodes[i].parent;
    return p >= 0 && p < bones && nodes[p].children.size() >= 2;
  }
};

/// Which side of the midline zone a normalised coordinate lies on: -1, 1, or 0 within
/// 0.03 rest heights of 0.
int sideOfZone(double x);

/// Which side of the midline bone `i`'s head lies on (spine frame X): -1, 1, or 0 within
/// 0.03 rest heights of it (every shared rig's midline bones lie within 0.011, its limbs
/// 0.038 or more off it).
int sideOfMidline(const CorrSkeleton& c, int i);

/// Whether bone `i` is a spoke: on the midline, under the body root and not the body root
/// itself (a neck, a tail, a spine; see CostSettings::midlineSpokeDirectionWeight).
bool isSpoke(const CorrSkeleton& c, int i);

/// Whether bone `i` is a limb's first bone: under the body root (not the root itself),
/// hanging from a fork, off the midline (an arm, a leg, a spider's leg base is not: its
/// head lies on the midline).
bool isLimbTop(const CorrSkeleton& c, int i);

/// Whether source bone `s` and target bone `d` are spokes that point apart: world
/// directions at more than 90° (a tail and a bone pointing up into the rump, or forward).
bool opposedSpokes(const CorrSkeleton& S, int s, const CorrSkeleton& D, int d);

/// How the centre (the "root head" of supplement §1.2) and level origin are chosen.
struct NormaliseSettings {
  /// Descend from the largest tree's root through bones with no part geometry (floor
  /// "master" bones of game rigs, glTF armature joints), following the largest subtree,
  /// to the first bone that is a body part. Off: the root itself. Measured: on 13/21
  /// pairs (90.8%), off 9/21 (82.4%): a floor root puts a biped's legs above the centre.
  bool skipHelperRoots = true;
  /// The descent stops at a part-less bone whose largest child holds less than this share
  /// of its subtree's part vertices: there the body branches (a part-less bone holding
  /// the hips and both legs beside them), and descending further would leave the legs
  /// outside the body tree, as satellites. A floor bone's IK feet or a glTF armature joint
  /// hold a sliver beside the body; legs beside the hips a sixth or more each. Measured in
  /// docs/correspondence.md: 0.75 leaves the first set's pairs as they were and loses
  /// fewer parts out of sample (320 against 420 without it) but keeps fewer bones right.
  double bodyShare = 0.75;
  /// Count hierarchy levels from that body root (bones above it get negative levels).
  /// Measured: on 13/21 (90.8%), off 11/21 (86.8%).
  bool levelsFromBodyRoot = true;
  /// Count only forks (bones with two or more children) among the ancestors, so a neck
  /// of three bones and a neck of one put the head at the same level. Measured: 12/21
  /// (89.4%) against 13/21 (90.8%) for the paper's plain level, so off by default.
  bool levelCountsForks = false;
  /// Divide by the largest extent of the skeleton's heads and tails instead of the rest
  /// height: the spider is 0.3 as tall as it is wide, so by height its legs are 0.7 long
  /// and voiding them dwarfs every other cost. Measured: 13/21 (91.1%) against 13/21
  /// (90.8%): the same pairs fail, so DESIGN.md's rest height stays.
  bool scaleByLargestExtent = false;
  /// The spine frame's +Y (the body axis): world +Z (forward) when the character stands
  /// on feet spread front to back — the points within 0.05 height of the floor span more
  /// than 0.35 height along Z (quadrupeds 0.56–0.96, the spider 1.15, bipeds 0–0.20) —
  /// else world +Y. Off: +Y points from the body root to the highest head, which tilts
  /// 48° for the horse but 62° for the llama (a longer neck), so two quadrupeds get
  /// different frames and their legs different octants. Measured with the spine frame
  /// and per-axis dead zones: on 13/21 (93.6%), off 12/21 (93.2%, llama->cow fails).
  bool bodyAxisFromStance = true;
};

/// Builds the normalised view of `skeleton`. `height` is the rest height in world units
/// (RigFile::height); when <= 0 the skeleton's own extent is used.
CorrSkeleton normaliseSkeleton(const Skeleton& skeleton, double height,
                               const NormaliseSettings& settings = {});

/// Sign of the branch-to-branch direction term (supplement Eq. 2).
enum class BranchSign {
  PlusCosine,         ///< the paper as printed: + cos(w_s, w_d)
  MinusCosine,        ///< the authors' code: cosine distance − 1 = − cos
  CosineDistance,     ///< 1 − cos
};

/// How the octant term of supplement Eq. 1 is counted.
enum class OctantRule {
  AxisMismatches,     ///< the authors' code: number of axes (0–3) whose signs differ
  DifferentOctant,    ///< 1 when the octants differ (the paper's intent)
  /// Like AxisMismatches, but the dead zone is a third side: a bone on the midline
  /// (a tail, a head) disagrees with one off to the left or right.
  TernaryMismatches,
  /// Ternary made continuous: each coordinate's sign ramps linearly from −1 to 1 across
  /// the dead zone, and an axis costs half the difference of the two ramps (0–1), so a
  /// fox foot at x = 0.088 and a horse hoof at x = 0.106 (either side of the 0.1 zone)
  /// no longer differ by a whole axis. Measured: 12/21 (89.7%), zone 0.2 12/21 (90.0%).
  SoftMismatches,
};

/// How the leaf-to-void factor is formed from α (supplement §1.3).
enum class VoidRule {
  Paper,              ///< α · L
  Rounded,            ///< round(α) · L
  Authors,            ///< (1 + round(α)) · L, α = 5 when both skeletons have ≥ 30 bones
};

/// Every default below was decided by measurement on the labelled set (tests/data/labels,
/// 21 pairs; tests/correspond/decisions_test.cpp prints the table, changing one setting
/// at a time from the defaults, which reach 18/21 pairs fully right, 99.0% of bones, and
/// 73/110, 97.4%, on the broad set of every ordered pair, tests/data/labels_all; without
/// the repairs, on by default, 14/21, 98.3%, and 50/110, 96.5%; the defaults before
/// the three below: 32/110, 89.4%). The cost terms' numbers were measured without repairs.
/// Three defaults were decided together, as one cost model: every paired bone pays Eq. 1
/// (branchPairsPayEqOne), the hierarchy term is charged per skipped bone (LevelRule::
/// Skips), and not pairing a bone costs its part's share of the volume
/// (voidGeometryWeight); none alone gains a pair (Eq. 1 on every pair alone loses four).
/// Numbers marked "now" are against these defaults; the others were taken with the
/// defaults of their time (before the three: 13/21, 93.9%; before the spine frame: world
/// octant axes, one 0.1 dead zone, 13/21, 90.8%).
struct CostSettings {
  // Terms of supplement Eq. 1, each weighted 1 when on (Table 1's ablation switches).
  bool length = true, position = true, level = true, octant = true;
  /// Weights of the terms when on. The paper weights all four by 1. Measured against the
  /// spine-frame defaults: level weight 0.5 13/21 (93.0%), 0.25 13/21 (92.7%).
  double lengthWeight = 1, positionWeight = 1, levelWeight = 1, octantWeight = 1;
  bool branchTerm = true;  ///< supplement Eq. 2
  /// The authors' extra leaf-to-leaf term: cosine distance of the bone directions in
  /// their parents' frames. Measured with leaf-only Eq. 1: on 13/21 pairs (90.8% bones),
  /// off 12/21 (88.0%). With every pair paying Eq. 1 it charges each bone of a chain for
  /// rest-pose differences, both ways: now on 14/21 (96.9%), off 14/21 (94.7%); on the
  /// broad set (every ordered pair, tests/data/labels_all) on 37/110 (90.4%), off 41/110
  /// (91.3%). Off, T-posed arms against arms hanging down pair instead of going to void
  /// (KayKit knight or mannequin -> Quaternius knight 42 -> 52 of 54 bones, -> robot 54 ->
  /// 66 of 66), but the fox's digitigrade legs lose the directions that align them (fox ->
  /// KayKit knight 39 -> 23 of 47, fox -> horse 49 -> 41 of 52) and fox <-> CesiumMan, the
  /// demo's pair, regroups its legs. Kept on: the set decides, and there it keeps
  /// 26 more bones; only branch pairs without it (branchEqOneTerms 15) is 14/21 (94.7%),
  /// 41/110 (90.4%) with the same trade.
  bool parentDirection = true;
  /// Measured: the paper's +cos 0/21 pairs (62.0% bones), it rewards bones whose
  /// directions to the root disagree; the authors' −cos 13/21 (90.8%); 1 − cos 10/21.
  /// −cos is negative, so every branch pair lowers the cost: see the report on chains.
  BranchSign branchSign = BranchSign::MinusCosine;
  /// Measured: ternary 13/21 (90.8%); the authors' two-sided count and the paper's
  /// "octants differ" indicator both 12/21 (87.7%): with them a midline tail costs
  /// nothing against a side leg.
  OctantRule octantRule = OctantRule::TernaryMismatches;
  /// Coordinates within this normalised distance (rest-height units) of the centre
  /// count as sign 0 on that axis. Measured: 0 gives 12/21 (87.4%), the authors' 0.05
  /// 12/21 (90.8%), 0.1 13/21 (90.8%); a tie in bones, one pair apart, so weak evidence.
  double octantDeadZone = 0.1;
  /// Scale the dead zone on each axis by the skeleton's extent along it (in the octant
  /// frame), so a short rig's limbs and a long one's are split alike. Measured: on 13/21
  /// (93.6%), off 12/21 (92.5%).
  bool deadZonePerAxis = true;
  /// When >= 0, the left-right (X) axis uses this dead zone (height units) instead: every
  /// shared rig is mirror-symmetric with its midline bones within ±0.011 of X = 0 and its
  /// limbs at ±0.038 or more, while a dead zone from 0.1 or from the X extent (a T-posed
  /// biped's arms make it 0.8 wide) swallows narrow legs (the mannequin's at ±0.078, the
  /// fox's at ±0.088), which then pair with midline bones (the horse's Hips-Torso stub).
  /// Measured: 0.03 13/21 (93.6%), 0.02 and 0.05 the same, off (-1) 13/21 (93.2%).
  double lateralDeadZone = 0.03;
  /// With the ternary rule, a left-right (X) mismatch counts this much instead of 1: a
  /// limb off to one side against a bone on the middle line. With forks flattened, the
  /// bulky midline stub beside a quadruped's legs (the horse's Hips-Torso, dear to void)
  /// otherwise takes a hind leg of the fox. Only a limb's first bone (one hanging from a
  /// fork) pays it: the bones below follow their limb's side, so a user's forced swap of
  /// the arms carries the forearms along. Measured with the other defaults (issue set |
  /// broad set; "lost": parts both characters lose, summed over the set): 3 14/21 (97.7%)
  /// lost 6 | 50/110 (93.9%) lost 35; 4 the same; 2 14/21 (97.3%) | 50/110 (93.4%); 1
  /// 13/21 (96.4%) | 48/110 (92.5%) lost 36.
  double lateralWeight = 3;
  /// Axes of the octant term: the paper's root-bone axes, world axes, or the spine frame
  /// (CorrSkeleton::Node::headInSpineFrame). The shared rigs' root bones point wherever
  /// the mean of their children lies (down for the knight, back for the robot), so
  /// their axes carry no meaning. In world axes a biped's legs (below its hips) and a
  /// quadruped's hind legs (behind its body root) share no octant, and nor do arms and
  /// forelegs; the spine frame turns the quadruped so both do (supplement §1.2: "the arm
  /// and front leg bones are in the same octant"). Measured: spine 13/21 (93.6%), world
  /// 12/21 (88.2%), root bone 12/21 (90.3%); before the stance body axis, per-axis and
  /// lateral dead zones: world 13/21 (90.8%), spine 12/21 (91.0%). Against those earlier
  /// defaults, fox->horse goes from 31 to 46 of 52 bones right, mannequin->horse from 38
  /// to 49 of 51.
  enum class OctantFrame { RootBone, World, Spine } octantFrame = OctantFrame::Spine;
  /// Measured: α·L 12/21 (90.6%), round(α)·L 12/21 (90.5%) — rounding alone changes
  /// nothing measurable — and the authors' (1 + round α)·L with α = 5 for two large
  /// skeletons 13/21 (90.8%). With the paper's α, two 28-bone rigs get α = 0.1 and
  /// voiding a bone is nearly free. Also measured against the spine-frame defaults, to
  /// make voiding a spider leg (factor 7, α·L about 17) less decisive, none kept: the
  /// factor capped at 2, 3 or 4 12/21 (92.1%, 92.6%, 92.6%), at 5 unchanged; at least 2
  /// or 3 (fox->llama gets 1) unchanged; each bone's void length capped at k times the
  /// other skeleton's longest bone, k = 0.5, 1, 1.5, 2: 11, 13, 13, 13 of 21 (89.1% to
  /// 93.0%), or at k times its mean bone, k = 1 to 4: 11, 13, 13, 13 (90.1% to 92.5%);
  /// bones without part geometry (the spider's leg bases, jaw bases, Body.001) voided at
  /// 0, 0.25 or 0.5 of their length 13/21 (93.4%, 93.5%, 93.5%). No spider pair becomes
  /// right.
  VoidRule voidRule = VoidRule::Authors;
  double c1 = -0.05, c2 = 0.15, c3 = 1.5;  ///< supplement §1.3 regression
  /// Lets a leaf pair 1-to-1 with a branch, whose children then go to void; Xu et al.'s
  /// recursion has no such case (a leaf only ever meets a branch's children).
  /// Measured: on 13/21 (90.8%), off 9/21 (85.7%).
  bool leafBranchPair = true;
  /// Lets a child set include the children of a fork below a child (the bones skipped go
  /// to void at flattenSkipFactor of their void cost); see HierarchyMatcher::assignChildren.
  /// It is what lets a biped's arms meet a quadruped's forelegs where the quadruped hangs
  /// them beside its spine (the Quaternius animals' Body holds forelegs, hind legs, neck
  /// base, tail base and the Hips-Torso stub as siblings): without it, the arms and the
  /// forelegs both go to void. Measured with the other defaults: on 14/21 (97.7%) lost 6 |
  /// 50/110 (93.9%) lost 35; off 13/21 (96.4%) lost 14 | 46/110 (92.0%) lost 63. Only
  /// through chains (a child with one child), or not at the skeletons' roots: no better.
  /// First measured alone, with leaf-only Eq. 1: on 13/21 (88.5%), off 13/21 (90.8%).
  bool flattenForks = true;
  /// A branch bone skipped by the recursion (it goes to void while its children are
  /// matched) costs α·L of its own, like a leaf; in Xu et al. skipping is free, which
  /// lets a chain drop its top bone to save a level difference. Measured: on 13/21
  /// (90.8%), off 9/21 (87.2%). Against the spine-frame defaults, skipping a bone with
  /// one child (a chain bone, which Algorithm 1 later joins to a pair) at half or none of
  /// that charge: 13/21 (93.5%), 12/21 (90.2%); with LevelRule::Skips 13/21 (93.2%),
  /// 13/21 (91.8%), and also free of the skip's level charge 12/21 (91.3%), 8/21 (88.0%).
  /// Voiding a subtree at the sum over its leaves only (Xu et al.; its branch bones
  /// free): 11/21 (91.7%).
  bool chargeSkippedBranches = true;
  /// Post-processing: void runs between two pairs join the parent's pair (see
  /// groupVoidChains).
  bool absorbInteriorRuns = true;
  /// Post-processing: a void run down to a fork joins its parent's pair
  /// (ChainGroupingOptions::absorbForkRuns): the spine a flattened fork skipped (the
  /// Quaternius knight's Hips, Abdomen, Torso against the llama's Body) would otherwise
  /// vanish from the in-between. Measured: on 14/21 (97.7%) lost 6 | 50/110 (93.9%) lost
  /// 35; off 14/21 (97.5%) | 50/110 (94.4%) lost 41.
  bool absorbForkRuns = true;
  /// Post-processing: a void run on the midline that hangs from the body root above a
  /// plain chain down to a leaf stays void rather than joining the pair below
  /// (ChainGroupingOptions::bodySpokesStayVoid): the cow's Shoulders, thinner than its
  /// Neck, is a spoke of the hub body (the labels keep it with the torso), not the top of
  /// the neck. A run above a fork (the Quaternius knight's Hips above Abdomen, Torso and
  /// the arms) is spine and still joins the pair below. Measured (issue set | broad set,
  /// with both repairs): on 18/21 (99.0%) | 75/110 (97.5%) lost 0 | 0, off 18/21 |
  /// 73/110 (97.4%): CesiumMan <-> cow become right, no pair wrong; for every midline
  /// run under a fork (not only from the body root above a chain) 18/21 | 71/110: the
  /// fox against the Quaternius knight and the robot lose the knight's Hips.
  bool bodySpokesStayVoid = true;
  /// Post-processing: the same spoke paired one-to-one, with more part volume than the
  /// whole plain chain below it (the horse's Shoulders, 0.146 of its part volume, above
  /// Neck and Head, 0.114), leaves its pair to the void run below it, which would join it
  /// (ChainGroupingOptions::bulkySpokesLeavePairs): CesiumMan's and the Quaternius
  /// knight's first neck bone took `Shoulders, Neck`, now `Neck`, the Shoulders void as the
  /// labels keep them. Measured (issue set | broad set, with the repairs): on 19/21
  /// (99.2%) | 91/110 (98.1%) lost 0 | 0, off 19/21 | 87/110 (98.0%); it changes those
  /// four pairs only. Against the run alone (not the chain down to the leaf) it also took
  /// the fox's first tail bone out of its pair with the cow's Hips.
  bool bulkySpokesLeavePairs = true;
  /// Post-processing: the void midline run under a fork that stays void for being
  /// bulkier than the bone below (the horse's Shoulders above its thin Neck) does so
  /// only above a plain chain; a run above a fork is spine and joins the pair below
  /// (ChainGroupingOptions::spineRunsJoinBelow): CesiumMan's torso_joint_2, bulkier than
  /// torso_joint_3 which holds its neck and arms, was left void against the llama.
  /// Measured (issue set | broad set, with both repairs): on 18/21 (99.0%) | 79/110
  /// (97.6%), off 18/21 | 77/110 (97.6%): CesiumMan <-> llama become right, none wrong,
  /// every issue-set bone as before. Since limb tops pair with no satellite
  /// (limbTopsNotSatellites) CesiumMan's spine joins the llama's Body without it, and no
  /// pair of either set depends on it (19/21 | 91/110 off too).
  bool spineRunsJoinBelow = true;
  /// Post-processing: a void run from a root down to a paired bone joins that pair (the
  /// fox's zero-length _rootJoint above b_Root_00); see groupVoidChains. Measured: on
  /// 14/21 (97.7%) | 50/110 (93.9%), off 14/21 (97.5%) | 46/110 (93.8%); when first
  /// turned on (before lost parts were scored): 14/21 (97.1%, 1145/1179 bones) against
  /// 96.9%, broad set 37/110 (90.6%) against 90.4%. The one-to-many pair it makes at the
  /// top of the skeleton (fox
  /// _rootJoint, b_Root_00, b_Hip_01 -> CesiumMan's torso_joint_1) is posed right since
  /// unify gives part-less helpers a sliver of the single bone and the pose carries a
  /// later chain bone's translation (the fox's root motion is in b_Hip_01) into it.
  bool absorbRootRuns = true;
  /// Post-processing: Algorithm 1 may leave a void chain void, pairing chains only where
  /// that costs less than voiding both (ChainGroupingOptions::chainVoidCost). Now: 11/21
  /// (94.2%): the chains the recursion voided were voided against these same costs, so
  /// almost nothing is grouped; Algorithm 1's plain assignment is what pairs them.
  bool chainsMayStayVoid = false;

  /// Two branches may pair while all their children go to void (Xu et al. forbid it:
  /// their children's assignment must hold a real pair). Measured: on 12/21 (83.8%),
  /// off 13/21 (90.8%). Subtrees a user forced wholly to void are exempt either way.
  bool pairWithAllChildrenVoid = false;
  /// How the hierarchy term of Eq. 1 is charged. Absolute: |j_s − j_d| on every leaf
  /// pair (the paper). Skips: levelWeight once for every bone the recursion skips (sends
  /// to void while its children are matched), and no per-leaf term, so one extra bone
  /// near the root (the knight's Body above its Hips) costs once, not once per leaf below
  /// it. Measured with the paper's leaf-only Eq. 1: 13/21 (90.8%) either way, the same
  /// pairs failing. Now: Absolute 9/21 (93.7%): with every pair paying Eq. 1 an absolute
  /// level difference is charged at every bone of a chain below the extra bone.
  enum class LevelRule { Absolute, Skips } levelRule = LevelRule::Skips;
  /// A branch paired with a branch also pays Eq. 1 for the two bones themselves; in Xu
  /// et al. only leaves pay Eq. 1, so a chain's inner bones may lie anywhere (the fox's
  /// tail pairs with the horse's hind leg, both three bones deep). Measured alone, before
  /// the part-volume void term: 9/21 (81.3%), with LevelRule::Skips 10/21 (84.1%):
  /// pairing then cost more than voiding (α·L ≈ 0.2 a bone against integer level and
  /// octant terms), so whole limbs went to void; at weight 0.1, 0.25, 0.5: 12/21
  /// (92.6%), 12/21 (93.3%), 9/21 (88.8%). Now: off 13/21 (93.2%); weight 0.5 11/21
  /// (93.8%), 2 10/21 (92.0%) (branchEqOneWeight).
  bool branchPairsPayEqOne = true;
  /// Weight of Eq. 1 on branch pairs (branchPairsPayEqOne).
  double branchEqOneWeight = 1;
  /// Which terms of Eq. 1 branch pairs pay (bits: 1 length, 2 position, 4 level, 8 octant,
  /// 16 parent direction).
  unsigned branchEqOneTerms = ~0u;
  /// Weight of the parent-direction term within Eq. 1 on branch pairs. Now: 0.25 14/21
  /// (94.7%), 41/110 (90.7%); 0.5 14/21 (95.2%), 37/110 (90.8%); 0.75 14/21 (96.6%),
  /// 37/110 (90.5%). With forks flattened and the other defaults: 1 14/21 (97.7%) |
  /// 50/110 (93.9%) lost 35; 0.75 14/21 | 48/110 (94.1%); 0.5 14/21 | 46/110 (94.4%) lost
  /// 36, and below 0.75 the demo's fox legs regroup against CesiumMan's (thigh and shin
  /// against the thigh, the metatarsus against shin and foot, not bone for bone).
  double branchDirectionWeight = 1;
  /// The parent-direction term skips bones that hang from a fork (a limb's first bone,
  /// where rest poses differ most: T-posed against hanging arms), keeping it inside
  /// chains (the fox's digitigrade hocks). Measured with forks flattened: on 14/21
  /// (97.7%) | 50/110 (93.9%) lost 35, off 13/21 (96.9%) | 34/110 (90.6%) lost 63; the
  /// whole term off 13/21 (97.1%) | 44/110 (94.7%) lost 28, and it regroups the demo's
  /// fox legs. Before forks were flattened: 14/21 (94.5%), 43/110 (89.4%).
  bool directionSkipsLimbRoots = true;
  /// A limb's first bone on the midline (a spoke: a neck, a tail, a Quaternius Back or
  /// Hips-Torso stub) pays this times 1 − cos of the two bones' world directions when
  /// it pairs with another, except at the body roots (a biped's pelvis bone points up, the
  /// Quaternius knight's Body down). The parent-direction term skips limb roots, and in
  /// world axes a tail (back and down) and a Quaternius Back (up, into the rump) point
  /// apart (cos −0.55 for the fox's tail), where the fox's tail and the horse's Tail1 agree
  /// (0.71). World axes, not the spine frame: that turns a quadruped's body axis onto a
  /// biped's up, and a biped's neck then pairs with the Quaternius Hips-Torso (forward)
  /// rather than the neck base (up and forward): 16/21 with repairs, the Quaternius
  /// knight -> llama lost. Measured (issue set | broad set; with both repairs, then
  /// without): 1.75 18/21 (99.0%) | 66/110 (94.7%) lost 0 | 0, and 14/21 (98.3%) lost 4 |
  /// 50/110 (94.1%) lost 31; 0 16/21 (98.0%) | 62/110 (94.0%), and 14/21 (97.7%) lost 6 |
  /// 50/110 (93.9%) lost 35; 1 16/21 | 62/110; 1.25 17/21 | 64/110; 1.5 and 2 18/21 |
  /// 66/110 (99.0%, 98.0% of bones); 2.5 16/21 | 64/110; 3 15/21 | 58/110. A narrow
  /// plateau: 1.75 is its middle.
  double midlineSpokeDirectionWeight = 1.75;
  /// In the octant term, a limb's first bone against another, both off the midline,
  /// lies along the body axis (spine frame Y) from its skeleton's limb centre
  /// (CorrSkeleton::limbCentre) rather than from the body root's head. A biped's pelvis
  /// joint sits level with its hip joints (the KayKit hips' head lies 0.05 below the
  /// thighs'), so from the root the legs are on neither side while a quadruped's hind
  /// legs lie behind it; from the limb centre the legs lie below the arms as hind legs
  /// lie behind forelegs. Measured (issue set | broad set, with both repairs): on 18/21
  /// (99.0%) | 73/110 (97.4%) lost 0 | 0, off 18/21 (99.0%) | 69/110 (95.1%): the KayKit
  /// knight and mannequin <-> llama (their legs took the forelegs) and the Quaternius
  /// knight <-> cow become right, CesiumMan <-> llama wrong (its legs take the llama's
  /// hind IK feet and the spine bone above them goes void). For every limb-top pair, the
  /// neck and tail included: 15/21 | 63/110 (the fox's neck takes the horse's Shoulders);
  /// every bone's head from the limb centre: 14/21 | 55/110. Without repairs 14/21 |
  /// 50/110 either way, 96.5% of broad-set bones against 94.4% but 45 parts lost on both
  /// sides against 31 (the legs now meet the hind legs, and more arms and forelegs are
  /// left void for the repairs to pair).
  bool limbTopsFromLimbCentre = true;
  /// Two midline spokes that point apart (world directions, cosine < 0) do not pair
  /// through Algorithm 1's chain assignment, which otherwise pairs every void chain under
  /// a pair with one of the other side (the fox's tail with the llama's tail-less Back, a
  /// rump bone pointing up), nor are they reported as a lost limb pair (the fox's tail
  /// and the llama's Hips-Torso, pointing forward). Such a chain stays void. Measured
  /// with both repairs: on 18/21 | 66/110, off 17/21 (98.6%) | 64/110 (94.5%) (the fox's
  /// tail takes the llama's Back); without repairs the same pairs are right either way
  /// (98.3% | 94.1% of bones on, 98.0% | 94.0% off).
  bool opposedSpokesStayApart = true;
  /// Not pairing a bone (voiding it, or skipping it while its children are matched) also
  /// costs this times its part's share of all parts' box volume (Node::volumeShare): a
  /// head or a torso is dear to lose, a helper bone without geometry free. Without it,
  /// Eq. 1 on every pair makes voiding whole limbs cheaper than pairing them. Now: 0 9/21
  /// (89.6%), 6 11/21 (94.2%), 8 13/21 (96.4%), 10 14/21 (96.5%), 12 14/21 (96.9%), 14
  /// 13/21 (96.4%), 16 13/21 (95.8%), 20 13/21 (95.3%), 24 11/21 (94.1%). Found by a random
  /// search over 2500 combinations of these settings (Experiment.DISABLED_Settings): its
  /// leave-one-pair-out estimate (the best combination on 20 pairs, scored on the 21st)
  /// is also 14/21 and 96.9% of bones, the same as on the whole set. With forks flattened
  /// (and the lateral weight, limb-root direction rule, skipGeometryFactor): 11 and 12
  /// 14/21 (97.7%) | 50/110 (93.9%) lost 35; 14 12/21 | 42/110 lost 57; 10 12/21 | 46/110,
  /// and the procedural one-bone neck then pairs the head with the second neck bone (the
  /// longer neck's head voided) and the biped's legs no longer reach the hind legs.
  double voidGeometryWeight = 11;
  /// Skipped bones pay the part-volume term too: a skipped bone ends up in a neighbour's
  /// one-to-many pair, its part stretched over the other side's single bone. Now: off
  /// 10/21 (93.4%: CesiumMan's chest is skipped so that its neck meets the fox's, and
  /// the fox's arm chain takes CesiumMan's chest while both arms go to void).
  bool skipPaysGeometry = true;
  /// The share of the part-volume term a skipped chain bone (one child) pays, with
  /// skipPaysGeometry: its part is kept in a one-to-many pair, not lost as a void's is,
  /// so skipping a bulky neck base (the horse's Shoulders, to pair neck with neck) costs
  /// less than voiding it; a skipped fork may go to void and pays it all. Measured: 0.8
  /// 14/21 (97.7%) | 50/110 (93.9%) lost 35; 0.75 14/21 | 50/110 (93.8%) lost 33; 0.9 the
  /// same as 0.8; 1 14/21 | 46/110 (92.4%) lost 51; 0.7 12/21 | 46/110; 0 (skipPaysGeometry
  /// off) 12/21 | 44/110.
  double skipGeometryFactor = 0.8;
  /// Repair: limbs both characters lose where they could pair (lostLimbs: a biped's arms
  /// and a Quaternius animal's forelegs, which hang from its Body beside the neck base)
  /// are forced into those pairs and the rest re-solved, as the user's edits would be,
  /// unless that moves a limb it did not name. Measured with repairLostTips and the
  /// spoke rules (issue set | broad set): both on 18/21 (99.0%) lost 0 | 66/110 (94.7%)
  /// lost 0, against 14/21 (98.3%) lost 4 | 50/110 (94.1%) lost 31 off; limbs only 15/21
  /// (98.3%) lost 0 | 52/110 (94.2%) lost 0 (the neck then takes the Quaternius Shoulders
  /// and their head goes void, which the tip repair undoes). On by default since the
  /// spoke rules and the bridging void bones of buildUnifiedSkeleton: a lost limb is
  /// gone from every in-between (fox -> llama without forelegs halfway), where the
  /// repaired blends come apart a little more: over 11 steps of t on the 13 pairs of
  /// scripts/pieces-report 279 solid pieces of a voxel with repairs against 263 without
  /// (296 against 260 before those rules; 143 would be one each), most of the difference
  /// in fox -> llama (hind feet, the void tail) and KayKit's toy character -> llama (its
  /// big head sheds bits at t = 0.1-0.2); since satellites pair by geometry and limb
  /// tops meet from the limb centre, 244 against 243. The rig is better too: posing the
  /// in-between's arms moves the horse's forelegs. `charmix-correspond --no-repair` turns
  /// both off.
  bool repairLostLimbs = true;
  /// Repair: a tip left void beside a leaf (lostTips: a one-bone head paired with the
  /// base of a longer neck, the head beyond it void) is forced onto the leaf. Alone:
  /// 15/21 (98.8%) lost 6 | 56/110 (94.4%) lost 35.
  bool repairLostTips = true;
  /// Repair: a head left on a part-less bone below its own head's partner
  /// (shiftedHeadChains: the spider's JawBase on the horse's Head, its Head on the Neck
  /// and its NeckBase on the Shoulders) has its chain moved one bone down, head onto
  /// head. Measured (issue set | broad set, with the other repairs): on 19/21 (99.2%) lost
  /// 0 | 81/110 (97.8%) lost 0, off 18/21 (99.0%) | 79/110 (97.6%). Of the 110 pairs it
  /// fires on spider <-> horse only, and both become fully right.
  bool repairHeadChains = true;
  /// Repair, in a round of its own once the others have nothing left to do: the two
  /// heads (headTip) are forced together when one is void and the other is paired with
  /// another bone (lostHeads: a KayKit biped's big one-bone head took the cow's `Back`,
  /// which points up like a neck, leaving the cow's Shoulders, Neck and Head void; two
  /// skipped bones cost more than the mismatch). Measured (issue set | broad set): on
  /// 19/21 (99.2%) | 87/110 (98.0%) lost 0 | 0, off 19/21 | 81/110 (97.8%). Of the 110
  /// pairs it fires on the six KayKit bipeds <-> cow only, all then fully right. Run in
  /// the same round as the other repairs it fired on 20 more pairs, where the re-solve
  /// moved a limb, so the whole round was refused (the same pairs in the end).
  bool repairLostHeads = true;
  /// Turns every repair off (charmix-correspond --no-repair).
  void repairsOff() {
    repairLostLimbs = repairLostTips = repairHeadChains = repairLostHeads = false;
  }
  /// With repairLostLimbs: a forced limb pair (a, b) needs a's parent paired at or above
  /// b's parent. A bone that was paired with a's parent and hangs from b's parent, beside
  /// the limb (the horse's Shoulders, paired with the fox's Spine02 above its arms, which
  /// are now forced onto forelegs hanging from Body), loses its partner's role: it is kept
  /// void in the re-solve instead of moving down onto the fox's neck (and the same the
  /// other way round). The labels keep the Quaternius Shoulders with the torso. Measured
  /// with both repairs and the other defaults: on 18/21 | 66/110, off 16/21 (98.6%) |
  /// 62/110 (94.4%); since bulky spokes leave their pairs, off 18/21 (99.0%) | 89/110
  /// (98.0%) against 19/21 | 91/110 (fox -> llama fails); voiding every such partner, not only the
  /// limb's siblings (at spoke direction weight 2), 18/21 | 64/110: CesiumMan <-> llama then void
  /// the llama's Neck, paired with the chest above the arms.
  bool repairVoidsDisplacedPartners = true;
  /// A round of tip repairs whose re-solve moves a limb it does not name (a one-to-one
  /// pair of two limbs' first bones gone) is tried once more with those pairs held as
  /// they were, instead of being refused: forcing the robot's head onto the llama's Head
  /// (left void beside its Neck) otherwise drops the robot's left arm from the llama's
  /// foreleg and the head repair is abandoned. Measured (issue set | broad set): on
  /// 18/21 (99.0%) | 77/110 (97.6%), off 18/21 | 75/110 (97.5%): llama <-> robot become
  /// right, none wrong. Limb repairs held the same way: 18/21 | 77/110 too, but the
  /// procedural biped's arms, forced onto the quadruped's forelegs, then void both
  /// characters' necks and heads (the quadruped's neck, paired with the chest above the
  /// arms, is a displaced partner), so limb repairs are still refused.
  bool repairsPinOtherLimbs = true;
  /// Satellites (subtrees neither under the body root nor above it: IK feet and pole
  /// targets beside the body under a floor bone, the spider's detached leg IK roots)
  /// pair only with satellites of the other skeleton whose limb corresponds: each is
  /// attached to the nearest bone under its body root, and a second pass forbids pairs
  /// whose attachments do not lie on one path with each other's first-pass partners
  /// (see correspondSkeletons). Without it the Quaternius knight's left pole target and
  /// right foot pair with the llama's front feet (nearest in world space). Measured: on
  /// 13/21 (93.9%), off 13/21 (93.6%); now off 13/21 (96.6%).
  bool detachedRootsFollowLimbs = true;
  /// Satellites pair only when both or neither hold part geometry: a pole target or a
  /// bare IK control (the robot's PoleTarget.L, in front of its knee but nearest its
  /// hand) does not take a hoof (the horse's FrontFoot.L), whose part would then shrink
  /// to nothing beside the leg it belongs to; either may still go to void. The robot's
  /// pole targets otherwise pair with the Quaternius animals' front feet, their rest
  /// attachment being the forward-hanging hand. Measured (issue set | broad set, both
  /// repairs): on 18/21 (99.0%) | 69/110 (95.1%) lost 0 | 0, off 18/21 (99.0%) | 66/110
  /// (94.7%): robot -> horse, horse -> robot and robot -> cow become right, none wrong;
  /// without repairs 14/21 | 50/110 either way, bones 94.4% on, 94.1% off.
  bool satellitesPairByGeometry = true;
  /// A limb's first bone (under the body root, hanging from a fork, off the midline)
  /// pairs with no satellite of the other skeleton (in the second pass): CesiumMan's
  /// thighs took the horse's and the llama's hind IK feet, the rest of both characters'
  /// legs void, so the in-betweens' legs shrank away. Now the legs pair with the hind
  /// legs and the IK feet go void. The labels accept both (a leg's surplus bones may go
  /// void): 19/21 | 91/110 either way, and only CesiumMan <-> horse and <-> llama change;
  /// scripts/pieces-report on those four pairs counts 69 solid pieces over 44 in-betweens
  /// against 100.
  bool limbTopsNotSatellites = true;
  /// Alternatives measured and not kept; each is off (1 or 0) by default, except
  /// flattenSkipFactor (kept at 0.6 with flattenForks). The first numbers are against the
  /// defaults before the three above (13/21, 93.9%).
  /// The bones a flattened fork skips (flattenForks) charged at this share of α·L, so a
  /// spine joining its parent's pair costs nothing: with flattenForks, 0: 13/21
  /// (92.6%), and with LevelRule::Skips too 13/21 (92.2%). It lets the Quaternius
  /// knight's neck and arms reach the llama's neck and forelegs (all under Body), but
  /// the spider pairs then give the biped's neck the abdomen. With forks flattened by
  /// default: 0.6 14/21 (97.7%) | 50/110 (93.9%) lost 35; 0.75 14/21 | 50/110 (93.7%); 1
  /// 14/21 | 50/110 (93.7%) lost 39; 0.5 14/21 | 50/110 (94.2%), but the procedural
  /// biped's hips then go void and its legs with them (its arms take the forelegs); 0.25
  /// 13/21 (97.1%) | 48/110.
  double flattenSkipFactor = 0.6;
  /// A continuous, bone-count-free stand-in for the level term: Node::arc, the bone's
  /// place along its longest root-to-leaf path. Leaf pairs pay arcWeight·|Δarc|: 0.5
  /// 12/21 (93.5%; quaternius_llama -> cow fails: the llama's tail-less Back is a leaf at
  /// arc 0.5, the cow's a tail's first bone). Branch pairs pay arcBranchWeight·|Δarc|:
  /// 0.5 13/21 (93.9%), 1 13/21 (93.8%). Now: either at 0.5 14/21 (96.9%), no change;
  /// with forks flattened, leaves 0.5 14/21 (97.7%), no change (branch pairs: below).
  double arcWeight = 0;
  // Also measured and removed (before forks were flattened, lost parts not yet scored):
  // a part-size term in Eq. 1, w * |share_a^p - share_b^p| of the parts' volume shares,
  // p = 1/3: w 0.5 11/21, 1 13/21, 2 10/21; p = 1/2: 0.5 13/21, 1 11/21; p = 1 and w up
  // to 4: 14/21 (97.1%), no change. It did not stop the fox's tail base taking the
  // horse's Back.
  // Measured and removed with forks flattened (issue set | broad set; "lost": parts both
  // characters lose; each against the defaults of its time, 14/21 (97.7%) | 50/110):
  // - Skipping a chain bone (one child, which Algorithm 1 later joins to a pair) at a
  //   share of α·L: first 0.5 13/21 (93.8%), 0 11/21 (90.6%: cesium_man <-> fox then skip
  //   chain bones for free to line up leaves); last 0.5 11/21 (95.9%), 0 8/21 (94.8%).
  // - Void lengths as shares of each skeleton's total bone length, times the smaller
  //   total (the spider's legs, 2.4 heights each, would no longer dwarf every other
  //   cost): first 11/21 (90.4%): voiding becomes cheap for the spider and whole biped
  //   limbs go; last 11/21 (96.6%).
  // - Every void and skip cost times 2: 11/21 (95.8%) | 40/110.
  // - The arc term on branch pairs at 0.5: first 13/21 (93.9%), last 12/21 (97.5%).
  // - Heads compared in the spine frame for the position term too: 12/21 (97.0%) |
  //   44/110.
  // - A void run from a leaf-to-branch pair down to a leaf joining the pair: first 11/21
  //   (92.8%: the horse's tail joins the llama's tail-less Back), last 12/21 (96.6%) |
  //   46/110.
  // - The part-volume term from vertex shares instead of box volumes (vertex counts follow
  //   mesh density, not size: the Quaternius horse's Hips has 32 vertices over a box about
  //   as big as its Shoulders' with 92): first 0.25 14/21 (96.9%), 1 11/21 (96.1%;
  //   CesiumMan <-> fox lose the fox's hands, few vertices each); last 1 12/21 (97.5%).
  // - Voiding a subtree with geometry that hangs from a fork costing 1.5 more (nested): it
  //   nearly ends lost parts, 12/21 (96.9%) lost 2 | 40/110 (94.9%) lost 8, and at 2 lost
  //   0 | 0 with 12/21 | 40/110, but the fox's hands against CesiumMan's then go void and
  //   where a biped's arms meet the Quaternius forelegs its neck takes their Shoulders,
  //   leaving their head void. repairLostLimbs keeps those limbs without that trade.
  // Measured and removed with both repairs and the spoke rules (issue set | broad set,
  // against 18/21 (99.0%) | 66/110 (94.7%)), each aimed at spider -> horse, where the
  // spider's part-less NeckBase takes the horse's Shoulders (labelled torso): the labelled
  // answer costs 1.84 more (130.55 against 128.71), and no change below made it cheaper.
  // The repair repairHeadChains now gets it right after the search instead.
  // - A bone with a part paired with one without pays w times the part's volume share,
  //   as if voided: w 2 18/21 (98.0%), 4 and 8 17/21, 12 to 25 16/21; at 16 the spider's
  //   leg bases take Shoulders, Neck and Head instead. Only between midline spokes (the
  //   spider's NeckBase against Shoulders, JawBase against Head): w 5 and 8 18/21
  //   (98.0%), 11 and 14 17/21. Four of the spider's eight legs have no counterpart and
  //   voiding one costs about 9 (α·L with α = 5, legs 1.9 heights long), so once the
  //   head chain pays more for the neck, a surplus leg takes it.
  // - Subtree volume shares compared, w * |a - b|: 1 15/21, 2 14/21, 4 to 16 13/21; their
  //   square roots: 1 15/21, 4 14/21, 16 12/21.
  // - Eq. 2 in the spine frame: everywhere 14/21 | 53/110; only in Algorithm 1's chain
  //   costs 17/21 | 62/110 (CesiumMan -> cow gets its legs onto the hind legs, KayKit <->
  //   horse lose theirs: a biped's leg heads lie above its hips' head).
  // - The void factor capped: at 2 17/21 | 62/110 with 22 | 85 parts lost; 3 16/21 |
  //   62/110; 4 and 4.5 17/21 | 64/110.
  // - A limb's first bone placed along the body axis from the middle of all limb tops (a
  //   biped's arms above, legs below; forelegs and hind legs either side) in the octant
  //   term: 15/21 | 63/110, 96.7% of broad-set bones (KayKit <-> llama and CesiumMan <->
  //   cow get their legs right, the fox and the KayKit bipeds against the horse give
  //   their necks Shoulders); every head from that middle: 14/21 | 55/110.
  // - A random local search over 15 settings (the weights of Eq. 1's terms, the void,
  //   skip, lateral, direction and spoke weights, the flattened-fork skip, the arc term,
  //   the part-pair term, a void-factor cap and Eq. 2's frame; one to four changed at a
  //   time, 2134 settings): none above 18/21, and none of those at 18/21 above 66/110.
  // Measured and removed against the later defaults (18/21 | 77/110, 97.6%):
  // - Opposed midline spokes (cos < 0) charged w more in the recursion too: w 1 16/21 |
  //   75/110, 2 16/21 | 71/110, 4 or more 16/21 | 66/110 (CesiumMan <-> fox lose pairs).
  // - Tip repairs only in a round without limb repairs: 18/21 | 73/110 (the KayKit
  //   bipeds <-> llama lose their heads); a tip repair refused where the leaf and the
  //   void chain point apart (the fox's tail tip onto the cow's Torso): no change, the
  //   recursion itself gives the fox's tail the cow's Hips-Torso spoke.
  // - A body root never paired with a bone above the other's body root (CesiumMan's
  //   pelvis took the llama's floor bone, its spine bone above then left void): 18/21
  //   (98.3%) | 77 -> 79/110 (97.2%), but spider -> horse falls from 83 to 75 of 85
  //   bones (without the horse's floor bone and hooves to host them, surplus spider legs
  //   take the neck chain).
  // - Every subset of flattened forks tried up to 10 options (4 now): no change.
  // Measured and removed against 18/21 (99.0%), before repairHeadChains, on the issue set:
  // - Two spokes whose tails lie one on the midline and one off it (the spider's leg
  //   bases run sideways from the body's centre) charged 3 more: 18/21 (98.1%).
  // - A bone whose head and tail lie on one side against one wholly on the midline
  //   charged 3 or 10 more: 18/21 (99.0%), no change; with the part-pair term above at 16
  //   18/21 (98.6%): the spider's surplus leg no longer takes the horse's neck chain, but
  //   its head goes to the horse's Hips-Torso spoke and its part-less Body.001 to void.
  /// Weight of the body-part term (correspond/body_plan.h): each pair whose inferred
  /// body parts the convention keeps apart (a foreleg and a head, a hand and a shin)
  /// pays it, and so does each bone with geometry that goes to void while the other
  /// character has its counterpart. 0 turns the term off.
  double bodyPartWeight = 10;
  /// With the body-part term: a satellite (an IK foot beside the body) carrying a part
  /// the other character has, left void, pairs with the void chain of that part below
  /// the bone its limb meets, across the hierarchy (skeleton_correspondence.cpp).
  bool satellitesMeetTheirParts = true;
  NormaliseSettings normalise;
};

/// Costs given from outside in place of Eq. 1, the void and skip costs and Eq. 2 (tests:
/// an oracle built from the labels, to tell a cost model's failures from the search's).
struct CostOverride {
  std::function<double(int s, int d)> pair;               ///< any 1-to-1 pair of bones
  std::function<double(int node, bool fromSource)> lose;  ///< a bone voided or skipped
};

/// Cost terms between two normalised skeletons.
class BoneCosts {
 public:
  /// `parts`, when given, must outlive the costs (CostSettings::bodyPartWeight).
  BoneCosts(const CorrSkeleton& source, const CorrSkeleton& target, const CostSettings& s,
            CostOverride override = {}, const BodyPartAgreement* parts = nullptr);

  /// Supplement Eq. 1 (+ the optional parent-direction term) for nodes s, d.
  double leafToLeaf(int s, int d) const;
  /// Eq. 1 as a branch pair pays it (CostSettings::branchEqOneTerms).
  double branchToBranch(int s, int d) const;
  static constexpr unsigned kLengthTerm = 1, kPositionTerm = 2, kLevelTerm = 4, kOctantTerm = 8,
                            kDirectionTerm = 16;
  /// α(S,D) · L for a source (fromSource) or target leaf, per `voidRule`.
  double leafToVoid(int node, bool fromSource) const;
  /// What skipping `node` costs besides the skip penalty: α·L, plus the part-volume term
  /// when CostSettings::skipPaysGeometry (a chain bone skipGeometryFactor of it).
  double skipToVoid(int node, bool fromSource) const;
  /// Supplement Eq. 2 with the chosen sign; 0 when either bone sits at its root head.
  double branchTerm(int s, int d) const;
  /// The factor multiplying a leaf's normalised length when it goes to void.
  double voidFactor() const { return voidFactor_; }
  /// What skipping one bone adds to a subtree cost (CostSettings::LevelRule::Skips).
  double skipPenalty() const {
    return s_.level && s_.levelRule == CostSettings::LevelRule::Skips ? s_.levelWeight : 0;
  }
  const CostSettings& settings() const { return s_; }

 private:
  /// `lateral`: what a left-right mismatch counts (CostSettings::lateralWeight, or 1).
  double octantTerm(Vec3 a, Vec3 b, double lateral = 1) const;
  double eqOne(int s, int d, unsigned terms) const;
  /// The α·L part of voiding `node`.
  double lengthToVoid(int node, bool fromSource) const;
  /// The part-volume part of voiding `node` (CostSettings::voidGeometryWeight).
  double geometryToVoid(int node, bool fromSource) const;
  double partsApart(int s, int d) const;
  double partLost(int node, bool fromSource) const;
  const CorrSkeleton& src_;
  const CorrSkeleton& dst_;
  CostSettings s_;
  double voidFactor_ = 1;
  CostOverride override_;
  const BodyPartAgreement* parts_ = nullptr;
};

}  // namespace charmix
