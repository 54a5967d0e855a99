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

size_t fillPockets(SurfaceBand& band, SignLattice& L) {
  const int n0 = L.n[0], n1 = L.n[1], n2 = L.n[2];
  if (n0 <= 0 || n1 <= 0 || n2 <= 0) return 0;
  constexpr uint8_t kReached = 2;
  std::vector<uint8_t>& state = L.inside;
  const size_t s1 = size_t(n2), s0 = size_t(n1) * n2;
  std::vector<uint32_t> stack;
  auto seed = [&](size_t v) {
    if (state[v] == SignLattice::kOutside) state[v] = kReached, stack.push_back(uint32_t(v));
  };
  for (int i = 0; i < n0; ++i)
    for (int j = 0; j < n1; ++j)
      for (int k = 0; k < n2; ++k)
        if (i == 0 || j == 0 || k == 0 || i == n0 - 1 || j == n1 - 1 || k == n2 - 1)
          seed(i * s0 + j * s1 + k);
  while (!stack.empty()) {
    const size_t v = stack.back();
    stack.pop_back();
    const int i = int(v / s0), j = int(v / s1 % n1), k = int(v % s1);
    if (i > 0) seed(v - s0);
    if (i < n0 - 1) seed(v + s0);
    if (j > 0) seed(v - s1);
    if (j < n1 - 1) seed(v + s1);
    if (k > 0) seed(v - 1);
    if (k < n2 - 1) seed(v + 1);
  }
  size_t turned = 0;
  const float inside = -static_cast<float>(band.halfWidth * band.voxelSize);
  for (size_t x = 0; x < band.ijk.size(); ++x) {
    if (!(band.values[x] > 0)) continue;
    const auto& v = band.ijk[x];
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && v[a] >= L.lo[a] && v[a] < L.lo[a] + L.n[a];
    if (!in || state[L.index(v[0], v[1], v[2])] == kReached) continue;
    band.values[x] = inside;
    ++turned;
  }
  return turned;
}

}  // namespace charmix
