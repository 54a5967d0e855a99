#include "render/render_mesh.h"

#include <cmath>
#include <filesystem>

#include "core/errors.h"
#include "core/texture.h"
#include "io/ply.h"
#include "render/level_set_mesh.h"

namespace charmix {

Bounds meshBounds(const RenderMesh& mesh) {
  Bounds b{{HUGE_VAL, HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
  for (const auto& p : mesh.positions) {
    Vec3 v{p[0], p[1], p[2]};
    b.lo = cwiseMin(b.lo, v);
    b.hi = cwiseMax(b.hi, v);
  }
  return b;
}

void validateMesh(const RenderMesh& mesh) {
  const std::string& file = mesh.source;
  if (mesh.triangles.empty()) throw InputError(file, "face", "mesh has no triangles");
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const auto& p = mesh.positions[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(file, "vertex[" + std::to_string(i) + "]",
                       "position is not finite (NaN or infinity)");
  }
  const int nv = static_cast<int>(mesh.positions.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || v >= nv)
        throw InputError(file, "face[" + std::to_string(f) + "]",
                         "vertex index " + std::to_string(v) + " out of range");
  if (!mesh.labels.empty() && mesh.labels.size() != mesh.positions.size())
    throw InputError(file, "labels", "one label per vertex expected");
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size())
    throw InputError(file, "colors", "one colour per vertex expected");
  Bounds b = meshBounds(mesh);
  if (!(length(b.hi - b.lo) > 0)) throw InputError(file, "vertex", "mesh has zero extent");
}

void computeNormals(RenderMesh& mesh) {
  std::vector<Vec3> acc(mesh.positions.size());
  auto at = [&](int i) {
    const auto& p = mesh.positions[i];
    return Vec3{p[0], p[1], p[2]};
  };
  for (const auto& t : mesh.triangles) {
    // The unnormalised cross product weights each face by its area.
    Vec3 n = cross(at(t[1]) - at(t[0]), at(t[2]) - at(t[0]));
    for (int v : t) acc[v] += n;
  }
  mesh.normals.resize(acc.size());
  for (size_t i = 0; i < acc.size(); ++i) {
    Vec3 n = normalize(acc[i]);
    mesh.normals[i] = {float(n.x), float(n.y), float(n.z)};
  }
}

RenderMesh loadRenderMesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!std::filesystem::exists(path)) throw InputError(path, "", "no such file");
  RenderMesh mesh;
  if (ext == ".vdb") {
    mesh = meshLevelSet(path);
  } else if (ext == ".ply") {
    PlyMesh ply = readPly(path);
    mesh.positions.reserve(ply.positions.size());
    for (const Vec3& p : ply.positions)
      mesh.positions.push_back({float(p.x), float(p.y), float(p.z)});
    mesh.triangles = std::move(ply.triangles);
    mesh.labels = std::move(ply.labels);
    mesh.colors.reserve(ply.colors.size());
    for (const auto& c : ply.colors) {
      const Vec3 l = srgb8ToLinear(c);
      mesh.colors.push_back({float(l.x), float(l.y), float(l.z)});
    }
  } else {
    throw UnsupportedError(path, "", "unknown input type '" + ext + "' (expected .vdb or .ply)");
  }
  mesh.source = path;
  validateMesh(mesh);
  computeNormals(mesh);
  return mesh;
}

}  // namespace charmix
