#include "correspond/correspondence_image.h"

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

View threeQuarterView() {
  // From front-left and a little above, so quadrupeds' legs and bipeds' arms both show.
  View v;
  v.toward = normalize(Vec3{0.75, 0.3, 0.6});
  v.right = normalize(cross(Vec3{0, 1, 0}, v.toward));
  v.up = cross(v.toward, v.right);
  return v;
}

struct Panel {
  const View& view;
  Vec3 center;
  double scale;  // pixels per world unit
  int size, x0;
  void project(Vec3 p, double* px, double* py, double* depth) const {
    *px = x0 + size * 0.5 + (dot(p, view.right) - center.x) * scale;
    *py = size * 0.5 - (dot(p, view.up) - center.y) * scale;
    *depth = dot(p, view.toward);
  }
};

void setPixel(Rgb8Image& img, int x, int y, std::array<uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  uint8_t* d = &img.pixels[(size_t(y) * img.width + x) * 3];
  d[0] = c[0];
  d[1] = c[1];
  d[2] = c[2];
}

void drawLine(Rgb8Image& img, double x0, double y0, double x1, double y1, int radius,
              std::array<uint8_t, 3> c) {
  int steps = int(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
  for (int i = 0; i <= steps; ++i) {
    double t = double(i) / steps;
    int x = int(std::lround(x0 + (x1 - x0) * t)), y = int(std::lround(y0 + (y1 - y0) * t));
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx)
        if (dx * dx + dy * dy <= radius * radius) setPixel(img, x + dx, y + dy, c);
  }
}

void drawCharacter(const ImageCharacter& ch, const View& view, int size, int x0,
                   Rgb8Image& img) {
  const PlyMesh& m = *ch.mesh;
  const Skeleton& sk = *ch.skeleton;
  Box box;
  for (const Vec3& p : m.positions) box.extend(Vec3{dot(p, view.right), dot(p, view.up), 0});
  for (const Bone& b : sk.bones)
    for (Vec3 p : {b.head, b.tail}) box.extend(Vec3{dot(p, view.right), dot(p, view.up), 0});
  if (box.empty()) return;
  double span = std::max(box.extents().x, box.extents().y) * 1.1;
  if (span <= 0) return;
  Panel panel{view, box.center(), size / span, size, x0};
  auto colorOf = [&](int bone) {
    int c = bone >= 0 && bone < int(ch.boneColor.size()) ? ch.boneColor[bone] : -1;
    return partColor(c);
  };
  std::vector<double> zbuf(size_t(size) * size, -std::numeric_limits<double>::infinity());
  const Vec3 light = normalize(view.toward * 0.8 + view.up * 0.5 + view.right * 0.3);
  for (const auto& t : m.triangles) {
    Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    double shade = 0.35 + 0.65 * std::abs(dot(normalize(cross(b - a, c - a)), light));
    int label = m.labels.empty() ? -1 : m.labels[t[0]];
    auto col = colorOf(label);
    double X[3], Y[3], Z[3];
    panel.project(a, &X[0], &Y[0], &Z[0]);
    panel.project(b, &X[1], &Y[1], &Z[1]);
    panel.project(c, &X[2], &Y[2], &Z[2]);
    rasterizeTriangle(X, Y, Z, x0, x0 + size - 1, 0, size - 1, [&](int px, int py, double z) {
      double& zb = zbuf[size_t(py) * size + (px - x0)];
      if (z <= zb) return;
      zb = z;
      std::array<uint8_t, 3> shaded;
      for (int k = 0; k < 3; ++k) shaded[k] = uint8_t(std::min(255.0, col[k] * shade));
      setPixel(img, px, py, shaded);
    });
  }
  // Skeleton on top: a dark outline, then the pair colour, then a white joint dot.
  for (const Bone& b : sk.bones) {
    double hx, hy, hz, tx, ty, tz;
    panel.project(b.head, &hx, &hy, &hz);
    panel.project(b.tail, &tx, &ty, &tz);
    drawLine(img, hx, hy, tx, ty, 3, {20, 20, 20});
  }
  for (int i = 0; i < sk.size(); ++i) {
    double hx, hy, hz, tx, ty, tz;
    panel.project(sk.bones[i].head, &hx, &hy, &hz);
    panel.project(sk.bones[i].tail, &tx, &ty, &tz);
    drawLine(img, hx, hy, tx, ty, 1, colorOf(i));
    drawLine(img, hx, hy, hx, hy, 2, {255, 255, 255});
  }
}

}  // namespace

Rgb8Image drawCorrespondence(const ImageCharacter& source, const ImageCharacter& target,
                             int panel) {
  Rgb8Image img;
  img.width = panel * 2;
  img.height = panel;
  img.pixels.assign(size_t(img.width) * img.height * 3, 255);
  View view = threeQuarterView();
  drawCharacter(source, view, panel, 0, img);
  drawCharacter(target, view, panel, panel, img);
  for (int y = 0; y < panel; ++y) setPixel(img, panel, y, {160, 160, 160});  // divider
  return img;
}

}  // namespace charmix
