#include "core/skeleton.h"

namespace charmix {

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
