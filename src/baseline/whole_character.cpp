#include "baseline/whole_character.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <vector>

#include "core/base_colour.h"
#include "core/errors.h"
#include "core/texture.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "io/vdb_parts.h"
#include "segment/segment.h"
#include "voxelize/triangle_bvh.h"
#include "voxelize/voxelize.h"

namespace charmix {
namespace fs = std::filesystem;
namespace {

/// The body root: the root with the largest subtree (not an IK helper beside the body),
/// moved down past bones without geometry (a floor "master" bone) while the subtree below
/// still has some, so a floor bone and a hip bone normalise alike.
int bodyRoot(const Skeleton& sk) {
  const int n = sk.size();
  if (n == 0) return -1;
  std::vector<int> subtree(n, 1), geometry(n, 0);
  for (int i = n - 1; i >= 0; --i) {
    geometry[i] += sk.bones[i].partVertices;
    if (sk.bones[i].parent >= 0) {
      subtree[sk.bones[i].parent] += subtree[i];
      geometry[sk.bones[i].parent] += geometry[i];
    }
  }
  int ref = -1;
  for (int r : sk.roots())
    if (ref < 0 || subtree[r] > subtree[ref]) ref = r;
  while (ref >= 0 && geometry[ref] > 0 && sk.bones[ref].partVertices == 0 &&
         !sk.bones[ref].children.empty()) {
    int next = -1;
    for (int c : sk.bones[ref].children)
      if (next < 0 || subtree[c] > subtree[next]) next = c;
    if (geometry[next] == 0) break;
    ref = next;
  }
  return ref;
}

/// A folder removed with its contents when the loader is done.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() /
           ("charmix-baseline-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// World box of a part's stored region, for culling.
Box worldBox(const PartFieldSet::Part& p) {
  Box b;
  for (int c = 0; c < 8; ++c) {
    Vec3 l{c & 1 ? p.activeLocal.max.x : p.activeLocal.min.x,
           c & 2 ? p.activeLocal.max.y : p.activeLocal.min.y,
           c & 4 ? p.activeLocal.max.z : p.activeLocal.min.z};
    b.extend(p.head + p.frame * l);
  }
  return b;
}

double distanceToBox(const Box& b, Vec3 p) {
  return length(p - cwiseMax(b.min, cwiseMin(p, b.max)));
}

}  // namespace

struct WholeCharacter::Impl {
  PartFieldSet parts;
  std::vector<Box> boxes;
  PlyMesh rest;                        // with colours, or none
  std::vector<Vec3> linear;            // rest's vertex colours, decoded
  std::unique_ptr<TriangleBvh> bvh;    // over rest, when it has colours
  explicit Impl(PartFieldSet p) : parts(std::move(p)) {
    for (const auto& part : parts.parts()) boxes.push_back(worldBox(part));
  }
};

WholeCharacter::WholeCharacter() = default;
WholeCharacter::WholeCharacter(WholeCharacter&&) noexcept = default;
WholeCharacter::~WholeCharacter() = default;
double WholeCharacter::voxelSize() const { return impl_->parts.info().voxelSize; }
bool WholeCharacter::hasColour() const { return impl_->bvh != nullptr; }

Vec3 WholeCharacter::colourAt(Vec3 world) const {
  const Impl& I = *impl_;
  if (!I.bvh) return {1, 1, 1};
  int tri = -1;
  I.bvh->distance(world, &tri);
  if (tri < 0) return {1, 1, 1};
  const auto& t = I.rest.triangles[tri];
  const Vec3 w = closestBarycentric(world, I.rest.positions[t[0]], I.rest.positions[t[1]], I.rest.positions[t[2]]);
  return I.linear[t[0]] * w.x + I.linear[t[1]] * w.y + I.linear[t[2]] * w.z;
}

WholeCharacter WholeCharacter::load(const std::string& input, int resolution) {
  std::error_code ec;
  if (!fs::exists(input, ec)) throw InputError(input, "", "cannot open: no such file or folder");
  std::unique_ptr<ScratchDir> scratch;
  std::string rigPath = input, partsPath;
  const std::string ext = fs::path(input).extension().string();
  if (fs::is_directory(input, ec)) {
    rigPath = (fs::path(input) / "rig.json").string();
    if (!fs::exists(rigPath, ec)) throw InputError(input, "rig.json", "not a segment output folder");
  } else if (ext == ".glb" || ext == ".gltf" || ext == ".obj") {
    scratch = std::make_unique<ScratchDir>();
    SegmentSettings ss;
    ss.input = input;
    ss.outputDir = scratch->path.string();
    ss.preview = false;
    rigPath = runSegment(ss).rigPath;
  } else if (ext != ".json") {
    throw InputError(input, "", "expected a character (.glb, .gltf, .obj) or a segment output");
  }
  RigFile rig = readRigJson(rigPath);
  partsPath = (fs::path(rigPath).parent_path() / "parts.vdb").string();
  if (!fs::exists(partsPath, ec)) {
    if (!scratch) scratch = std::make_unique<ScratchDir>();
    VoxelizeSettings vs;
    vs.rigPath = rigPath;
    vs.outputPath = (scratch->path / "parts.vdb").string();
    vs.resolution = resolution;
    runVoxelize(vs);
    partsPath = vs.outputPath;
  }
  WholeCharacter c;
  c.impl_ = std::make_unique<Impl>(PartFieldSet::read(partsPath));
  if (c.impl_->parts.parts().empty()) throw InputError(partsPath, "", "no part has geometry");
  if (rig.meshColours == "base") {
    // Colour is a finish, never a reason to fail: a rest mesh that does not read leaves
    // the baseline uncoloured, as before colours were read.
    try {
      PlyMesh rest = readPly(rigMeshPath(rigPath, rig));
      if (!rest.colors.empty() && rest.colors.size() == rest.positions.size() && !rest.triangles.empty()) {
        for (const auto& col : rest.colors) c.impl_->linear.push_back(srgb8ToLinear(col));
        c.impl_->bvh = std::make_unique<TriangleBvh>(rest.positions, rest.triangles);
        c.impl_->rest = std::move(rest);
      }
    } catch (const InputError&) {
    }
  }
  c.name_ = rig.name;
  c.bounds_ = rig.bounds;
  c.height_ = rig.height > 0 ? rig.height : 1;
  if (c.bounds_.empty()) throw InputError(rigPath, "bounds", "the rest mesh is empty");
  int r = bodyRoot(rig.skeleton);
  c.root_ = r >= 0 ? rig.skeleton.bones[r].head : c.bounds_.center();
  return c;
}

double WholeCharacter::value(Vec3 world) const {
  const PartFieldSet& parts = impl_->parts;
  double best = 1e30;
  for (size_t i = 0; i < impl_->boxes.size(); ++i) {
    // Outside its stored box a part reads more than background + the distance to the box
    // (vdb_parts.h), which bounds it from below by the distance to the world box.
    if (distanceToBox(impl_->boxes[i], world) >= best) continue;
    best = std::min(best, parts.sampleWorld(static_cast<int>(i), world));
  }
  return best;
}

}  // namespace charmix
