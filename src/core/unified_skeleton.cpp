#include "core/unified_skeleton.h"

namespace charmix {

const char* unifiedTypeName(UnifiedType t) {
  switch (t) {
    case UnifiedType::Constrained: return "constrained";
    case UnifiedType::Loose: return "loose";
    default: return "virtual";
  }
}

int UnifiedSkeleton::find(const std::string& name) const {
  for (size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == name) return static_cast<int>(i);
  return -1;
}

Skeleton asSkeleton(const UnifiedSkeleton& U) {
  Skeleton sk;
  for (const UnifiedBone& k : U.bones) {
    Bone b;
    b.name = k.name;
    b.parent = k.parent;
    b.head = k.head;
    b.tail = k.tail;
    b.length = k.length;
    b.frame = k.frame;
    b.part = k.box;
    if (b.parent >= 0) {
      sk.bones[b.parent].children.push_back(sk.size());
      b.level = sk.bones[b.parent].level + 1;
    }
    sk.bones.push_back(b);
  }
  return sk;
}

}  // namespace charmix
