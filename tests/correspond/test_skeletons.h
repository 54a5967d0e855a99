/// @file test_skeletons.h
/// @brief Small skeletons built in code whose correct correspondence is known by
/// construction (a biped with a chosen neck length, a quadruped with or without a tail,
/// IK roots beside the body), and transforms that must not change a correspondence.
#pragma once

#include <string>

#include "core/skeleton.h"

namespace charmix::testing {

/// Adds bones parent-first; computes children, levels, lengths and frames.
class SkeletonBuilder {
 public:
  /// `parent` "" for a root. Positions in world units, Y up, facing +Z.
  /// The part's box runs along the bone, `partRadius` to each side (world units).
  SkeletonBuilder& bone(const std::string& name, const std::string& parent, Vec3 head, Vec3 tail,
                        int partVertices = 10, double partRadius = 0.02);
  Skeleton build() const { return sk_; }

 private:
  Skeleton sk_;
};

/// A builder holding every bone of `sk` (names, parents, heads, tails, part vertices;
/// parts at the default radius), to add more to.
SkeletonBuilder builderFrom(const Skeleton& sk);

/// A biped 1.85 tall: hips, spine, chest, `neckBones` neck bones, head, two 3-bone arms,
/// two 3-bone legs; `ikFeet` adds two IK roots at the feet (no geometry). Parts are thin
/// boxes along the bones, the torso's and head's as thick as a body's.
Skeleton biped(int neckBones = 1, bool ikFeet = false);
/// A quadruped about 1.5 tall facing +Z: pelvis, spine, neck, head, four 3-bone legs
/// and, with `tail`, a 3-bone tail.
Skeleton quadruped(bool tail);
/// A hub quadruped (the Quaternius animals): every leg hangs from one body bone whose
/// head lies midway between forelegs and hind legs, beside a shoulders -> neck -> head
/// spoke whose parts are `shouldersRadius` and `neckRadius` thick, the shoulders
/// `shouldersLength` long.
Skeleton hubQuadruped(double shouldersRadius = 0.2, double neckRadius = 0.07,
                      double shouldersLength = 0.2236);
/// A biped whose pelvis joint sits level with its hip joints (0.02 below them), arms
/// hanging, the neck `neckLength` long below a head reaching 1.85.
Skeleton lowPelvisBiped(double neckLength = 0.1);

/// Every head, tail and length times `s` (part boxes too).
Skeleton scaled(const Skeleton& sk, double s);
Skeleton translated(const Skeleton& sk, Vec3 offset);
/// Every bone renamed "prefix" + index (names must not decide a match).
Skeleton renamed(const Skeleton& sk, const std::string& prefix);

}  // namespace charmix::testing
