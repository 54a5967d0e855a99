#include "io/vdb_parts.h"

#include <unistd.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "io/vdb_file_check.h"
#include "io/vdb_file_id.h"
#include "core/version.h"

namespace charmix {
namespace {

void initVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

/// index -> world: world = head + frame * (h * (ijk + origin)), as OpenVDB's row-vector
/// matrix.
openvdb::math::Transform::Ptr partTransform(Vec3 head, const Mat3& frame, double h,
                                            Vec3 origin) {
  head = head + frame * (origin * h);
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int r = 0; r < 3; ++r) {
    Vec3 axis = frame.col(r) * h;
    m(r, 0) = axis.x;
    m(r, 1) = axis.y;
    m(r, 2) = axis.z;
  }
  m(3, 0) = head.x;
  m(3, 1) = head.y;
  m(3, 2) = head.z;
  return openvdb::math::Transform::createLinearTransform(m);
}

openvdb::Vec3d toVdb(Vec3 v) { return {v.x, v.y, v.z}; }
Vec3 fromVdb(const openvdb::Vec3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

struct PartGridWriter::Impl {
  std::mutex mutex;
  openvdb::GridPtrVec grids;
};

PartGridWriter::PartGridWriter() : impl_(std::make_unique<Impl>()) { initVdb(); }
PartGridWriter::~PartGridWriter() = default;

namespace {

openvdb::FloatGrid::Ptr bandToGrid(const PartBand& b) {
  const float background = static_cast<float>((b.exactBand + b.extension) * b.voxelSize);
  const Vec3 origin{double(b.indexOrigin[0]), double(b.indexOrigin[1]), double(b.indexOrigin[2])};
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
  grid->setTransform(partTransform(b.head, b.frame, b.voxelSize, origin));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  // Leaves built in parallel from the block's 8^3 bricks (a voxel at a time through an
  // accessor was the stage's longest serial step), then linked into the tree in order.
  using Leaf = openvdb::FloatTree::LeafNodeType;
  const int n[3] = {(b.dim[0] + 7) / 8, (b.dim[1] + 7) / 8, (b.dim[2] + 7) / 8};
  const int words = b.rowWords();
  std::vector<std::vector<Leaf*>> leaves(n[0]);
  std::vector<Box> solids(n[0]);  // the inside voxels' box, bone-local world units
  tbb::parallel_for(0, n[0], [&](int bi) {
    for (int bj = 0; bj < n[1]; ++bj)
      for (int bk = 0; bk < n[2]; ++bk) {
        Leaf* leaf = nullptr;
        for (int i = bi * 8; i < std::min(b.dim[0], bi * 8 + 8); ++i)
          for (int j = bj * 8; j < std::min(b.dim[1], bj * 8 + 8); ++j) {
            const size_t r = size_t(i) * b.dim[1] + j;
            // The brick's 8 voxels of the row share a word (8 divides 64).
            uint64_t bits = b.stored[r * words + (bk >> 3)] >> ((bk * 8) & 63) & 0xff;
            for (; bits; bits &= bits - 1) {
              const int k = bk * 8 + __builtin_ctzll(bits);
              const float v = b.values[r * b.dim[2] + k];
              if (!leaf) leaf = new Leaf(openvdb::Coord(bi * 8, bj * 8, bk * 8), background, false);
              leaf->setValueOn(Leaf::coordToOffset(openvdb::Coord(i, j, k)), v);
              if (v < 0) solids[bi].extend((Vec3{double(i), double(j), double(k)} + origin) * b.voxelSize);
            }
          }
        if (leaf) leaves[bi].push_back(leaf);
      }
  });
  for (auto& plane : leaves)
    for (Leaf* leaf : plane) grid->tree().addLeaf(leaf);
  // Inactive voxels inside the band's closed surface become -background.
  openvdb::tools::signedFloodFill(grid->tree());
  grid->setName(b.bone);
  grid->insertMeta("bone", openvdb::StringMetadata(b.bone));
  grid->insertMeta("bone_index", openvdb::Int32Metadata(b.boneIndex));
  grid->insertMeta("part_min", openvdb::Vec3DMetadata(toVdb(b.part.min)));
  grid->insertMeta("part_max", openvdb::Vec3DMetadata(toVdb(b.part.max)));
  grid->insertMeta("voxel_size", openvdb::DoubleMetadata(b.voxelSize));
  grid->insertMeta("exact_band_voxels", openvdb::Int32Metadata(b.exactBand));
  grid->insertMeta("extension_voxels", openvdb::Int32Metadata(b.extension));
  grid->insertMeta("index_origin", openvdb::Vec3DMetadata(toVdb(origin)));
  // The solid's box: the band's inside voxels enclose every deeper one.
  Box solid;
  for (const Box& s : solids)
    if (!s.empty()) solid.extend(s.min), solid.extend(s.max);
  if (!solid.empty()) {
    grid->insertMeta("solid_min", openvdb::Vec3DMetadata(toVdb(solid.min)));
    grid->insertMeta("solid_max", openvdb::Vec3DMetadata(toVdb(solid.max)));
  }
  grid->pruneGrid();
  return grid;
}

}  // namespace

void PartGridWriter::add(const PartBand& b) {
  openvdb::FloatGrid::Ptr grid = bandToGrid(b);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->grids.push_back(grid);
}

size_t PartGridWriter::memoryBytes() const {
  size_t n = 0;
  for (const auto& g : impl_->grids) n += g->memUsage();
  return n;
}

void PartGridWriter::write(const std::string& path, const PartsFileInfo& info) {
  // Grids in a fixed order (by bone index), whatever order threads added them in.
  std::sort(impl_->grids.begin(), impl_->grids.end(), [](const auto& a, const auto& b) {
    return a->template metaValue<int32_t>("bone_index") < b->template metaValue<int32_t>("bone_index");
  });
  for (auto& g : impl_->grids) {
    g->insertMeta("resolution", openvdb::Int32Metadata(info.resolution));
    g->insertMeta("source_sha256", openvdb::StringMetadata(info.sourceSha256));
    g->insertMeta("charmix_version", openvdb::StringMetadata(kVersion));
  }
  openvdb::MetaMap meta;
  meta.insertMeta("format", openvdb::StringMetadata(kPartsFormat));
  meta.insertMeta("rig", openvdb::StringMetadata(info.rigName));
  meta.insertMeta("source_sha256", openvdb::StringMetadata(info.sourceSha256));
  meta.insertMeta("resolution", openvdb::Int32Metadata(info.resolution));
  meta.insertMeta("voxel_size", openvdb::DoubleMetadata(info.voxelSize));
  meta.insertMeta("bones_without_geometry",
                  openvdb::StringMetadata(nlohmann::json(info.bonesWithoutGeometry).dump()));
  meta.insertMeta("charmix_version", openvdb::StringMetadata(kVersion));
  AtomicFile out(path);
  try {
    openvdb::io::File file(out.tempPath());
    // No Blosc: distance values barely compress (a 128-voxel KayKit character 8.8 MB
    // raw, 7.1 MB with Blosc), and compressing each 512-value leaf on its own doubled
    // the write (26 -> 50 ms), the stage's one serial step. Readers are unaffected (the
    // blend's frame reads either in the same time).
    file.setCompression(openvdb::io::COMPRESS_ACTIVE_MASK);
    file.write(impl_->grids, meta);
    file.close();
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot write: ") + e.what());
  }
  stampVdbFileId(out.tempPath(), path);  // same grids, same bytes
  verifyWrittenVdb(out.tempPath(), path);
  out.commit();
}

namespace {

/// A stored part grid's description (transform and metadata as PartGridWriter wrote them).
PartFieldSet::Part describeGrid(const openvdb::FloatGrid* g, const openvdb::CoordBBox& bb) {
  PartFieldSet::Part p;
  p.bone = g->getName();
  p.voxelSize = g->metaValue<double>("voxel_size");
  p.part.min = fromVdb(g->metaValue<openvdb::Vec3d>("part_min"));
  p.part.max = fromVdb(g->metaValue<openvdb::Vec3d>("part_max"));
  const openvdb::math::Mat4d m = g->transform().baseMap()->getAffineMap()->getMat4();
  p.frame = Mat3::fromCols(Vec3{m(0, 0), m(0, 1), m(0, 2)} / p.voxelSize,
                           Vec3{m(1, 0), m(1, 1), m(1, 2)} / p.voxelSize,
                           Vec3{m(2, 0), m(2, 1), m(2, 2)} / p.voxelSize);
  p.indexOrigin = fromVdb(g->metaValue<openvdb::Vec3d>("index_origin"));
  p.head = Vec3{m(3, 0), m(3, 1), m(3, 2)} - p.frame * (p.indexOrigin * p.voxelSize);
  p.activeLocal.min =
      (Vec3{double(bb.min().x()), double(bb.min().y()), double(bb.min().z())} + p.indexOrigin) *
      p.voxelSize;
  p.activeLocal.max =
      (Vec3{double(bb.max().x()), double(bb.max().y()), double(bb.max().z())} + p.indexOrigin) *
      p.voxelSize;
  p.background = g->background();
  return p;
}

/// A part's values over its active box as a dense array (z fastest): sampling runs inside
/// the blend's innermost loop, where a tree descent per lookup cost more than everything
/// else a sample does, and the parts are small (a few MB per character at 128).
struct DenseField {
  int lo[3] = {0, 0, 0}, dim[3] = {0, 0, 0};
  // Not a std::vector: zero-filling it first cost 5% of a blend frame, and copyToDense
  // writes every value of the box anyway.
  LargeBuffer<float> values;
  size_t count = 0;  // values, z fastest
  /// Per block of kBlock^3 lower corners, the least value a trilinear sample whose lower
  /// corner lies in it can read (its voxels and the next plane up on each axis), and a
  /// plane more on each side, so that a corner found by a rounding apart still counts.
  static constexpr int kBlock = 4;
  int blocks[3] = {0, 0, 0};
  std::vector<float> blockMin;
  double invVoxel = 0;  // 1 / the part's voxel size
};

void computeBlockMin(DenseField& d) {
  constexpr int B = DenseField::kBlock;
  for (int a = 0; a < 3; ++a) d.blocks[a] = (d.dim[a] + B - 1) / B;
  d.blockMin.assign(size_t(d.blocks[0]) * d.blocks[1] * d.blocks[2], 0.f);
  tbb::parallel_for(0, d.blocks[0], [&](int bi) {
    for (int bj = 0; bj < d.blocks[1]; ++bj)
      for (int bk = 0; bk < d.blocks[2]; ++bk) {
        float m = std::numeric_limits<float>::infinity();
        for (int i = std::max(bi * B - 1, 0); i <= std::min(bi * B + B + 1, d.dim[0] - 1); ++i)
          for (int j = std::max(bj * B - 1, 0); j <= std::min(bj * B + B + 1, d.dim[1] - 1); ++j) {
            const float* row = &d.values[(size_t(i) * d.dim[1] + j) * d.dim[2]];
            for (int k = std::max(bk * B - 1, 0); k <= std::min(bk * B + B + 1, d.dim[2] - 1); ++k)
              m = std::min(m, row[k]);
          }
        d.blockMin[(size_t(bi) * d.blocks[1] + bj) * d.blocks[2] + bk] = m;
      }
  });
}

DenseField densify(const openvdb::FloatGrid& g, const openvdb::CoordBBox& bb) {
  DenseField d;
  if (bb.empty()) return d;
  for (int a = 0; a < 3; ++a) {
    d.lo[a] = bb.min()[a];
    d.dim[a] = bb.max()[a] - bb.min()[a] + 1;
  }
  d.count = size_t(d.dim[0]) * d.dim[1] * d.dim[2];
  d.values = LargeBuffer<float>(d.count);
  // Every voxel of the box, active or not (interior tiles read -background).
  openvdb::tools::Dense<float, openvdb::tools::LayoutZYX> dense(bb, d.values.get());
  openvdb::tools::copyToDense(g, dense, /*serial=*/false);
  computeBlockMin(d);
  return d;
}

}  // namespace

/// Only the dense copies are kept: a part grid's tree costs ~0.3 MB of internal nodes
/// whatever its size, and on this kind of machine every page first touched costs a fault.
struct PartFieldSet::Impl {
  std::vector<DenseField> dense;  // per part
};

namespace {

/// A part's description and dense copy, from one walk for its active box.
void addPart(std::vector<PartFieldSet::Part>& parts, std::vector<DenseField>& dense,
             const openvdb::FloatGrid& g) {
  const openvdb::CoordBBox bb = g.evalActiveVoxelBoundingBox();
  parts.push_back(describeGrid(&g, bb));
  dense.push_back(densify(g, bb));
  PartFieldSet::Part& p = parts.back();
  dense.back().invVoxel = 1 / p.voxelSize;
  const openvdb::MetaMap& meta = g;
  if (meta["solid_min"] && meta["solid_max"]) {  // written since the culling boxes use it
    p.solidLocal.min = fromVdb(g.metaValue<openvdb::Vec3d>("solid_min"));
    p.solidLocal.max = fromVdb(g.metaValue<openvdb::Vec3d>("solid_max"));
    return;
  }
  // Older files: the inside voxels of the dense copy.
  const DenseField& d = dense.back();
  int lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  size_t n = 0;
  for (int i = 0; i < d.dim[0]; ++i)
    for (int j = 0; j < d.dim[1]; ++j)
      for (int k = 0; k < d.dim[2]; ++k, ++n)
        if (d.values[n] < 0) {
          const int c[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
        }
  if (lo[0] <= hi[0])
    for (int a = 0; a < 3; ++a) {
      p.solidLocal.min[a] = (d.lo[a] + lo[a] + p.indexOrigin[a]) * p.voxelSize;
      p.solidLocal.max[a] = (d.lo[a] + hi[a] + p.indexOrigin[a]) * p.voxelSize;
    }
}

}  // namespace

PartFieldSet::PartFieldSet() : impl_(std::make_unique<Impl>()) {}
PartFieldSet::PartFieldSet(PartFieldSet&&) noexcept = default;
PartFieldSet::~PartFieldSet() = default;

PartFieldSet PartFieldSet::read(const std::string& path) {
  initVdb();
  PartFieldSet set;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "cannot open: no such file");
  checkVdbFile(path);
  try {
    // Not delayed: the blend samples parts from worker threads, where a leaf that failed
    // to load on first access would be corrupt rather than an error (vdb_file_check.h).
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);  // every voxel is read at once: no per-leaf locking
    openvdb::MetaMap::Ptr meta = file.getMetadata();
    auto fmt = meta->getMetadata<openvdb::StringMetadata>("format");
    if (!fmt || fmt->value() != kPartsFormat)
      throw InputError(path, "format", std::string("not a charmix parts file (expected ") +
                                           kPartsFormat + ")");
    set.info_.rigName = meta->metaValue<std::string>("rig");
    set.info_.sourceSha256 = meta->metaValue<std::string>("source_sha256");
    set.info_.resolution = meta->metaValue<int32_t>("resolution");
    set.info_.voxelSize = meta->metaValue<double>("voxel_size");
    for (auto& s : nlohmann::json::parse(meta->metaValue<std::string>("bones_without_geometry")))
      set.info_.bonesWithoutGeometry.push_back(s.get<std::string>());
    // One grid at a time, so that each is freed (and its memory reused) before the next.
    for (auto name = file.beginName(); name != file.endName(); ++name) {
      openvdb::GridBase::Ptr base = file.readGrid(name.gridName());
      auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
      if (!g || g->getGridClass() != openvdb::GRID_LEVEL_SET)
        throw InputError(path, "grid " + base->getName(), "not a float level set");
      addPart(set.parts_, set.impl_->dense, *g);
    }
    file.close();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("not a readable VDB file: ") + e.what());
  }
  return set;
}

PartFieldSet PartFieldSet::fromBands(const std::vector<PartBand>& bands, const PartsFileInfo& info) {
  initVdb();
  PartFieldSet set;
  set.info_ = info;
  for (const PartBand& b : bands) {
    openvdb::FloatGrid::Ptr g = bandToGrid(b);
    addPart(set.parts_, set.impl_->dense, *g);
  }
  return set;
}

int PartFieldSet::find(const std::string& bone) const {
  for (size_t i = 0; i < parts_.size(); ++i)
    if (parts_[i].bone == bone) return static_cast<int>(i);
  return -1;
}

namespace {

/// `local` clamped into the part's stored box, and how far outside that box it lay (0
/// within): beyond the stored region a part reads its background plus that distance.
Vec3 clampToStored(const PartFieldSet::Part& p, Vec3 local, double* outside) {
  const Vec3 c = cwiseMax(p.activeLocal.min, cwiseMin(local, p.activeLocal.max));
  const Vec3 off = local - c;
  const double out2 = dot(off, off);
  *outside = out2 > 0 ? std::sqrt(out2) : 0;
  return c;
}

}  // namespace

double PartFieldSet::sampleLocal(int i, Vec3 local) const {
  const Part& p = parts_[i];
  // Outside the stored region: background plus the distance to it (see the header).
  double outside;
  const Vec3 c = clampToStored(p, local, &outside);
  Vec3 idx = c / p.voxelSize - p.indexOrigin;
  // Trilinear between voxel centres (as OpenVDB's BoxSampler), on the dense copy. The
  // clamped point lies in the active box, so every corner is inside the array but the
  // upper ones on its last plane, which clamp to it.
  const DenseField& d = impl_->dense[i];
  if (d.count == 0) return p.background + outside;
  // The lower corner's offset in the array and the step to the upper one per axis (0 on
  // the last plane).
  const size_t stride[3] = {size_t(d.dim[1]) * d.dim[2], size_t(d.dim[2]), 1};
  size_t base = 0, step[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double u = std::clamp(idx[a], double(d.lo[a]), double(d.lo[a] + d.dim[a] - 1));
    const int i0 = static_cast<int>(std::floor(u));
    f[a] = u - i0;
    base += size_t(i0 - d.lo[a]) * stride[a];
    step[a] = i0 + 1 <= d.lo[a] + d.dim[a] - 1 ? stride[a] : 0;
  }
  auto lerp = [](double a, double b, double w) { return a + (b - a) * w; };
  const float* v0 = d.values.get() + base;
  const float* v1 = v0 + step[0];
  const double c00 = lerp(v0[0], v0[step[2]], f[2]);
  const double c01 = lerp(v0[step[1]], v0[step[1] + step[2]], f[2]);
  const double c10 = lerp(v1[0], v1[step[2]], f[2]);
  const double c11 = lerp(v1[step[1]], v1[step[1] + step[2]], f[2]);
  const double v = lerp(lerp(c00, c01, f[1]), lerp(c10, c11, f[1]), f[0]);
  return outside > 0 ? std::max(v, p.background) + outside : v;
}

double PartFieldSet::lowerBoundLocal(int i, Vec3 local) const {
  const Part& p = parts_[i];
  double outside;
  const Vec3 c = clampToStored(p, local, &outside);
  // A hair under the bound, so that rounding never puts it above the sample.
  const double margin = 1e-6 * p.voxelSize;
  if (outside > 0) return p.background + outside - margin;  // sampleLocal: max(v, bg) + out
  const DenseField& d = impl_->dense[i];
  if (d.count == 0) return p.background - margin;
  // sampleLocal's lower corner (to a rounding: the blocks overlap by a plane), and its
  // block's least value.
  size_t block = 0;
  for (int a = 0; a < 3; ++a) {
    const double u = std::clamp(c[a] * d.invVoxel - p.indexOrigin[a] - d.lo[a], 0.0, double(d.dim[a] - 1));
    block = block * d.blocks[a] + std::min(static_cast<int>(u) / DenseField::kBlock, d.blocks[a] - 1);
  }
  return d.blockMin[block] - margin;
}

double PartFieldSet::sampleWorld(int i, Vec3 world) const {
  const Part& p = parts_[i];
  return sampleLocal(i, transpose(p.frame) * (world - p.head));
}

}  // namespace charmix
