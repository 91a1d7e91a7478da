// Pinhole camera: primary rays through an image's pixels, and a default view framing a volume.
#pragma once

#include <array>

#include "render/scene/scene.h"
#include "topology/base/vec3.h"
#include "topology/input/volume.h"

namespace topovol {

// The volume's world-space box: voxel centres at origin + index * spacing, each voxel owning the
// cell within half a voxel of its centre.
std::array<Vec3, 2> worldBounds(const Volume& volume);

// A three-quarter view from above that fits the volume's bounding sphere into the field of view.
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
