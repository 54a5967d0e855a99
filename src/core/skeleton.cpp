#include "core/skeleton.h"

#include <algorithm>

namespace charmix {

bool hasPartGeometry(const Bone& b, double restHeight) {
  if (b.partVertices == 0 || b.part.empty()) return false;
  const Vec3 e = b.part.extents();
  return std::max({e.x, e.y, e.z}) >= restHeight / 256;
}

bool Skeleton::isAncestor(int a, int b) const {
  for (int p = bones[b].parent; p >= 0; p = bones[p].parent)
    if (p == a) return true;
  return false;
}

int Skeleton::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (bones[i].name == name) return i;
  return -1;
}

std::vector<int> Skeleton::roots() const {
  std::vector<int> r;
  for (int i = 0; i < size(); ++i)
    if (bones[i].parent < 0) r.push_back(i);
  return r;
}

Vec3 Skeleton::toLocal(int bone, Vec3 world) const {
  const Bone& b = bones[bone];
  return transpose(b.frame) * (world - b.head);
}

}  // namespace charmix
