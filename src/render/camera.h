/// @file camera.h
/// @brief Pinhole cameras in world space (glTF: Y up): explicit, framed automatically on a
/// character's bounds, or orbiting it as a turntable; their primary rays and the
/// worldToCamera / worldToNDC matrices the EXR header carries.
#pragma once

#include "core/math.h"
#include "render/render_mesh.h"

namespace charmix {

struct Camera {
  Vec3 position{0, 0, 5};  ///< world units
  Vec3 lookAt{0, 0, 0};    ///< world point at the image centre
  Vec3 up{0, 1, 0};        ///< world up hint (need not be orthogonal to the view)
  double fovY = 35;        ///< vertical field of view, degrees, in (0, 180)
};

/// Right-handed orthonormal view frame: `right`, `up`, `forward` (unit, world space).
struct ViewFrame {
  Vec3 right, up, forward;
};
ViewFrame viewFrame(const Camera& camera);

/// Unit world-space direction through image point (px, py) in pixel units: (0, 0) the
/// top-left corner of the image, (width, height) the bottom-right.
Vec3 rayDirection(const Camera& camera, int width, int height, double px, double py);

/// World to camera space, column-vector convention, OpenEXR's left-handed camera space:
/// +x image right, +y image up, +z the viewing direction, origin at the camera.
Mat4 worldToCamera(const Camera& camera);

/// World to OpenEXR NDC, homogeneous column-vector: after dividing x and y by w, (0, 0) is
/// the top-left corner of the image and (1, 1) the bottom-right; z is discarded.
Mat4 worldToNdc(const Camera& camera, int width, int height);

/// A camera looking at the centre of `bounds` from azimuth (degrees about +Y, 0 = from +Z,
/// the glTF front) and elevation (degrees above the horizon), just far enough that all
/// eight box corners fit the image, with `margin` >= 1 of slack.
Camera frameBounds(const Bounds& bounds, int width, int height, double fovY, double azimuthDeg,
                   double elevationDeg, double margin);

/// As frameBounds, but fitting the mesh's vertices rather than its box corners (tighter:
/// a box seen at three quarters is much wider than the character in it). Looks at the box
/// centre.
Camera frameMesh(const RenderMesh& mesh, int width, int height, double fovY, double azimuthDeg,
                 double elevationDeg, double margin);

/// Turntable orbit: frame `frame` of `frames` per revolution sits at azimuth
/// `startAzimuthDeg + 360 * frame / frames`. The distance is fixed for the whole orbit
/// (the bounding sphere fits), so the character does not breathe in and out.
Camera turntableCamera(const Bounds& bounds, int width, int height, double fovY, int frame,
                       int frames, double startAzimuthDeg, double elevationDeg, double margin);

}  // namespace charmix
