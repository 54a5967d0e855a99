#include "blend/deformed_parts.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>

#include "core/errors.h"
#include "core/pose.h"
#include "io/character_reader.h"
#include "io/rig_json.h"
#include "voxelize/part_mesh.h"
#include "voxelize/voxelize.h"
#include "voxelize/whole_solid.h"

namespace charmix {
namespace {

constexpr int kMaxCenters = 96;     // RBF centres per part
constexpr double kLatticeVoxels = 3;  // advection lattice spacing, in part voxels
constexpr int kMaxLattice = 64;     // lattice points per axis at most

double cube(double r) { return r * r * r; }

/// Solves A x = b for three right-hand sides by Gaussian elimination with partial pivoting
/// (A is n x n, row-major, overwritten). A pivot below `eps` leaves its unknown at 0, which
/// is what a degenerate (flat or collinear) set of centres calls for in the affine term.
std::vector<Vec3> solve(std::vector<double>& A, std::vector<Vec3>& b, int n, double eps) {
  std::vector<int> pivotOf(n, -1);
  std::vector<uint8_t> used(n, 0);
  for (int col = 0; col < n; ++col) {
    int best = -1;
    double bestAbs = eps;
    for (int r = 0; r < n; ++r)
      if (!used[r] && std::abs(A[size_t(r) * n + col]) > bestAbs) best = r, bestAbs = std::abs(A[size_t(r) * n + col]);
    if (best < 0) continue;
    used[best] = 1;
    pivotOf[col] = best;
    const double inv = 1.0 / A[size_t(best) * n + col];
    for (int r = 0; r < n; ++r) {
      if (r == best) continue;
      const double f = A[size_t(r) * n + col] * inv;
      if (f == 0) continue;
      for (int c = col; c < n; ++c) A[size_t(r) * n + c] -= f * A[size_t(best) * n + c];
      b[r] -= b[best] * f;
    }
  }
  std::vector<Vec3> x(n, Vec3{});
  for (int col = 0; col < n; ++col)
    if (pivotOf[col] >= 0) x[col] = b[pivotOf[col]] / A[size_t(pivotOf[col]) * n + col];
  return x;
}

/// The displacement field of one part: RBF fit, then a lattice for fast reads.
struct Advection {
  bool identity = true;
  Vec3 origin;  // bone-local position of lattice point (0,0,0)
  double spacing = 1;
  std::array<int, 3> dim{0, 0, 0};
  std::vector<Vec3> table;

  Vec3 at(Vec3 p) const {
    if (identity) return p;
    double f[3];
    int i0[3];
    for (int a = 0; a < 3; ++a) {
      double u = std::clamp((p[a] - origin[a]) / spacing, 0.0, double(dim[a] - 1));
      i0[a] = std::min(static_cast<int>(u), dim[a] - 2);
      f[a] = u - i0[a];
    }
    Vec3 d{};
    for (int c = 0; c < 8; ++c) {
      int i = i0[0] + (c & 1), j = i0[1] + (c >> 1 & 1), k = i0[2] + (c >> 2 & 1);
      double w = (c & 1 ? f[0] : 1 - f[0]) * (c & 2 ? f[1] : 1 - f[1]) * (c & 4 ? f[2] : 1 - f[2]);
      d += table[(size_t(i) * dim[1] + j) * dim[2] + k] * w;
    }
    return p + d;
  }
};

/// Fits the displacement `rest - deformed` at the deformed positions and tabulates it over
/// `box` (bone-local; it should hold the deformed patch and the reach of the queries).
Advection fitAdvection(const std::vector<Vec3>& deformed, const std::vector<Vec3>& rest, Box box,
                       double voxel) {
  Advection adv;
  Box db;
  double largest = 0;
  for (size_t i = 0; i < deformed.size(); ++i) {
    db.extend(deformed[i]);
    largest = std::max(largest, length(rest[i] - deformed[i]));
  }
  if (deformed.empty() || largest < 1e-3 * voxel) return adv;  // moves rigidly
  // Centres: the mean of the vertices in each cell of a grid over the deformed patch,
  // coarsened until at most kMaxCenters cells are occupied.
  const Vec3 ext = db.extents();
  const double scale = std::max({ext.x, ext.y, ext.z, voxel});
  std::vector<Vec3> cp, cd;
  for (int cells = 8;; cells = std::max(1, cells - 1)) {
    const double cell = scale / cells * (1 + 1e-9);
    std::map<std::array<int, 3>, std::pair<int, std::pair<Vec3, Vec3>>> bins;
    for (size_t i = 0; i < deformed.size(); ++i) {
      Vec3 q = (deformed[i] - db.min) / cell;
      auto& e = bins[{int(q.x), int(q.y), int(q.z)}];
      e.first += 1;
      e.second.first += deformed[i];
      e.second.second += rest[i] - deformed[i];
    }
    if (static_cast<int>(bins.size()) <= kMaxCenters || cells == 1) {
      for (const auto& [key, e] : bins) {
        cp.push_back(e.second.first / e.first);
        cd.push_back(e.second.second / e.first);
      }
      break;
    }
  }
  // Normalised coordinates keep the system well scaled.
  const int m = static_cast<int>(cp.size()), n = m + 4;
  auto norm = [&](Vec3 p) { return (p - db.min) / scale; };
  std::vector<Vec3> cn(m);  // the centres, normalised once (the lattice reads each per point)
  for (int i = 0; i < m; ++i) cn[i] = norm(cp[i]);
  std::vector<double> A(size_t(n) * n, 0.0);
  std::vector<Vec3> b(n, Vec3{});
  for (int i = 0; i < m; ++i) {
    Vec3 pi = cn[i];
    for (int j = 0; j < m; ++j) A[size_t(i) * n + j] = cube(length(pi - cn[j]));
    A[size_t(i) * n + i] += 1e-8;  // a whisper of smoothing against near-duplicate centres
    const double poly[4] = {1, pi.x, pi.y, pi.z};
    for (int c = 0; c < 4; ++c) A[size_t(i) * n + m + c] = A[size_t(m + c) * n + i] = poly[c];
    b[i] = cd[i];
  }
  std::vector<Vec3> w = solve(A, b, n, 1e-12);

  double spacing = kLatticeVoxels * voxel;
  const Vec3 be = box.extents();
  spacing = std::max({spacing, be.x / (kMaxLattice - 1), be.y / (kMaxLattice - 1), be.z / (kMaxLattice - 1)});
  adv.identity = false;
  adv.spacing = spacing;
  adv.origin = box.min;
  for (int a = 0; a < 3; ++a) adv.dim[a] = std::max(2, static_cast<int>(std::ceil(be[a] / spacing)) + 1);
  adv.table.resize(size_t(adv.dim[0]) * adv.dim[1] * adv.dim[2]);
  tbb::parallel_for(0, adv.dim[0], [&](int i) {
    for (int j = 0; j < adv.dim[1]; ++j)
      for (int k = 0; k < adv.dim[2]; ++k) {
        Vec3 p = norm(box.min + Vec3{double(i), double(j), double(k)} * spacing);
        Vec3 d = w[m] + w[m + 1] * p.x + w[m + 2] * p.y + w[m + 3] * p.z;
        for (int c = 0; c < m; ++c) d += w[c] * cube(length(p - cn[c]));
        adv.table[(size_t(i) * adv.dim[1] + j) * adv.dim[2] + k] = d;
      }
  });
  return adv;
}

}  // namespace

struct DeformedCharacter::Impl {
  RigFile rig;
  Character character;
  const PartFieldSet& rest;
  double pad = 0;  // voxels
  std::vector<Vec3> skinned;          // world, posed
  std::vector<Mat4> posedToLocal;     // per bone: posed world -> bone-local
  std::vector<int> partBone;          // rest part -> bone index
  std::vector<std::vector<int>> patch;  // per rest part: vertices of its patch
  std::vector<Box> deformedBox;       // per rest part, bone-local
  std::vector<Advection> advection;   // per rest part, after prepareAdvection()
  Impl(RigFile r, Character c, const PartFieldSet& p) : rig(std::move(r)), character(std::move(c)), rest(p) {}
};

DeformedCharacter::~DeformedCharacter() = default;

DeformedCharacter::DeformedCharacter(const std::string& rigPath, const std::vector<Mat4>& posed,
                                     const PartFieldSet& rest, double padVoxels) {
  RigFile rig = readRigJson(rigPath);
  Character ch = loadCharacter(rig.source.file);
  if (ch.source.sha256 != rig.source.sha256)
    throw InputError(rig.source.file, "", "changed since it was segmented (hash differs)");
  if (ch.mesh.positions.size() != rig.labels.size())
    throw InputError(rigPath, "labels", "does not match the mesh of " + rig.source.file);
  if (posed.size() != rig.skeleton.bones.size())
    throw InputError(rigPath, "bones", "the pose has " + std::to_string(posed.size()) +
                                           " bones for this rig's " + std::to_string(rig.skeleton.size()));
  impl_ = std::make_unique<Impl>(std::move(rig), std::move(ch), rest);
  Impl& I = *impl_;
  I.pad = padVoxels;
  I.skinned = skinMesh(I.character, posed);
  for (const Mat4& p : posed) I.posedToLocal.push_back(inverseAffine(p));

  const int nb = I.rig.skeleton.size();
  std::vector<int> boneToPart(nb, -1);
  for (const PartFieldSet::Part& p : rest.parts()) {
    int b = I.rig.skeleton.find(p.bone);
    if (b < 0) throw InputError(rigPath, "bones", "has no bone '" + p.bone + "' named in its parts file");
    boneToPart[b] = static_cast<int>(I.partBone.size());
    I.partBone.push_back(b);
  }
  // Patches as the voxelize stage cuts them: a triangle belongs to every bone labelling
  // one of its vertices.
  I.patch.resize(I.partBone.size());
  for (const auto& t : I.character.mesh.triangles)
    for (int c = 0; c < 3; ++c) {
      int part = boneToPart[I.rig.labels[t[c]]];
      if (part < 0) continue;
      if (c > 0 && I.rig.labels[t[c]] == I.rig.labels[t[0]]) continue;
      if (c > 1 && I.rig.labels[t[c]] == I.rig.labels[t[1]]) continue;
      for (int v : t) I.patch[part].push_back(v);
    }
  I.deformedBox.resize(I.partBone.size());
  for (size_t part = 0; part < I.patch.size(); ++part) {
    auto& vs = I.patch[part];
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    // Like the rest part box, of the part's own vertices (not the ring of neighbours its
    // patch borrows): in rest pose the two boxes are the same.
    const int b = I.partBone[part];
    for (int v : vs)
      if (I.rig.labels[v] == b) I.deformedBox[part].extend(transformPoint(I.posedToLocal[b], I.skinned[v]));
  }
}

const Box& DeformedCharacter::deformedBox(int part) const { return impl_->deformedBox[part]; }

PartFieldSet DeformedCharacter::revoxelize(double overlap) const {
  const Impl& I = *impl_;
  const Skeleton& sk = I.rig.skeleton;
  Vec3 ext = I.rig.bounds.extents();
  std::vector<PartMesh> meshes = buildPartMeshes(I.skinned, I.character.mesh.triangles, I.rig.labels,
                                                 sk.size(), 1e-6 * std::max({ext.x, ext.y, ext.z}));
  std::vector<PartBand> bands(I.partBone.size());
  VoxelizeSettings vs;
  // The blend reads a part no farther from its surface than the padding it asked for (a
  // coarse cell's reach and the band); beyond it, a part's background plus the distance
  // to its stored region is still a lower bound, which is all the culling needs. The
  // rest parts' extension (up to 32 voxels) would be most of the cost here.
  vs.minExtension = vs.maxExtension =
      std::max(static_cast<int>(std::ceil(I.pad)), static_cast<int>(std::ceil(overlap)) + vs.exactBand);
  const double h = I.rest.info().voxelSize;
  // The posed character's own solid: each part grows into its neighbours within it
  // (whole_solid.h), so the parts add up to the skinned character.
  const WholeSolid whole(I.skinned, I.character.mesh.triangles, h, std::max(overlap, 0.0) + vs.exactBand);
  tbb::parallel_for(size_t(0), I.partBone.size(), [&](size_t part) {
    const int b = I.partBone[part];
    PartMesh mesh = meshes[b];
    // Posed world -> this bone's rest world: R_b P_b^-1.
    const Bone& bone = sk.bones[b];
    for (Vec3& p : mesh.positions) p = bone.head + bone.frame * transformPoint(I.posedToLocal[b], p);
    bands[part] = voxelizePartMesh(bone, b, mesh, I.rest.parts()[part].voxelSize, vs);
    if (overlap >= 0)
      growWithinWhole(bands[part], whole, inverseAffine(I.posedToLocal[b]), overlap * bands[part].voxelSize);
  });
  return PartFieldSet::fromBands(bands, I.rest.info());
}

void DeformedCharacter::prepareAdvection() {
  Impl& I = *impl_;
  if (!I.advection.empty()) return;
  I.advection.resize(I.partBone.size());
  tbb::parallel_for(size_t(0), I.partBone.size(), [&](size_t part) {
    const int b = I.partBone[part];
    const Bone& bone = I.rig.skeleton.bones[b];
    const Mat3 toLocal = transpose(bone.frame);
    std::vector<Vec3> deformed, rest;
    for (int v : I.patch[part]) {
      deformed.push_back(transformPoint(I.posedToLocal[b], I.skinned[v]));
      rest.push_back(toLocal * (I.character.mesh.positions[v] - bone.head));
    }
    Box box = I.rest.parts()[part].part;
    for (const Vec3& p : deformed) box.extend(p);
    const double pad = I.pad * I.rest.parts()[part].voxelSize;
    if (!box.empty()) {
      box.min -= Vec3{pad, pad, pad};
      box.max += Vec3{pad, pad, pad};
    }
    I.advection[part] = fitAdvection(deformed, rest, box, I.rest.parts()[part].voxelSize);
  });
}

Vec3 DeformedCharacter::advect(int part, Vec3 local) const { return impl_->advection[part].at(local); }

}  // namespace charmix
