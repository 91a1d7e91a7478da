// The vertices of a regular grid connected as in TTK's implicit triangulation: every cube is cut
// into six tetrahedra around the diagonal (1,0,0)-(0,1,1), which gives an interior vertex 14
// neighbours. Results then compare vertex for vertex with TTK.
#pragma once

#include <array>
#include <cstdint>

#include "topology/input/input.h"

namespace topovol {

inline constexpr std::array<std::array<int, 3>, 14> kNeighborOffsets{{
    {1, 0, 0},
    {-1, 0, 0},
    {0, 1, 0},
    {0, -1, 0},
    {0, 0, 1},
    {0, 0, -1},
    {1, -1, 0},
    {-1, 1, 0},
    {1, 0, -1},
    {-1, 0, 1},
    {0, 1, 1},
    {0, -1, -1},
    {1, -1, -1},
    {-1, 1, 1},
}};

class GridMesh {
 public:
  explicit GridMesh(const Dims& dims)
      : dims_(dims),
        strideY_(dims[0]),
        strideZ_(dims[0] * dims[1]),
        invStrideY_(1.0 / static_cast<double>(strideY_)),
        invStrideZ_(1.0 / static_cast<double>(strideZ_)) {
    for (int k = 0; k < 14; ++k) {
      const auto& o = kNeighborOffsets[k];
      delta_[k] = static_cast<int32_t>(o[0] + o[1] * strideY_ + o[2] * strideZ_);
    }
  }

  const Dims& dims() const { return dims_; }
  int32_t vertexCount() const { return static_cast<int32_t>(dims_[0] * dims_[1] * dims_[2]); }

  // The (x, y, z) of vertex v. A multiply by the reciprocal and one correction replace two
  // integer divisions, which dominated the sweeps.
  std::array<int64_t, 3> coordinates(int32_t v) const {
    int64_t z, rest, y, x;
    split(v, strideZ_, invStrideZ_, z, rest);
    split(rest, strideY_, invStrideY_, y, x);
    return {x, y, z};
  }

  // Calls f(neighbor) for each mesh neighbour of vertex v; with Count = 6, for its axis
  // neighbours only (the first six offsets).
  template <int Count = 14, class F> void forEachNeighbor(int32_t v, F&& f) const {
    forEachNeighborWhile<Count>(v, [&](int32_t u) {
      f(u);
      return true;
    });
  }
  // The same, stopping once f returns false.
  template <int Count = 14, class F> void forEachNeighborWhile(int32_t v, F&& f) const {
    const auto [x, y, z] = coordinates(v);
    if (x > 0 && y > 0 && z > 0 && x + 1 < dims_[0] && y + 1 < dims_[1] && z + 1 < dims_[2]) {
      for (int k = 0; k < Count && f(v + delta_[k]); ++k) {
      }
      return;
    }
    for (int k = 0; k < Count; ++k) {
      const auto& o = kNeighborOffsets[k];
      const int64_t nx = x + o[0], ny = y + o[1], nz = z + o[2];
      if (nx >= 0 && ny >= 0 && nz >= 0 && nx < dims_[0] && ny < dims_[1] && nz < dims_[2] && !f(v + delta_[k])) return;
    }
  }

 private:
  static void split(int64_t value, int64_t divisor, double inverse, int64_t& quotient, int64_t& remainder) {
    quotient = static_cast<int64_t>(static_cast<double>(value) * inverse);
    remainder = value - quotient * divisor;
    if (remainder < 0) {
      --quotient;
      remainder += divisor;
    } else if (remainder >= divisor) {
      ++quotient;
      remainder -= divisor;
    }
  }

  Dims dims_;
  int64_t strideY_, strideZ_;
  double invStrideY_, invStrideZ_;
  std::array<int32_t, 14> delta_{};
};

}  // namespace topovol
