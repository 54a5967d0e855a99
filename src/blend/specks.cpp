#include "blend/specks.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace charmix {
namespace {

/// One bit per voxel of a box of the lattice.
class VoxelBits {
 public:
  VoxelBits(const std::array<int, 3>& lo, const std::array<int, 3>& dim)
      : lo_(lo), dim_(dim), words_((size_t(dim[0]) * dim[1] * dim[2] + 63) / 64, 0) {}
  /// -1 off the box.
  int64_t index(std::array<int, 3> v) const {
    for (int a = 0; a < 3; ++a) {
      v[a] -= lo_[a];
      if (v[a] < 0 || v[a] >= dim_[a]) return -1;
    }
    return (int64_t(v[0]) * dim_[1] + v[1]) * dim_[2] + v[2];
  }
  bool get(int64_t i) const { return i >= 0 && (words_[i >> 6] >> (i & 63) & 1); }
  void set(int64_t i) { words_[i >> 6] |= uint64_t(1) << (i & 63); }

 private:
  std::array<int, 3> lo_, dim_;
  std::vector<uint64_t> words_;
};

}  // namespace

size_t removeSpecks(SurfaceBand& band) {
  if (band.ijk.empty()) return 0;
  const float shallow = static_cast<float>(-0.5 * band.voxelSize);
  // The band's box, and bits over it: in the band, inside (negative), inside deeper than
  // half a voxel, and looked at by a search already (every voxel is searched from once).
  std::array<int, 3> lo = band.ijk[0], hi = band.ijk[0];
  for (const auto& v : band.ijk)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  const std::array<int, 3> dim{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
  VoxelBits inBand(lo, dim), inside(lo, dim), deep(lo, dim), seen(lo, dim), failed(lo, dim),
      speck(lo, dim);
  for (size_t i = 0; i < band.ijk.size(); ++i) {
    const int64_t x = inBand.index(band.ijk[i]);
    inBand.set(x);
    if (band.values[i] < 0) inside.set(x);
    if (!(band.values[i] > shallow)) deep.set(x);
  }
  // The 6-connected inside voxels about each shallow inside voxel not yet looked at; the
  // search stops as soon as the piece cannot be a speck (too many voxels, a deep one, a
  // neighbour not in the band, or a voxel of a piece an earlier search gave up on).
  size_t removed = 0;
  std::vector<std::array<int, 3>> piece;
  for (size_t s = 0; s < band.ijk.size(); ++s) {
    const int64_t xs = inBand.index(band.ijk[s]);
    if (!(band.values[s] < 0) || deep.get(xs) || seen.get(xs)) continue;
    piece.assign(1, band.ijk[s]);
    seen.set(xs);
    bool isSpeck = true;
    for (size_t at = 0; at < piece.size() && isSpeck; ++at)
      for (int d = 0; d < 6 && isSpeck; ++d) {
        std::array<int, 3> n = piece[at];
        n[d / 2] += d % 2 ? 1 : -1;
        const int64_t x = inBand.index(n);
        if (!inBand.get(x)) isSpeck = false;  // beside a voxel not in the band
        else if (!inside.get(x)) continue;
        else if (failed.get(x)) isSpeck = false;
        else if (seen.get(x)) continue;  // this piece's own
        else if (deep.get(x) || piece.size() == size_t(kSpeckVoxels)) isSpeck = false;
        else seen.set(x), piece.push_back(n);
      }
    if (!isSpeck) {
      for (const auto& v : piece) failed.set(inBand.index(v));
      continue;
    }
    for (const auto& v : piece) speck.set(inBand.index(v));
    ++removed;
  }
  if (removed)
    for (size_t i = 0; i < band.ijk.size(); ++i)
      if (speck.get(inBand.index(band.ijk[i]))) band.values[i] = -band.values[i];
  return removed;
}

}  // namespace charmix
