// Pinhole camera: primary rays through an image's pixels, a default view framing a volume, and the
// window's camera moves.
#pragma once

#include <array>

#include "render/scene/scene_description.h"
#include "topology/base/base.h"
#include "topology/input/input.h"

namespace topovol {

// The volume's world-space box: voxel centres at origin + index * spacing, each voxel owning the
// box within half a voxel of its centre.
std::array<Vec3, 2> worldBounds(const Volume& volume);

// Turns the eye about the target: `azimuth` degrees about the up axis, `elevation` about the
// camera's right axis (a turn that would come within about 11 degrees of a pole is left out).
void orbit(Camera& camera, double azimuthDegrees, double elevationDegrees);

// Moves the eye towards (factor < 1) or away from the target; a move that would reach the target
// or leave the coordinates scene files allow (kMaxCameraCoordinate) is not made.
void zoom(Camera& camera, double factor);

// A three-quarter view from above that fits a world-space box's bounding sphere (the volume's) into
// the field of view.
Camera frameBox(const std::array<Vec3, 2>& box, double fovDegrees = 30);
Camera frameVolume(const Volume& volume, double fovDegrees = 30);

class PinholeCamera {
 public:
  PinholeCamera(const Camera& camera, int width, int height);
  const Vec3& eye() const { return eye_; }
  // Unit direction of the ray through image position (px, py), in pixels from the top-left corner.
  Vec3 direction(double px, double py) const;

 private:
  Vec3 eye_, forward_, right_, up_;
  double scaleX_, scaleY_, width_, height_;
};

}  // namespace topovol
