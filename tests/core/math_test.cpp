#include <gtest/gtest.h>

#include "core/math.h"

namespace charmix {
namespace {

void expectNear(Vec3 a, Vec3 b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Math, QuaternionAndMatrixAgree) {
  Quat q = normalize(Quat{0.1, -0.4, 0.3, 0.8});
  Vec3 v{0.3, -1.2, 2.0};
  Mat3 r = toMat3(q);
  expectNear(rotate(q, v), r * v);
  Quat back = toQuat(r);
  double sign = back.w * q.w < 0 ? -1 : 1;
  EXPECT_NEAR(back.x * sign, q.x, 1e-12);
  EXPECT_NEAR(back.w * sign, q.w, 1e-12);
  EXPECT_NEAR(determinant(r), 1.0, 1e-12);
}

TEST(Math, MinimalRotationTakesFromOntoTo) {
  Vec3 from = normalize(Vec3{0.2, 1, 0.1}), to = normalize(Vec3{-1, 0.3, 0.5});
  Mat3 r = minimalRotation(from, to, Vec3{1, 0, 0});
  expectNear(r * from, to);
  // The rotation axis is fixed: a vector along from x to stays put.
  Vec3 axis = normalize(cross(from, to));
  expectNear(r * axis, axis);
  EXPECT_NEAR(determinant(r), 1.0, 1e-12);
}

TEST(Math, MinimalRotationOfOppositeVectorsTurnsAboutFallback) {
  Mat3 r = minimalRotation({0, 1, 0}, {0, -1, 0}, {1, 0, 0});
  expectNear(r * Vec3{0, 1, 0}, {0, -1, 0});
  expectNear(r * Vec3{1, 0, 0}, {1, 0, 0});
  expectNear(r * Vec3{0, 0, 1}, {0, 0, -1});
}

TEST(Math, InverseAffineUndoesTransform) {
  Trs t{{1, 2, 3}, normalize(Quat{0.3, 0.1, -0.2, 0.9}), {2, 0.5, 3}};
  Mat4 m = toMat4(t);
  Mat4 id = inverseAffine(m) * m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(id.m[c][r], c == r ? 1 : 0, 1e-12);
}

TEST(Math, DecomposeRecoversTrs) {
  Trs t{{1, -2, 3}, normalize(Quat{0.3, 0.1, -0.2, 0.9}), {2, 0.5, 3}};
  Trs d = decompose(toMat4(t));
  expectNear(d.translation, t.translation);
  expectNear(d.scale, t.scale);
  expectNear(rotate(d.rotation, {1, 2, 3}), rotate(t.rotation, {1, 2, 3}));
}

TEST(Math, SlerpHalfwayIsHalfAngle) {
  Quat a{}, b{0, std::sin(M_PI / 4), 0, std::cos(M_PI / 4)};  // 90 degrees about y
  Quat h = slerp(a, b, 0.5);
  EXPECT_NEAR(h.y, std::sin(M_PI / 8), 1e-12);
  EXPECT_NEAR(h.w, std::cos(M_PI / 8), 1e-12);
}

}  // namespace
}  // namespace charmix
