#include "voxelize/whole_solid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "voxelize/part_mesh.h"
#include "voxelize/voxelize.h"

namespace charmix {

WholeSolid::WholeSolid(const std::vector<Vec3>& positions,
                       const std::vector<std::array<int, 3>>& triangles, double voxelSize,
                       double reachVoxels) {
  Box bounds;
  for (const Vec3& p : positions) bounds.extend(p);
  const Vec3 e = bounds.extents();
  std::vector<int> labels(positions.size(), 0);
  std::vector<PartMesh> whole =
      buildPartMeshes(positions, triangles, labels, 1, 1e-6 * std::max({e.x, e.y, e.z}));
  // World space as a bone: head at the origin, identity frame, so local = world.
  Bone world;
  world.name = "whole";
  world.part = bounds;
  VoxelizeSettings s;
  s.minExtension = s.maxExtension = std::max(1, static_cast<int>(std::ceil(reachVoxels)));
  std::vector<PartBand> bands;
  bands.push_back(voxelizePartMesh(world, 0, whole[0], voxelSize, s));
  field_ = std::make_unique<PartFieldSet>(PartFieldSet::fromBands(bands, PartsFileInfo{}));
}

WholeSolid::~WholeSolid() = default;
WholeSolid::WholeSolid(WholeSolid&&) noexcept = default;

double WholeSolid::at(Vec3 world) const { return field_->sampleLocal(0, world); }

namespace {
constexpr double kTieBreak = 1e-3;
}  // namespace

void growWithinWhole(PartBand& band, const WholeSolid& whole, const Mat4& localToWorld, double overlap) {
  const int d0 = band.dim[0], d1 = band.dim[1], d2 = band.dim[2];
  const int words = band.rowWords();
  const double h = band.voxelSize;
  tbb::parallel_for(0, d0, [&](int i) {
    for (int j = 0; j < d1; ++j) {
      const uint64_t* row = band.stored.data() + (size_t(i) * d1 + j) * words;
      for (int k = 0; k < d2; ++k) {
        if (!(row[k / 64] >> (k % 64) & 1)) continue;
        const Vec3 local = Vec3{double(i + band.indexOrigin[0]), double(j + band.indexOrigin[1]),
                                double(k + band.indexOrigin[2])} * h;
        float& v = band.values[(size_t(i) * d1 + j) * d2 + k];
        const double w = whole.at(transformPoint(localToWorld, local));
        // Where several grown parts reach the whole's surface, the part whose
        // own surface is nearest wins the tie (the blend labels each point with the
        // least part): a shift of at most kTieBreak * 4 overlaps, far below a voxel.
        const double d = double(v);
        const double grown = std::min(d, std::max(d - overlap, w));
        v = static_cast<float>(grown + kTieBreak * std::clamp(d, -4 * overlap, 4 * overlap));
      }
    }
  });
}

}  // namespace charmix
