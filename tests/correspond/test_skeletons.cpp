#include "correspond/test_skeletons.h"

#include <stdexcept>

namespace charmix::testing {

SkeletonBuilder& SkeletonBuilder::bone(const std::string& name, const std::string& parent,
                                       Vec3 head, Vec3 tail, int partVertices,
                                       double partRadius) {
  Bone b;
  b.name = name;
  b.parent = parent.empty() ? -1 : sk_.find(parent);
  if (!parent.empty() && b.parent < 0) throw std::logic_error("unknown parent " + parent);
  b.head = head;
  b.tail = tail;
  b.length = length(tail - head);
  b.level = b.parent < 0 ? 0 : sk_.bones[b.parent].level + 1;
  Vec3 y = normalize(tail - head);
  b.frame = b.length > 0 ? minimalRotation({0, 1, 0}, y, {1, 0, 0})
                         : (b.parent >= 0 ? sk_.bones[b.parent].frame : Mat3{});
  b.partVertices = partVertices;
  if (partVertices > 0) {
    b.part.extend({-partRadius, 0, -partRadius});
    b.part.extend({partRadius, b.length, partRadius});
  }
  int index = sk_.size();
  sk_.bones.push_back(b);
  if (b.parent >= 0) sk_.bones[b.parent].children.push_back(index);
  return *this;
}

SkeletonBuilder builderFrom(const Skeleton& sk) {
  SkeletonBuilder b;
  for (const Bone& bone : sk.bones)
    b.bone(bone.name, bone.parent >= 0 ? sk.bones[bone.parent].name : "", bone.head, bone.tail,
           bone.partVertices);
  return b;
}

namespace {

/// Two 3-bone legs from the hips (hip joints 1.0 high, 0.1 to each side) to the floor.
void addLegs(SkeletonBuilder& s) {
  for (int side : {1, -1}) {
    const std::string k = side > 0 ? ".L" : ".R";
    const double x = 0.1 * side;
    s.bone("thigh" + k, "hips", {x, 1.0, 0}, {x, 0.55, 0})
        .bone("shin" + k, "thigh" + k, {x, 0.55, 0}, {x, 0.1, 0})
        .bone("foot" + k, "shin" + k, {x, 0.1, 0}, {x, 0.0, 0.15});
  }
}

/// Two 3-bone arms from the chest (shoulder joints 1.45 high, 0.15 to each side) through
/// `elbow`, `wrist` to `fingertip`, given for the left arm and mirrored for the right.
void addArms(SkeletonBuilder& s, Vec3 elbow, Vec3 wrist, Vec3 fingertip) {
  for (int side : {1, -1}) {
    const std::string k = side > 0 ? ".L" : ".R";
    auto m = [side](Vec3 p) { return Vec3{side * p.x, p.y, p.z}; };
    s.bone("upperarm" + k, "chest", m({0.15, 1.45, 0}), m(elbow))
        .bone("forearm" + k, "upperarm" + k, m(elbow), m(wrist))
        .bone("hand" + k, "forearm" + k, m(wrist), m(fingertip));
  }
}

}  // namespace

Skeleton biped(int neckBones, bool ikFeet) {
  SkeletonBuilder s;
  s.bone("hips", "", {0, 1.0, 0}, {0, 1.1, 0}, 10, 0.15)
      .bone("spine", "hips", {0, 1.1, 0}, {0, 1.3, 0}, 10, 0.15)
      .bone("chest", "spine", {0, 1.3, 0}, {0, 1.5, 0}, 10, 0.15);
  std::string parent = "chest";
  for (int i = 0; i < neckBones; ++i) {
    double y0 = 1.5 + 0.1 * i / neckBones, y1 = 1.5 + 0.1 * (i + 1) / neckBones;
    std::string name = "neck" + std::to_string(i + 1);
    s.bone(name, parent, {0, y0, 0}, {0, y1, 0}, 10, 0.05);
    parent = name;
  }
  s.bone("head", parent, {0, 1.6, 0}, {0, 1.85, 0}, 10, 0.1);
  addArms(s, {0.4, 1.45, 0}, {0.65, 1.45, 0}, {0.75, 1.45, 0});  // T-posed
  addLegs(s);
  if (ikFeet)
    for (int side : {1, -1})
      s.bone(std::string("footIK") + (side > 0 ? ".L" : ".R"), "", {0.1 * side, 0, 0},
             {0.1 * side, 0, 0.1}, 0);
  return s.build();
}

Skeleton quadruped(bool tail) {
  SkeletonBuilder s;
  s.bone("pelvis", "", {0, 1.0, -0.5}, {0, 1.0, 0}, 10, 0.2)
      .bone("spine", "pelvis", {0, 1.0, 0}, {0, 1.05, 0.5}, 10, 0.2)
      .bone("neck", "spine", {0, 1.05, 0.5}, {0, 1.35, 0.8}, 10, 0.07)
      .bone("head", "neck", {0, 1.35, 0.8}, {0, 1.5, 1.1}, 10, 0.1);
  for (int side : {1, -1}) {
    std::string k = side > 0 ? ".L" : ".R";
    double x = 0.15 * side;
    s.bone("frontleg" + k, "spine", {x, 1.0, 0.5}, {x, 0.55, 0.5})
        .bone("frontshin" + k, "frontleg" + k, {x, 0.55, 0.5}, {x, 0.1, 0.5})
        .bone("frontfoot" + k, "frontshin" + k, {x, 0.1, 0.5}, {x, 0.0, 0.6})
        .bone("backleg" + k, "pelvis", {x, 1.0, -0.5}, {x, 0.55, -0.5})
        .bone("backshin" + k, "backleg" + k, {x, 0.55, -0.5}, {x, 0.1, -0.5})
        .bone("backfoot" + k, "backshin" + k, {x, 0.1, -0.5}, {x, 0.0, -0.4});
  }
  if (tail)
    s.bone("tail1", "pelvis", {0, 1.05, -0.55}, {0, 0.95, -0.8})
        .bone("tail2", "tail1", {0, 0.95, -0.8}, {0, 0.8, -1.0})
        .bone("tail3", "tail2", {0, 0.8, -1.0}, {0, 0.6, -1.1});
  return s.build();
}

Skeleton hubQuadruped(double shouldersRadius, double neckRadius, double shouldersLength) {
  SkeletonBuilder s;
  const Vec3 base{0, 1.1, 0.3}, top = base + normalize(Vec3{0, 0.1, 0.2}) * shouldersLength;
  s.bone("body", "", {0, 1.0, 0}, {0, 1.05, 0.1}, 10, 0.3)
      .bone("shoulders", "body", base, top, 10, shouldersRadius)
      .bone("neck", "shoulders", top, {0, 1.45, 0.7}, 10, neckRadius)
      .bone("head", "neck", {0, 1.45, 0.7}, {0, 1.55, 0.95}, 10, 0.1);
  for (int side : {1, -1}) {
    std::string k = side > 0 ? ".L" : ".R";
    double x = 0.15 * side;
    for (auto [name, z] : {std::pair<std::string, double>{"front", 0.45}, {"back", -0.45}})
      s.bone(name + "leg" + k, "body", {x, 1.0, z}, {x, 0.55, z})
          .bone(name + "shin" + k, name + "leg" + k, {x, 0.55, z}, {x, 0.1, z})
          .bone(name + "foot" + k, name + "shin" + k, {x, 0.1, z}, {x, 0.0, z + 0.1});
  }
  return s.build();
}

Skeleton lowPelvisBiped(double neckLength) {
  SkeletonBuilder s;
  const Vec3 chin{0, 1.5 + neckLength, 0};
  s.bone("hips", "", {0, 0.98, 0}, {0, 1.1, 0}, 10, 0.15)
      .bone("spine", "hips", {0, 1.1, 0}, {0, 1.3, 0}, 10, 0.15)
      .bone("chest", "spine", {0, 1.3, 0}, {0, 1.5, 0}, 10, 0.15)
      .bone("neck", "chest", {0, 1.5, 0}, chin, 10, 0.05)
      .bone("head", "neck", chin, {0, 1.85, 0}, 10, 0.1);
  addArms(s, {0.2, 1.0, 0}, {0.2, 0.7, 0.05}, {0.2, 0.6, 0.05});  // hanging
  addLegs(s);
  return s.build();
}

Skeleton scaled(const Skeleton& sk, double s) {
  Skeleton r = sk;
  for (Bone& b : r.bones) {
    b.head = b.head * s;
    b.tail = b.tail * s;
    b.length *= s;
    if (!b.part.empty()) {
      b.part.min = b.part.min * s;
      b.part.max = b.part.max * s;
    }
  }
  return r;
}

Skeleton translated(const Skeleton& sk, Vec3 offset) {
  Skeleton r = sk;
  for (Bone& b : r.bones) {
    b.head += offset;
    b.tail += offset;
  }
  return r;
}

Skeleton renamed(const Skeleton& sk, const std::string& prefix) {
  Skeleton r = sk;
  for (size_t i = 0; i < r.bones.size(); ++i) r.bones[i].name = prefix + std::to_string(i);
  return r;
}

}  // namespace charmix::testing
