/// @file vdb_parts.h
/// @brief `parts.vdb` (format "charmix.parts/1"): one OpenVDB FloatGrid level set per bone
/// with geometry, named after the bone, whose transform is voxel scale x the bone's rest
/// frame (index -> bone-local -> world), so a world point maps into the part through the
/// grid's own transform. OpenVDB stays behind this header.
///
/// Band contract: values are exact signed distances within `exactBand` voxels of the part
/// surface, extended by closest-triangle propagation (voxelize.cpp) for `extension` more
/// voxels on both sides; deeper interior voxels read -background. Beyond the stored band the sampler returns the grid's background plus
/// the distance to the stored region's box: positive and growing, never a clamped value
/// that could move a lerped zero crossing inside the band.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/large_buffer.h"
#include "core/math.h"
#include "core/skeleton.h"

namespace charmix {

inline constexpr const char* kPartsFormat = "charmix.parts/1";

/// One part's field on the dense block of voxels about it, in the part grid's index
/// space: block voxel (i, j, k) is grid index (i, j, k), at offset (i * dim[1] + j) * dim[2]
/// + k of `values`. Dense because the voxelizer computes it so: copying it out as a list
/// of voxels cost more than building the grid from it (every page first touched costs a
/// fault on the machines this runs on).
struct PartBand {
  std::string bone;
  int boneIndex = -1;
  Vec3 head;            ///< rest head, world
  Mat3 frame;           ///< rest frame, columns = bone axes in world
  double voxelSize = 0; ///< world units
  Box part;             ///< the bone's part box, bone-local, world units
  /// Grid index (0,0,0) sits at bone-local point indexOrigin * voxelSize: keeping indices
  /// non-negative keeps each grid under one root child (a part straddling index 0 would
  /// allocate eight top-level nodes, ~2 MB).
  std::array<int, 3> indexOrigin{0, 0, 0};
  std::array<int, 3> dim{0, 0, 0};  ///< the block's size in voxels
  /// Signed distance per block voxel, world units, negative inside; set only where
  /// `stored` has the voxel's bit.
  LargeBuffer<float> values;
  /// One bit per block voxel: row (i, j) is the rowWords() words from (i * dim[1] + j) *
  /// rowWords(), voxel k bit k % 64 of word k / 64.
  std::vector<uint64_t> stored;
  int rowWords() const { return (dim[2] + 63) / 64; }
  int exactBand = 3;    ///< voxels of exact distance about the surface
  int extension = 0;    ///< voxels added by closest-triangle propagation on each side
};

struct PartsFileInfo {
  std::string rigName, sourceSha256;
  int resolution = 0;
  double voxelSize = 0;
  std::vector<std::string> bonesWithoutGeometry;
};

/// Encodes bands into level-set grids and writes them atomically.
class PartGridWriter {
 public:
  PartGridWriter();
  ~PartGridWriter();
  /// Builds the grid from the band, the sign flood-filled into the interior.
  /// Thread-safe with respect to other add() calls.
  void add(const PartBand& band);
  /// @throws IoError
  void write(const std::string& path, const PartsFileInfo& info);
  size_t memoryBytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A read-only set of part fields for sampling.
class PartFieldSet {
 public:
  struct Part {
    std::string bone;
    Vec3 head;
    Mat3 frame;
    double voxelSize = 0;
    Box part;            ///< bone-local, world units
    Box activeLocal;     ///< bone-local box of the stored voxels
    /// Bone-local box of the voxels inside the part (negative): the part's solid, which
    /// reaches past `part` (the box of the bone's own vertices) by the triangles that
    /// touch them. Empty when no voxel is inside.
    Box solidLocal;
    Vec3 indexOrigin;    ///< bone-local position of index (0,0,0) in voxels
    double background = 0;
  };

  /// @throws InputError naming the file (missing, corrupt, wrong format).
  static PartFieldSet read(const std::string& path);
  /// Fields built in memory from bands (as PartGridWriter would store them), in the
  /// bands' order; `info` describes them. For per-frame parts that never go to disk.
  static PartFieldSet fromBands(const std::vector<PartBand>& bands, const PartsFileInfo& info);
  PartFieldSet(PartFieldSet&&) noexcept;
  ~PartFieldSet();

  const PartsFileInfo& info() const { return info_; }
  const std::vector<Part>& parts() const { return parts_; }
  int find(const std::string& bone) const;
  /// Signed distance of part `i` at a bone-local point (world units), trilinear.
  /// Thread-safe.
  double sampleLocal(int i, Vec3 local) const;
  /// A value sampleLocal(i, local) is never below, for far less than a sample costs (the
  /// least voxel of a small block about the sample's stencil). Thread-safe.
  double lowerBoundLocal(int i, Vec3 local) const;
  /// Same at a world point, through the rest frame.
  double sampleWorld(int i, Vec3 world) const;

 private:
  PartFieldSet();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PartsFileInfo info_;
  std::vector<Part> parts_;
};

}  // namespace charmix
