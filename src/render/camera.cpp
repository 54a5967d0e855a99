#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace charmix {
namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double deg) { return deg * kPi / 180; }

Vec3 orbitDirection(double azimuthDeg, double elevationDeg) {
  double az = radians(azimuthDeg), el = radians(elevationDeg);
  return {std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
}

}  // namespace

ViewFrame viewFrame(const Camera& c) {
  ViewFrame f;
  f.forward = normalize(c.lookAt - c.position);
  f.right = normalize(cross(f.forward, c.up));
  // Looking straight along the up hint: fall back to +Z as "up" so the frame stays defined.
  if (length(f.right) == 0) f.right = normalize(cross(f.forward, Vec3{0, 0, 1}));
  f.up = cross(f.right, f.forward);
  return f;
}

Vec3 rayDirection(const Camera& c, int width, int height, double px, double py) {
  ViewFrame f = viewFrame(c);
  double tanY = std::tan(radians(c.fovY) / 2), tanX = tanY * width / height;
  double sx = (2 * px / width - 1) * tanX, sy = (1 - 2 * py / height) * tanY;
  return normalize(f.forward + f.right * sx + f.up * sy);
}

Mat4 worldToCamera(const Camera& c) {
  ViewFrame f = viewFrame(c);
  Mat4 m;  // rows are the camera axes; translation moves the camera to the origin
  const Vec3 axes[3] = {f.right, f.up, f.forward};
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) m.m[col][r] = axes[r][col];
    m.m[3][r] = -dot(axes[r], c.position);
  }
  return m;
}

Mat4 worldToNdc(const Camera& c, int width, int height) {
  double tanY = std::tan(radians(c.fovY) / 2), tanX = tanY * width / height;
  // x' = x / (2 tanX) + z / 2, y' = -y / (2 tanY) + z / 2, w = z: dividing by w maps the
  // image edges (x / z = +-tanX) to 0 and 1, with y flipped to point down.
  Mat4 p;
  p.m = {};
  p.m[0][0] = 0.5 / tanX;
  p.m[1][1] = -0.5 / tanY;
  p.m[2][0] = 0.5;
  p.m[2][1] = 0.5;
  p.m[2][2] = 1;
  p.m[2][3] = 1;
  p.m[3][3] = 0;
  return p * worldToCamera(c);
}

namespace {

// The smallest camera distance at which every point fits the image (see frameBounds).
template <class Points>
Camera fitPoints(const Bounds& b, const Points& forEachPoint, int width, int height, double fovY,
                 double azimuthDeg, double elevationDeg, double margin) {
  Camera cam;
  cam.fovY = fovY;
  cam.lookAt = b.centre();
  Vec3 dir = orbitDirection(azimuthDeg, elevationDeg);
  cam.position = cam.lookAt + dir;  // unit distance, only to get the view frame
  ViewFrame f = viewFrame(cam);
  double tanY = std::tan(radians(fovY) / 2), tanX = tanY * width / height;
  // A corner q (relative to the centre) at camera distance d projects inside the image when
  // |q.right| <= tanX (d + q.forward) and likewise vertically: solve for the smallest d.
  double d = 0;
  forEachPoint([&](Vec3 q) {
    q -= cam.lookAt;
    d = std::max(d, std::fabs(dot(q, f.right)) * margin / tanX - dot(q, f.forward));
    d = std::max(d, std::fabs(dot(q, f.up)) * margin / tanY - dot(q, f.forward));
  });
  // Never inside the box, even for an extreme margin or field of view.
  d = std::max(d, b.radius() * 1.01);
  cam.position = cam.lookAt + dir * d;
  return cam;
}

}  // namespace

Camera frameBounds(const Bounds& b, int width, int height, double fovY, double azimuthDeg,
                   double elevationDeg, double margin) {
  auto corners = [&](const auto& visit) {
    for (int i = 0; i < 8; ++i)
      visit(Vec3{(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z});
  };
  return fitPoints(b, corners, width, height, fovY, azimuthDeg, elevationDeg, margin);
}

Camera frameMesh(const RenderMesh& mesh, int width, int height, double fovY, double azimuthDeg,
                 double elevationDeg, double margin) {
  auto vertices = [&](const auto& visit) {
    for (const auto& p : mesh.positions) visit(Vec3{p[0], p[1], p[2]});
  };
  return fitPoints(meshBounds(mesh), vertices, width, height, fovY, azimuthDeg, elevationDeg,
                   margin);
}

Camera turntableCamera(const Bounds& b, int width, int height, double fovY, int frame, int frames,
                       double startAzimuthDeg, double elevationDeg, double margin) {
  Camera cam;
  cam.fovY = fovY;
  cam.lookAt = b.centre();
  double tanY = std::tan(radians(fovY) / 2), tanX = tanY * width / height;
  double halfFov = std::atan(std::min(tanX, tanY));
  double d = b.radius() * margin / std::sin(halfFov);
  double az = startAzimuthDeg + 360.0 * frame / std::max(frames, 1);
  cam.position = cam.lookAt + orbitDirection(az, elevationDeg) * d;
  return cam;
}

}  // namespace charmix
