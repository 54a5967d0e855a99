#include "core/math.h"

#include <algorithm>

namespace charmix {

Quat normalize(Quat q) {
  double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (n <= 0) return Quat{};
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}

Quat operator*(Quat a, Quat b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
          a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

Vec3 rotate(Quat q, Vec3 v) { return toMat3(q) * v; }

Quat slerp(Quat a, Quat b, double t) {
  double c = a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
  if (c < 0) {  // shortest arc
    b = {-b.x, -b.y, -b.z, -b.w};
    c = -c;
  }
  double wa, wb;
  if (c > 0.9995) {  // nearly parallel: normalised lerp is exact to 1e-7
    wa = 1 - t;
    wb = t;
  } else {
    double th = std::acos(std::clamp(c, -1.0, 1.0));
    double s = std::sin(th);
    wa = std::sin((1 - t) * th) / s;
    wb = std::sin(t * th) / s;
  }
  return normalize(
      Quat{wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z, wa * a.w + wb * b.w});
}

Vec3 operator*(const Mat3& a, Vec3 v) { return a.col(0) * v.x + a.col(1) * v.y + a.col(2) * v.z; }

Mat3 operator*(const Mat3& a, const Mat3& b) {
  return Mat3::fromCols(a * b.col(0), a * b.col(1), a * b.col(2));
}

Mat3 transpose(const Mat3& a) {
  Mat3 r;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) r.m[c][k] = a.m[k][c];
  return r;
}

double determinant(const Mat3& a) { return dot(a.col(0), cross(a.col(1), a.col(2))); }

Mat3 toMat3(Quat q) {
  q = normalize(q);
  double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return Mat3::fromCols({1 - 2 * (yy + zz), 2 * (xy + wz), 2 * (xz - wy)},
                        {2 * (xy - wz), 1 - 2 * (xx + zz), 2 * (yz + wx)},
                        {2 * (xz + wy), 2 * (yz - wx), 1 - 2 * (xx + yy)});
}

Quat toQuat(const Mat3& r) {
  // Shepperd's method: pick the largest diagonal term for stability.
  auto e = [&](int row, int col) { return r.m[col][row]; };
  double tr = e(0, 0) + e(1, 1) + e(2, 2);
  Quat q;
  if (tr > 0) {
    double s = std::sqrt(tr + 1.0) * 2;
    q = {(e(2, 1) - e(1, 2)) / s, (e(0, 2) - e(2, 0)) / s, (e(1, 0) - e(0, 1)) / s, 0.25 * s};
  } else if (e(0, 0) > e(1, 1) && e(0, 0) > e(2, 2)) {
    double s = std::sqrt(1.0 + e(0, 0) - e(1, 1) - e(2, 2)) * 2;
    q = {0.25 * s, (e(0, 1) + e(1, 0)) / s, (e(0, 2) + e(2, 0)) / s, (e(2, 1) - e(1, 2)) / s};
  } else if (e(1, 1) > e(2, 2)) {
    double s = std::sqrt(1.0 + e(1, 1) - e(0, 0) - e(2, 2)) * 2;
    q = {(e(0, 1) + e(1, 0)) / s, 0.25 * s, (e(1, 2) + e(2, 1)) / s, (e(0, 2) - e(2, 0)) / s};
  } else {
    double s = std::sqrt(1.0 + e(2, 2) - e(0, 0) - e(1, 1)) * 2;
    q = {(e(0, 2) + e(2, 0)) / s, (e(1, 2) + e(2, 1)) / s, 0.25 * s, (e(1, 0) - e(0, 1)) / s};
  }
  return normalize(q);
}

Mat3 minimalRotation(Vec3 from, Vec3 to, Vec3 fallbackAxis) {
  Vec3 axis = cross(from, to);
  double s = length(axis);
  double c = dot(from, to);
  if (s < 1e-12) {
    if (c > 0) return Mat3{};
    // 180 degrees about the fallback axis: R = 2 a a^T - I.
    Vec3 a = normalize(fallbackAxis);
    Mat3 r;
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row) r.m[col][row] = 2 * a[row] * a[col] - (row == col);
    return r;
  }
  axis = axis / s;
  // Rodrigues' formula with sin = s and cos = c.
  double k = 1 - c;
  Mat3 r;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) r.m[col][row] = k * axis[row] * axis[col] + (row == col) * c;
  r.m[1][0] -= s * axis.z;  // row 0, col 1
  r.m[2][0] += s * axis.y;
  r.m[0][1] += s * axis.z;
  r.m[2][1] -= s * axis.x;
  r.m[0][2] -= s * axis.y;
  r.m[1][2] += s * axis.x;
  return r;
}

Mat4 Mat4::fromColumnMajor(const double* v) {
  Mat4 r;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) r.m[c][k] = v[c * 4 + k];
  return r;
}

Mat3 Mat4::linear() const {
  Mat3 r;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) r.m[c][k] = m[c][k];
  return r;
}

Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) {
      double s = 0;
      for (int i = 0; i < 4; ++i) s += a.m[i][k] * b.m[c][i];
      r.m[c][k] = s;
    }
  return r;
}

Vec3 transformPoint(const Mat4& a, Vec3 p) {
  return {a.m[0][0] * p.x + a.m[1][0] * p.y + a.m[2][0] * p.z + a.m[3][0],
          a.m[0][1] * p.x + a.m[1][1] * p.y + a.m[2][1] * p.z + a.m[3][1],
          a.m[0][2] * p.x + a.m[1][2] * p.y + a.m[2][2] * p.z + a.m[3][2]};
}

Vec3 transformVector(const Mat4& a, Vec3 v) { return a.linear() * v; }

Mat4 inverseAffine(const Mat4& a) {
  Mat3 l = a.linear();
  double det = determinant(l);
  Mat3 inv;
  // Adjugate / determinant.
  Vec3 c0 = l.col(0), c1 = l.col(1), c2 = l.col(2);
  Vec3 r0 = cross(c1, c2) / det, r1 = cross(c2, c0) / det, r2 = cross(c0, c1) / det;
  for (int c = 0; c < 3; ++c) {
    inv.m[c][0] = r0[c];
    inv.m[c][1] = r1[c];
    inv.m[c][2] = r2[c];
  }
  Vec3 t = inv * a.translation();
  Mat4 r;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) r.m[c][k] = inv.m[c][k];
  r.m[3][0] = -t.x;
  r.m[3][1] = -t.y;
  r.m[3][2] = -t.z;
  return r;
}

bool isFinite(const Mat4& a) {
  for (auto& c : a.m)
    for (double v : c)
      if (!std::isfinite(v)) return false;
  return true;
}

Mat4 toMat4(const Trs& trs) {
  Mat3 r = toMat3(trs.rotation);
  Mat4 out;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) out.m[c][k] = r.m[c][k] * trs.scale[c];
  out.m[3][0] = trs.translation.x;
  out.m[3][1] = trs.translation.y;
  out.m[3][2] = trs.translation.z;
  return out;
}

Trs decompose(const Mat4& a) {
  Trs out;
  out.translation = a.translation();
  Mat3 l = a.linear();
  Vec3 s{length(l.col(0)), length(l.col(1)), length(l.col(2))};
  if (determinant(l) < 0) s.x = -s.x;
  Mat3 r = Mat3::fromCols(s.x != 0 ? l.col(0) / s.x : Vec3{1, 0, 0},
                          s.y != 0 ? l.col(1) / s.y : Vec3{0, 1, 0},
                          s.z != 0 ? l.col(2) / s.z : Vec3{0, 0, 1});
  out.rotation = toQuat(r);
  out.scale = s;
  return out;
}

}  // namespace charmix
