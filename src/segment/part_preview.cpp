#include "segment/part_preview.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/palette.h"
#include "core/triangle_raster.h"

namespace charmix {
namespace {

struct View {
  Vec3 right, up, toward;  // toward the viewer
};

void rasterize(const Character& ch, const View& view, int size, int x0, Rgb8Image& img) {
  const RestMesh& m = ch.mesh;
  Box box;
  for (const Vec3& p : m.positions) box.extend(Vec3{dot(p, view.right), dot(p, view.up), 0});
  Vec3 e = box.extents();
  double span = std::max(e.x, e.y) * 1.08;
  if (span <= 0) return;
  Vec3 c = box.center();
  auto toPixel = [&](Vec3 p, double* px, double* py, double* depth) {
    *px = (dot(p, view.right) - c.x) / span * size + size * 0.5;
    *py = size * 0.5 - (dot(p, view.up) - c.y) / span * size;
    *depth = dot(p, view.toward);
  };
  std::vector<double> zbuf(size * size, -std::numeric_limits<double>::infinity());
  const Vec3 light = normalize(view.toward * 0.8 + view.up * 0.5 + view.right * 0.3);
  for (const auto& t : m.triangles) {
    Vec3 a = m.positions[t[0]], b = m.positions[t[1]], cc = m.positions[t[2]];
    Vec3 n = normalize(cross(b - a, cc - a));
    double shade = 0.35 + 0.65 * std::abs(dot(n, light));
    int label = m.labels.empty() ? -1 : m.labels[t[0]];
    if (!m.labels.empty() && m.labels[t[1]] == m.labels[t[2]]) label = m.labels[t[1]];
    auto col = partColor(label);
    double X[3], Y[3], Z[3];
    toPixel(a, &X[0], &Y[0], &Z[0]);
    toPixel(b, &X[1], &Y[1], &Z[1]);
    toPixel(cc, &X[2], &Y[2], &Z[2]);
    rasterizeTriangle(X, Y, Z, 0, size - 1, 0, size - 1, [&](int px, int py, double z) {
      double& zb = zbuf[py * size + px];
      if (z <= zb) return;
      zb = z;
      uint8_t* dst = &img.pixels[(py * img.width + x0 + px) * 3];
      for (int k = 0; k < 3; ++k) dst[k] = uint8_t(std::min(255.0, col[k] * shade));
    });
  }
}

}  // namespace

Rgb8Image renderPartPreview(const Character& ch, int size) {
  Rgb8Image img;
  img.width = 2 * size;
  img.height = size;
  img.pixels.assign(img.width * img.height * 3, 245);
  rasterize(ch, View{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, size, 0, img);     // front, from +Z
  rasterize(ch, View{{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}, size, size, img);  // side, from +X
  return img;
}

}  // namespace charmix
