/// @file render_mesh.h
/// @brief The triangle mesh the renderer sees: single-precision world-space positions,
/// per-vertex shading normals and optional part labels, loaded from a `.ply` mesh or a
/// level-set `.vdb` (meshed at its zero crossing).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

struct RenderMesh {
  std::vector<std::array<float, 3>> positions;  ///< #V, world units (glTF: Y up)
  std::vector<std::array<float, 3>> normals;    ///< #V, unit, outward (see computeNormals)
  std::vector<std::array<int, 3>> triangles;    ///< #F, counter-clockwise seen from outside
  std::vector<int> labels;                      ///< #V part (bone) index, or empty
  std::vector<std::array<float, 3>> colors;     ///< #V linear RGB base colour, or empty
  std::string source;                           ///< the file it came from, for messages
};

/// World-space axis-aligned bounds of the vertices.
struct Bounds {
  Vec3 lo, hi;
  Vec3 centre() const { return (lo + hi) * 0.5; }
  double radius() const { return 0.5 * length(hi - lo); }  ///< bounding-sphere radius
};

Bounds meshBounds(const RenderMesh& mesh);

/// Loads a mesh by extension: `.ply` through readPly (keeps its `labels`), `.vdb` through
/// meshLevelSet. Validates the result (validateMesh) and computes normals.
/// @throws InputError naming the file and the field (vertex, face, grid).
RenderMesh loadRenderMesh(const std::string& path);

/// Rejects meshes a renderer cannot frame or trace: no triangles, non-finite positions,
/// out-of-range indices, labels of the wrong count, a degenerate (zero-size) extent.
/// @throws InputError naming `mesh.source` and the first bad element.
void validateMesh(const RenderMesh& mesh);

/// Area-weighted vertex normals over the triangles sharing each vertex index (meshes with
/// unshared vertices, like the low-poly fox, therefore stay flat-shaded, as authored).
void computeNormals(RenderMesh& mesh);

}  // namespace charmix
