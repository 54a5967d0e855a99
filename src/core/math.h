/// @file math.h
/// @brief Small fixed-size linear algebra for rigs: 3-vectors, quaternions, 3x3 and 4x4
/// matrices, all double precision. Matrices are column-major like glTF's.
#pragma once

#include <array>
#include <cmath>

namespace charmix {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3 operator*(double s, Vec3 a) { return a * s; }
inline Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
inline Vec3& operator+=(Vec3& a, Vec3 b) { return a = a + b; }
inline Vec3& operator-=(Vec3& a, Vec3 b) { return a = a - b; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalize(Vec3 a) {
  double l = length(a);
  return l > 0 ? a / l : Vec3{};
}
inline Vec3 lerp(Vec3 a, Vec3 b, double t) { return a + (b - a) * t; }
/// std::fmin / std::fmax as glibc computes them on x86-64 (a NaN operand gives the other;
/// of two equal values, +0 and -0 among them, the second), written out so that they
/// inline: the library calls were 3 % of a blended frame's CPU.
inline double fminInline(double a, double b) { return a < b || std::isnan(b) ? a : b; }
inline double fmaxInline(double a, double b) { return a > b || std::isnan(b) ? a : b; }
inline Vec3 cwiseMin(Vec3 a, Vec3 b) {
  return {fminInline(a.x, b.x), fminInline(a.y, b.y), fminInline(a.z, b.z)};
}
inline Vec3 cwiseMax(Vec3 a, Vec3 b) {
  return {fmaxInline(a.x, b.x), fmaxInline(a.y, b.y), fmaxInline(a.z, b.z)};
}
inline bool isFinite(Vec3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

/// Unit quaternion (x, y, z, w), glTF's component order.
struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};

Quat normalize(Quat q);
Quat operator*(Quat a, Quat b);
Vec3 rotate(Quat q, Vec3 v);
/// Shortest-arc spherical interpolation; t in [0, 1].
Quat slerp(Quat a, Quat b, double t);

/// 3x3 rotation/linear map, column-major: m[c][r].
struct Mat3 {
  std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3 col(int c) const { return {m[c][0], m[c][1], m[c][2]}; }
  void setCol(int c, Vec3 v) { m[c] = {v.x, v.y, v.z}; }
  static Mat3 fromCols(Vec3 a, Vec3 b, Vec3 c) {
    Mat3 r;
    r.setCol(0, a);
    r.setCol(1, b);
    r.setCol(2, c);
    return r;
  }
};

Vec3 operator*(const Mat3& a, Vec3 v);
Mat3 operator*(const Mat3& a, const Mat3& b);
Mat3 transpose(const Mat3& a);
double determinant(const Mat3& a);
Mat3 toMat3(Quat q);
/// Rotation part of an orthonormal matrix as a quaternion.
Quat toQuat(const Mat3& r);
/// The smallest rotation taking unit vector `from` onto unit vector `to` (Blender's damped
/// track). For opposite vectors it turns 180 degrees about `fallbackAxis` (a unit vector
/// orthogonal to `from`).
Mat3 minimalRotation(Vec3 from, Vec3 to, Vec3 fallbackAxis);

/// 4x4 affine transform, column-major: m[c][r], as glTF stores `matrix`.
struct Mat4 {
  std::array<std::array<double, 4>, 4> m{
      {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
  static Mat4 fromColumnMajor(const double* v16);
  Vec3 translation() const { return {m[3][0], m[3][1], m[3][2]}; }
  Mat3 linear() const;
};

Mat4 operator*(const Mat4& a, const Mat4& b);
Vec3 transformPoint(const Mat4& a, Vec3 p);
Vec3 transformVector(const Mat4& a, Vec3 v);
/// Inverse of an affine matrix (last row 0 0 0 1).
Mat4 inverseAffine(const Mat4& a);
bool isFinite(const Mat4& a);

/// Translation, rotation, scale: a node's local transform, T * R * S.
struct Trs {
  Vec3 translation{};
  Quat rotation{};
  Vec3 scale{1, 1, 1};
};

Mat4 toMat4(const Trs& trs);
/// Decomposes an affine matrix without shear into T, R, S (negative determinant goes to
/// a negative x scale).
Trs decompose(const Mat4& a);

}  // namespace charmix
