/// @file ray_scene.h
/// @brief The door to Embree 3: a triangle mesh's BVH and batched ray queries. Embree's
/// headers stay in ray_scene.cpp; callers see plain structs.
#pragma once

#include <cstdint>
#include <memory>

#include "render/render_mesh.h"

namespace charmix {

/// One ray in world space: origin, direction (need not be unit; t is in its units), and
/// the parametric interval [tnear, tfar].
struct Ray {
  float org[3], dir[3];
  float tnear = 0, tfar = 0;
};

/// The nearest hit of a ray: prim < 0 when it missed; (u, v) barycentrics of vertices 1
/// and 2 of triangle `prim`.
struct Hit {
  float t = 0, u = 0, v = 0;
  int prim = -1;
};

class RayScene {
 public:
  /// Builds the BVH over `mesh` (which must outlive nothing: vertices are copied).
  /// @throws std::runtime_error when Embree fails (a bug or out of memory).
  explicit RayScene(const RenderMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Nearest hits of `count` rays, as one Embree stream; `coherent` hints that the rays
  /// start near each other with similar directions (primary rays of one pixel).
  void intersect(const Ray* rays, Hit* hits, int count, bool coherent) const;
  /// For each ray, whether anything lies in [tnear, tfar] (shadow and sky rays).
  void occluded(const Ray* rays, bool* blocked, int count) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace charmix
