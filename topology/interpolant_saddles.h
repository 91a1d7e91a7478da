// The critical points of the trilinear interpolant that lie inside the grid's faces and cells:
// a face's bilinear saddle and a cell's (at most two) body saddles. With the grid's vertices and
// 6-neighbour edges they make the mesh whose merge trees are the interpolant's (Pascucci and
// Cole-McLaughlin 2003, Weber et al. 2007), the field the renderer samples.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "topology/input/input.h"

namespace topovol {

// Which critical point: the saddle of the face through the base vertex normal to x, y or z, or
// one of a cell's two body saddles (the roots +P and -P of the cell's critical-point equation).
enum class SaddleKind : uint8_t { FaceX, FaceY, FaceZ, BodyPlus, BodyMinus };

// One saddle and its mesh edges. Corners are numbered as cell corners, bit 0 = +x, bit 1 = +y,
// bit 2 = +z from baseVertex. The sweeps join a saddle with lowerCorners on the way up and with
// upperCorners on the way down: each is reached from the saddle by a path strictly below
// (above) the saddle's value, and every lobe of its lower (upper) neighbourhood holds one.
struct InterpolantSaddle {
  double value = 0;
  int32_t baseVertex = 0;
  SaddleKind kind = SaddleKind::FaceX;
  uint8_t lowerCorners = 0;
  uint8_t upperCorners = 0;
};

// The vertex id of corner c (0..7) of the cell at baseVertex.
inline int32_t cornerVertex(const Dims& dims, int32_t baseVertex, int corner) {
  return baseVertex +
         static_cast<int32_t>((corner & 1) + ((corner >> 1) & 1) * dims[0] + ((corner >> 2) & 1) * dims[0] * dims[1]);
}

// Every face and body saddle of the volume's interpolant, in a fixed order (whatever the thread
// count). Ties between vertex values are broken as the vertex order breaks them (simulation of
// simplicity), so a face is ambiguous exactly when one diagonal precedes the other. A body
// saddle whose value rounding puts outside its neighbours' values is left out (a degenerate cell).
std::vector<InterpolantSaddle> findInterpolantSaddles(const Volume& volume);

// Where the saddle lies, in voxel coordinates.
std::array<double, 3> saddlePosition(const Volume& volume, const InterpolantSaddle& saddle);

}  // namespace topovol
