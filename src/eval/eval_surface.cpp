#include "eval/eval_surface.h"

#include <openvdb/openvdb.h>

#include "core/errors.h"
#include "io/ply.h"
#include "io/vdb_file_check.h"
#include "render/level_set_mesh.h"

namespace charmix {
namespace {

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The voxel size of the grid meshLevelSet picks (`surface`, else the first level set);
/// metadata only, so the tree is not read twice.
double levelSetVoxelSize(const std::string& path) {
  openvdb::initialize();
  checkVdbFile(path);
  openvdb::GridPtrVecPtr grids;
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);
    grids = file.readAllGridMetadata();
    file.close();
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot read as OpenVDB: ") + e.what());
  }
  openvdb::GridBase::Ptr pick;
  for (const auto& g : *grids)
    if (g->getName() == "surface") pick = g;
  if (!pick)
    for (const auto& g : *grids)
      if (g->getGridClass() == openvdb::GRID_LEVEL_SET) {
        pick = g;
        break;
      }
  if (!pick) throw InputError(path, "grid surface", "no level-set grid in the file");
  return pick->transform().voxelSize()[0];
}

}  // namespace

EvalSurface loadEvalSurface(const std::string& path) {
  EvalSurface s;
  s.file = path;
  if (endsWith(path, ".ply")) {
    PlyMesh m = readPly(path);
    s.positions = std::move(m.positions);
    s.triangles = std::move(m.triangles);
  } else if (endsWith(path, ".vdb")) {
    s.voxelSize = levelSetVoxelSize(path);
    RenderMesh m = meshLevelSet(path);
    s.positions.reserve(m.positions.size());
    for (const auto& p : m.positions) s.positions.push_back({p[0], p[1], p[2]});
    s.triangles = std::move(m.triangles);
  } else {
    throw InputError(path, "", "expected a .ply mesh or a .vdb level set");
  }
  if (s.triangles.empty()) throw InputError(path, "face", "no triangles");
  for (size_t i = 0; i < s.positions.size(); ++i)
    if (!isFinite(s.positions[i]))
      throw InputError(path, "vertex[" + std::to_string(i) + "]", "non-finite position");
  const int n = static_cast<int>(s.positions.size());
  for (size_t f = 0; f < s.triangles.size(); ++f)
    for (int k : s.triangles[f])
      if (k < 0 || k >= n)
        throw InputError(path, "face[" + std::to_string(f) + "]", "vertex index out of range");
  return s;
}

}  // namespace charmix
