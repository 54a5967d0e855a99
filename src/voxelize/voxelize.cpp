#include "voxelize/voxelize.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <memory>

#include "core/errors.h"
#include "core/voxel_budget.h"
#include "io/file_bytes.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "io/vdb_parts.h"
#include "voxelize/part_mesh.h"
#include "voxelize/triangle_bvh.h"

namespace charmix {

/// The dense block of voxels about one part, bone-local index space (doubles, so that a
/// hostile size is measured before anything is allocated or cast).
struct PartBlock {
  int extension = 0;  ///< voxels of eikonal extension
  double lo[3], dim[3];
  double voxels() const { return dim[0] * dim[1] * dim[2]; }
};

PartBlock partBlock(const Bone& bone, const PartMesh& mesh, double h, const VoxelizeSettings& s) {
  const Mat3 toLocal = transpose(bone.frame);
  Box idx;
  for (const Vec3& p : mesh.positions) idx.extend(toLocal * (p - bone.head) / h);
  double extentVoxels = std::max({idx.extents().x, idx.extents().y, idx.extents().z});
  PartBlock b;
  b.extension = static_cast<int>(
      std::clamp(std::round(0.25 * extentVoxels), double(s.minExtension), double(s.maxExtension)));
  const int pad = s.exactBand + b.extension + 1;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::floor(idx.min[a]) - pad;
    b.dim[a] = std::ceil(idx.max[a]) + pad - b.lo[a] + 1;
  }
  return b;
}

/// The field of one part on a dense block of voxels around it.
///
/// 1. Exact band: voxels within `exactBand` voxels of the closed part surface get their
///    BVH distance, signed by the generalised winding number (once per set of voxels that
///    provably share a side, see below).
/// 2. Extension: layer by layer outward from the band (26-neighbourhood), a voxel takes
///    the exact distance to the nearest of its known neighbours' nearest triangles, and
///    their sign (a voxel outside the band cannot be on the other side of the surface
///    from its neighbour without the band between them). This closest-feature
///    propagation is exact except where the nearest triangle lies beyond every
///    neighbour's nearest one, which at these distances is rare and errs by little.
PartBand voxelizePartMesh(const Bone& bone, int boneIndex, const PartMesh& mesh, double h,
                          const VoxelizeSettings& s) {
  PartBand out;
  out.bone = bone.name;
  out.boneIndex = boneIndex;
  out.head = bone.head;
  out.frame = bone.frame;
  out.voxelSize = h;
  out.part = bone.part;
  out.exactBand = s.exactBand;

  const Mat3 toLocal = transpose(bone.frame);
  const PartBlock block = partBlock(bone, mesh, h, s);
  out.extension = block.extension;
  int lo[3], dim[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(block.lo[a]);
    dim[a] = static_cast<int>(block.dim[a]);
  }
  out.indexOrigin = {lo[0], lo[1], lo[2]};
  const size_t total = size_t(dim[0]) * dim[1] * dim[2];
  auto at = [&](int i, int j, int k) { return (size_t(i) * dim[1] + j) * dim[2] + k; };
  auto world = [&](int i, int j, int k) {
    return bone.head + bone.frame * (Vec3{double(i + lo[0]), double(j + lo[1]), double(k + lo[2])} * h);
  };
  auto coords = [&](size_t c) {
    return std::array<int, 3>{int(c / (size_t(dim[1]) * dim[2])), int(c / dim[2] % dim[1]), int(c % dim[2])};
  };
  // --- 1. exact band, by rasterising each triangle into the voxels within the band of
  // it (in voxel units, bone-local): a voxel within the band of the surface is within it
  // of its nearest triangle, so the minimum over the triangles that reach it is exact.
  // Slabs of the block run in parallel, each over the triangles that reach it, in index
  // order, so ties go to the lowest triangle index whatever the thread count.
  struct LocalTriangle {
    Vec3 v[3];
    int a0[3], a1[3];  // voxel range it reaches
  };
  const double bandVox = s.exactBand;
  std::vector<LocalTriangle> local(mesh.triangles.size());
  constexpr int kSlab = 4;  // i-planes per parallel slab
  const int slabs = (dim[0] + kSlab - 1) / kSlab;
  std::vector<std::vector<int>> slabTriangles(slabs);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    LocalTriangle& L = local[t];
    Box tb;
    for (int k = 0; k < 3; ++k) {
      L.v[k] = toLocal * (mesh.positions[mesh.triangles[t][k]] - bone.head) / h -
               Vec3{double(lo[0]), double(lo[1]), double(lo[2])};
      tb.extend(L.v[k]);
    }
    for (int a = 0; a < 3; ++a) {
      L.a0[a] = std::max(0, static_cast<int>(std::floor(tb.min[a] - bandVox)));
      L.a1[a] = std::min(dim[a] - 1, static_cast<int>(std::ceil(tb.max[a] + bandVox)));
    }
    if (L.a0[0] > L.a1[0] || L.a0[1] > L.a1[1] || L.a0[2] > L.a1[2]) continue;
    for (int sl = L.a0[0] / kSlab; sl <= L.a1[0] / kSlab; ++sl) slabTriangles[sl].push_back(static_cast<int>(t));
  }
  // `known` holds a bit per voxel whose nearest triangle is known (rows of k, 64 voxels
  // a word); distances and triangles are read only there, so they are left uninitialised
  // and their pages are touched only where a voxel is reached (on this kind of machine
  // every page first touched costs a fault; filling the block first was a fifth of the
  // stage's time).
  const int words = (dim[2] + 63) / 64;  // per row of k
  const size_t rows = size_t(dim[0]) * dim[1];
  std::vector<uint64_t> known(rows * words, 0);
  auto knownWord = [&](int i, int j, int k) -> uint64_t& {
    return known[(size_t(i) * dim[1] + j) * words + (k >> 6)];
  };
  // Unsigned distances until the signs are known, then signed: the part's values.
  LargeBuffer<float> dist(total);
  // -3: reached by the extension, no triangle found (degenerate triangles only).
  LargeBuffer<int> nearestTri(total);
  // The sign step's BVH is built while the band is rasterised.
  std::unique_ptr<TriangleBvh> bvh;
  tbb::parallel_invoke(
      [&] { bvh = std::make_unique<TriangleBvh>(mesh.positions, mesh.triangles); },
      [&] {
        tbb::parallel_for(0, slabs, [&](int sl) {
          const int i0 = sl * kSlab, i1 = std::min(dim[0] - 1, i0 + kSlab - 1);
          const double band2 = bandVox * bandVox;
          for (int t : slabTriangles[sl]) {
            const LocalTriangle& L = local[t];
            // Only voxels near the triangle's plane (a large slanted triangle's box is mostly
            // far from it).
            Vec3 n = cross(L.v[1] - L.v[0], L.v[2] - L.v[0]);
            const double nl = length(n);
            n = nl > 0 ? n / nl : Vec3{};
            const double slab = nl > 0 ? bandVox + 1e-9 : 1e300;
            const double offset = dot(L.v[0], n);
            for (int i = std::max(i0, L.a0[0]); i <= std::min(i1, L.a1[0]); ++i)
              for (int j = L.a0[1]; j <= L.a1[1]; ++j) {
                // The k interval of the row within the plane's slab, widened by a voxel (the
                // test below stays exact): n.z k lies within slab of offset - n.x i - n.y j.
                double ka = L.a0[2], kb = L.a1[2];
                if (std::abs(n.z) > 1e-3) {
                  const double c = offset - n.x * i - n.y * j;
                  double lo = (c - slab) / n.z, hi = (c + slab) / n.z;
                  if (lo > hi) std::swap(lo, hi);
                  ka = std::max(ka, std::floor(lo) - 1), kb = std::min(kb, std::ceil(hi) + 1);
                  if (!(ka <= kb)) continue;  // both now within the box when not empty
                }
                for (int k = static_cast<int>(ka); k <= static_cast<int>(kb); ++k) {
                  const Vec3 q{double(i), double(j), double(k)};
                  if (std::abs(dot(q - L.v[0], n)) > slab) continue;
                  const double d2 = pointTriangleDistance2(q, L.v[0], L.v[1], L.v[2]);
                  if (d2 > band2) continue;
                  const size_t c = at(i, j, k);
                  const float u = static_cast<float>(std::sqrt(d2) * h);
                  uint64_t& w = knownWord(i, j, k);  // a row is one slab's alone
                  const uint64_t bit = uint64_t(1) << (k & 63);
                  if (!(w & bit) || u < dist[c]) {
                    w |= bit;
                    dist[c] = u;
                    nearestTri[c] = t;
                  }
                }
              }
          }
        });
      });
  // The band's voxels in index order, numbered through each mask word's count of the
  // ones before it (a per-voxel number array would be another 4 bytes a block voxel).
  std::vector<uint32_t> wordStart(rows * words);
  std::vector<size_t> inBand;
  for (size_t w = 0; w < rows * words; ++w) {
    wordStart[w] = static_cast<uint32_t>(inBand.size());
    for (uint64_t bits = known[w]; bits; bits &= bits - 1)
      inBand.push_back(w / words * dim[2] + (w % words) * 64 + __builtin_ctzll(bits));
  }
  auto slotOf = [&](int i, int j, int k) {
    const size_t w = (size_t(i) * dim[1] + j) * words + (k >> 6);
    return static_cast<int>(wordStart[w] + __builtin_popcountll(known[w] & ((uint64_t(1) << (k & 63)) - 1)));
  };

  // Signs. The segment between two voxels cannot cross the surface if it lies in either
  // one's surface-free ball (its distance exceeds the segment's length), so such voxels
  // share a sign: union them, and each connected set needs its sign only once. Sets are
  // checked rather than trusted: the winding number at up to kChecks of a set's voxels
  // must agree, else (a hole let the set reach both sides) every voxel gets its own.
  // (Joining voxels whose two balls together cover the segment, which is as sound on a
  // closed surface, leaves far fewer sets, but through a hole it let the KayKit
  // mannequin's toe sole pass its checks as outside: 92 voxels wrong.)
  std::vector<int> parent(inBand.size());
  for (size_t q = 0; q < parent.size(); ++q) parent[q] = static_cast<int>(q);
  auto root = [&](int q) {
    while (parent[q] != q) q = parent[q] = parent[parent[q]];
    return q;
  };
  const double margin = 1e-6 * h;
  // The segment's length (and margin) by its squared length in voxels, 1 to 3.
  const double reach[4] = {0, h + margin, h * std::sqrt(2.0) + margin, h * std::sqrt(3.0) + margin};
  for (size_t q = 0; q < inBand.size(); ++q) {
    const size_t c = inBand[q];
    const auto [i, j, k] = coords(c);
    const double dc = dist[c];
    // The 13 forward neighbours of the 26: each pair is looked at once.
    for (int di = 0; di <= 1; ++di)
      for (int dj = (di ? -1 : 0); dj <= 1; ++dj)
        for (int dk = (di || dj ? -1 : 1); dk <= 1; ++dk) {
          int a = i + di, b = j + dj, cc = k + dk;
          if (b < 0 || cc < 0 || a >= dim[0] || b >= dim[1] || cc >= dim[2]) continue;
          if (!(knownWord(a, b, cc) >> (cc & 63) & 1)) continue;
          const double len = reach[di * di + dj * dj + dk * dk];
          if (dc <= len && dist[at(a, b, cc)] <= len) continue;
          int ra = root(static_cast<int>(q)), rb = root(slotOf(a, b, cc));
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
  }
  std::vector<uint32_t>().swap(wordStart);
  std::vector<std::vector<int>> sets;
  {
    std::vector<int> setOf(inBand.size(), -1);
    for (size_t q = 0; q < inBand.size(); ++q) {
      int r = root(static_cast<int>(q));
      if (setOf[r] < 0) {
        setOf[r] = static_cast<int>(sets.size());
        sets.emplace_back();
      }
      sets[setOf[r]].push_back(static_cast<int>(q));
    }
  }
  constexpr size_t kChecks = 8;
  auto insideAt = [&](int q) {
    const auto [i, j, k] = coords(inBand[q]);
    return bvh->windingNumber(world(i, j, k)) >= 0.5;
  };
  tbb::parallel_for(size_t(0), sets.size(), [&](size_t si) {
    const std::vector<int>& set = sets[si];
    // The farthest voxel from the surface (the best-conditioned winding number) and
    // others spread through the set.
    int far = set[0];
    for (int q : set)
      if (dist[inBand[q]] > dist[inBand[far]]) far = q;
    const bool inside = insideAt(far);
    bool agree = true;
    const size_t checks = std::min(kChecks, set.size());
    for (size_t m = 1; m < checks && agree; ++m) agree = insideAt(set[m * set.size() / checks]) == inside;
    if (agree) {
      if (inside)
        for (int q : set) dist[inBand[q]] = -dist[inBand[q]];
    } else {
      tbb::parallel_for(size_t(0), set.size(), [&](size_t m) {
        if (insideAt(set[m])) dist[inBand[set[m]]] = -dist[inBand[set[m]]];
      });
    }
  });

  // --- 2. extension by closest-triangle propagation, a layer at a time. Layer l + 1 is
  // the unknown voxels among the 26 neighbours of the known ones (the band and layers up
  // to l), found for 64 voxels at a time by dilating a bit mask of the known voxels row by
  // row; each then takes its value from its known neighbours, in raster order.
  std::vector<uint64_t> fresh(rows * words, 0);
  int kLo[2] = {dim[0], dim[1]}, kHi[2] = {-1, -1};  // i and j range of the known voxels
  for (size_t c : inBand) {
    const auto [i, j, k] = coords(c);
    kLo[0] = std::min(kLo[0], i), kHi[0] = std::max(kHi[0], i);
    kLo[1] = std::min(kLo[1], j), kHi[1] = std::max(kHi[1], j);
  }
  std::vector<size_t>().swap(inBand);  // the band is done with
  std::atomic<bool> unfound{false};     // a voxel without a triangle (-3)
  for (int layer = 0; layer < out.extension && kHi[0] >= 0; ++layer) {
    // The block's padding (exactBand + extension + 1 about the mesh's box) keeps every
    // voxel the extension reaches, and its neighbours, inside the block; the ranges and
    // the mask below keep new voxels off the block's faces all the same.
    const int i0 = std::max(1, kLo[0] - 1), i1 = std::min(dim[0] - 2, kHi[0] + 1);
    const int j0 = std::max(1, kLo[1] - 1), j1 = std::min(dim[1] - 2, kHi[1] + 1);
    tbb::parallel_for(i0, i1 + 1, [&](int i) {
      for (int j = j0; j <= j1; ++j) {
        uint64_t* row = &fresh[(size_t(i) * dim[1] + j) * words];
        std::fill(row, row + words, 0);
        for (int di = -1; di <= 1; ++di)
          for (int dj = -1; dj <= 1; ++dj) {
            const uint64_t* src = &known[(size_t(i + di) * dim[1] + (j + dj)) * words];
            for (int w = 0; w < words; ++w) {
              const uint64_t lower = w > 0 ? src[w - 1] >> 63 : 0;
              const uint64_t upper = w + 1 < words ? src[w + 1] << 63 : 0;
              row[w] |= src[w] | src[w] << 1 | lower | src[w] >> 1 | upper;
            }
          }
        const uint64_t* mine = &known[(size_t(i) * dim[1] + j) * words];
        for (int w = 0; w < words; ++w) row[w] &= ~mine[w];
        row[0] &= ~uint64_t(1);                                         // k = 0
        row[(dim[2] - 1) >> 6] &= ~(uint64_t(1) << ((dim[2] - 1) & 63));  // k = last
        if (dim[2] % 64) row[words - 1] &= (uint64_t(1) << (dim[2] % 64)) - 1;
      }
    });
    // Each new voxel's value depends only on the known mask (not yet updated), so the
    // layer's voxels are written in place and in any order.
    tbb::parallel_for(i0, i1 + 1, [&](int i) {
      const int nj = dim[1], nk = dim[2];  // locals: the stores below may alias `dim`
      for (int j = j0; j <= j1; ++j) {
        const uint64_t* row = &fresh[(size_t(i) * nj + j) * words];
        // The nine neighbouring rows (di, dj in -1..1, di-major), shared by the row's voxels.
        const uint64_t* masks[9];
        const int* tris[9];
        const float* vals[9];
        for (int n = 0; n < 9; ++n) {
          const size_t r = size_t(i + n / 3 - 1) * nj + (j + n % 3 - 1);
          masks[n] = &known[r * words], tris[n] = &nearestTri[r * nk], vals[n] = &dist[r * nk];
        }
        for (int w = 0; w < words; ++w)
          for (uint64_t bits = row[w]; bits; bits &= bits - 1) {
            const int k = w * 64 + __builtin_ctzll(bits);
            const Vec3 q{double(i), double(j), double(k)};  // as the band: voxel units, bone-local
            double best = 1e300;
            int bestTri = -1, tried[26], ntried = 0;
            bool inside = false;
            // The row's known voxels among k - 1, k, k + 1 (k itself is not known: a new
            // voxel), as three bits; k + 1 is within the row (off its last voxel).
            const int k0 = k - 1, word = k0 >> 6, shift = k0 & 63;
            for (int n = 0; n < 9; ++n) {
              const uint64_t* mask = masks[n];
              uint64_t near = mask[word] >> shift;
              if (shift > 61) near |= mask[word + 1] << (64 - shift);
              for (near &= 7; near; near &= near - 1) {
                const int kk = k0 + __builtin_ctzll(near);
                const int t = tris[n][kk];
                if (t < 0) continue;
                inside = std::signbit(vals[n][kk]);  // the last such neighbour's side
                if (std::find(tried, tried + ntried, t) != tried + ntried) continue;
                tried[ntried++] = t;
                const LocalTriangle& L = local[t];
                const double d2 = pointTriangleDistance2(q, L.v[0], L.v[1], L.v[2]);
                if (d2 < best) best = d2, bestTri = t;
              }
            }
            const size_t x = (size_t(i) * nj + j) * nk + k;
            const float u = static_cast<float>(std::sqrt(best) * h);
            dist[x] = inside ? -u : u;
            nearestTri[x] = bestTri >= 0 ? bestTri : -3;  // none found: stays known, unstored
            if (bestTri < 0) unfound = true;
          }
      }
    });
    bool grew = false;
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const size_t r = (size_t(i) * dim[1] + j) * words;
        for (int w = 0; w < words; ++w)
          if (fresh[r + w]) {
            known[r + w] |= fresh[r + w];
            grew = true;
            kLo[0] = std::min(kLo[0], i), kHi[0] = std::max(kHi[0], i);
            kLo[1] = std::min(kLo[1], j), kHi[1] = std::max(kHi[1], j);
          }
      }
    if (!grew) break;
  }
  // The known voxels are the stored ones, but for those the extension found no triangle.
  if (unfound)
    tbb::parallel_for(size_t(0), rows, [&](size_t r) {
      for (int w = 0; w < words; ++w)
        for (uint64_t bits = known[r * words + w]; bits; bits &= bits - 1) {
          const int k = w * 64 + __builtin_ctzll(bits);
          if (nearestTri[r * dim[2] + k] < 0) known[r * words + w] &= ~(uint64_t(1) << (k & 63));
        }
    });
  out.dim = {dim[0], dim[1], dim[2]};
  out.values = std::move(dist);
  out.stored = std::move(known);
  return out;
}

VoxelizeResult runVoxelize(const VoxelizeSettings& s) {
  auto t0 = std::chrono::steady_clock::now();
  if (s.resolution < 32 || s.resolution > 512)
    throw ConfigError("--resolution: " + std::to_string(s.resolution) + " is outside [32, 512]");
  RigFile rig = readRigJson(s.rigPath);
  const std::string meshPath = rigMeshPath(s.rigPath, rig);
  PlyMesh ply = readPly(meshPath);
  if (static_cast<int>(ply.positions.size()) != rig.meshVertices)
    throw InputError(meshPath, "vertex", "has " + std::to_string(ply.positions.size()) +
                                             " vertices, rig.json says " +
                                             std::to_string(rig.meshVertices));
  checkReplaceable(s.outputPath, kPartsFormat, s.force);

  const Skeleton& sk = rig.skeleton;
  Vec3 ext = rig.bounds.extents();
  double largest = std::max({ext.x, ext.y, ext.z});
  if (!(largest > 0)) throw InputError(s.rigPath, "rest.bounds", "the rest mesh has no extent");
  const double h = largest / s.resolution;
  // Each part's index-to-world map is h times its bone's frame; OpenVDB refuses a map whose
  // determinant is under 3e-15 (ArithmeticError, "nearly singular"); the frames are
  // rotations (the rig reader checks), so a character that small is refused here.
  constexpr double kMinMapDeterminant = 1e-14;
  if (h * h * h < kMinMapDeterminant) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "the rest mesh's largest extent %.3g gives voxels of %.3g at --resolution %d, "
                  "smaller than the %.3g a level set's transform can hold (scale the character up)",
                  largest, h, s.resolution, std::cbrt(kMinMapDeterminant));
    throw InputError(s.rigPath, "rest.bounds", why);
  }

  std::vector<PartMesh> parts =
      buildPartMeshes(ply.positions, ply.triangles, rig.labels, sk.size(), 1e-6 * largest);

  VoxelizeResult res;
  res.voxelSize = h;
  PartsFileInfo info;
  info.rigName = rig.name;
  info.sourceSha256 = rig.source.sha256;
  info.resolution = s.resolution;
  info.voxelSize = h;
  std::vector<int> withGeometry;
  for (int b = 0; b < sk.size(); ++b) {
    if (parts[b].patchTriangles == 0 || !hasPartGeometry(sk.bones[b], rig.height)) {
      info.bonesWithoutGeometry.push_back(sk.bones[b].name);
    } else {
      withGeometry.push_back(b);
      res.cappedLoops += parts[b].boundaryLoops;
    }
  }
  // Every part's dense block may be alive at once (parts run in parallel).
  double denseVoxels = 0;
  std::vector<std::pair<double, int>> bySize;  // largest block first
  for (int b : withGeometry) {
    const double v = partBlock(sk.bones[b], parts[b], h, s).voxels();
    denseVoxels += v;
    bySize.push_back({-v, b});
  }
  checkVoxelBudget(denseVoxels, s.voxelBudget, s.rigPath, "--resolution");
  std::sort(bySize.begin(), bySize.end());
  PartGridWriter writer;
  // Parts in parallel, each also parallel inside (TBB nests without oversubscribing). The
  // largest part (a head, a torso) is most of the time: started first, the others fill
  // the other threads around it instead of leaving it to run alone at the end.
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, bySize.size(), 1),
      [&](const auto& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const int b = bySize[i].second;
          writer.add(voxelizePartMesh(sk.bones[b], b, parts[b], h, s));
        }
      },
      tbb::simple_partitioner());
  writer.write(s.outputPath, info);
  res.grids = static_cast<int>(withGeometry.size());
  res.partsWithoutGeometry = static_cast<int>(info.bonesWithoutGeometry.size());
  res.memoryBytes = writer.memoryBytes();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace charmix
