/// @file test_meshes.h
/// @brief Procedural render meshes whose silhouettes, depths and normals are known.
#pragma once

#include <cmath>

#include "render/render_mesh.h"

namespace charmix::testing {

/// A UV sphere of `radius` around `centre` (world units), `rings` x `segments` quads,
/// counter-clockwise seen from outside, normals computed.
inline RenderMesh uvSphere(Vec3 centre, double radius, int rings = 48, int segments = 96) {
  RenderMesh m;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      double th = pi * i / rings, ph = 2 * pi * j / segments;
      Vec3 p = centre + Vec3{std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)} * radius;
      m.positions.push_back({float(p.x), float(p.y), float(p.z)});
    }
  auto at = [&](int i, int j) { return i * segments + (j % segments); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      int a = at(i, j), b = at(i, j + 1), c = at(i + 1, j), d = at(i + 1, j + 1);
      if (i > 0) m.triangles.push_back({a, b, c});
      if (i + 1 < rings) m.triangles.push_back({b, d, c});
    }
  m.source = "uv-sphere";
  computeNormals(m);
  return m;
}

/// An axis-aligned square in the plane z = `z`, facing +z, split into `labels` vertical
/// strips (each strip its own two triangles and label 0, 1, ...), spanning [-h, h]^2.
inline RenderMesh labelledStrips(double h, double z, int labels) {
  RenderMesh m;
  for (int s = 0; s < labels; ++s) {
    double x0 = -h + 2 * h * s / labels, x1 = -h + 2 * h * (s + 1) / labels;
    int base = int(m.positions.size());
    m.positions.push_back({float(x0), float(-h), float(z)});
    m.positions.push_back({float(x1), float(-h), float(z)});
    m.positions.push_back({float(x1), float(h), float(z)});
    m.positions.push_back({float(x0), float(h), float(z)});
    for (int k = 0; k < 4; ++k) m.labels.push_back(s);
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  m.source = "strips";
  computeNormals(m);
  return m;
}

}  // namespace charmix::testing
