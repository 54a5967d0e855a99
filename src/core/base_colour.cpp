#include "core/base_colour.h"

namespace charmix {

namespace {
Vec3 mul(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
}  // namespace

bool hasBaseColour(const RestMesh& m) {
  const size_t n = m.positions.size();
  return n > 0 && m.materials.size() == n && m.texcoords.size() == n && m.vertexColours.size() == n;
}

Vec3 surfaceBaseColour(const Character& ch, const std::array<int, 3>& tri, Vec3 w) {
  const RestMesh& m = ch.mesh;
  if (!hasBaseColour(m)) return {1, 1, 1};
  Vec3 colour = m.vertexColours[tri[0]] * w.x + m.vertexColours[tri[1]] * w.y + m.vertexColours[tri[2]] * w.z;
  const int mat = m.materials[tri[0]];
  if (mat < 0 || mat >= static_cast<int>(ch.materials.size())) return colour;
  const BaseColourMaterial& bm = ch.materials[mat];
  colour = mul(colour, bm.factor);
  if (bm.texture >= 0 && bm.texture < static_cast<int>(ch.textures.size())) {
    double u = 0, v = 0;
    for (int k = 0; k < 3; ++k) {
      u += m.texcoords[tri[k]][0] * w[k];
      v += m.texcoords[tri[k]][1] * w[k];
    }
    colour = mul(colour, sampleTexture(ch.textures[bm.texture], u, v));
  }
  return colour;
}

void computeVertexBaseColours(Character& ch) {
  RestMesh& m = ch.mesh;
  m.baseColours.assign(m.positions.size(), Vec3{1, 1, 1});
  if (!hasBaseColour(m)) return;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const int i = static_cast<int>(v);
    m.baseColours[v] = surfaceBaseColour(ch, {i, i, i}, Vec3{1, 0, 0});
  }
}

Vec3 closestBarycentric(Vec3 q, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = q - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = q - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double s = d1 / (d1 - d3);
    return {1 - s, s, 0};
  }
  const Vec3 cp = q - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double s = d2 / (d2 - d6);
    return {1 - s, 0, s};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double s = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - s, s};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) return {1, 0, 0};  // a degenerate triangle: its first corner
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

}  // namespace charmix
