// The extrema count: each vertex against its 14 mesh neighbours.
#include "topology/extrema.h"

#include <array>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "topology/grid_mesh.h"
#include "topology/vertex_order.h"

namespace topovol {

namespace {

// Whether vertex v is lower than all its neighbours, and whether higher: most vertices have both a
// lower and a higher neighbour among the first few, and stop there.
template <class T> std::pair<bool, bool> extremum(const GridMesh& mesh, const T* values, int32_t v, bool interior,
                                                   const std::array<int32_t, 14>& delta) {
  const T value = values[v];
  bool lower = false, higher = false;
  auto see = [&](int32_t u) {
    const bool below = precedes(u, values[u], v, value);
    lower |= below, higher |= !below;
  };
  if (interior) {
    for (int k = 0; k < 14 && !(lower && higher); ++k) see(v + delta[k]);
  } else {
    mesh.forEachNeighbor(v, see);
  }
  return {!lower, !higher};
}

}  // namespace

ExtremaCount countExtrema(const Volume& volume) {
  const GridMesh mesh(volume.dims);
  const int64_t nx = volume.dims[0], ny = volume.dims[1], nz = volume.dims[2];  // (lambdas capture them)
  std::array<int32_t, 14> delta{};
  for (int k = 0; k < 14; ++k)
    delta[k] = int32_t(kNeighborOffsets[k][0] + nx * (kNeighborOffsets[k][1] + ny * kNeighborOffsets[k][2]));
  return visitValues(volume, [&](const auto* values) {
    return tbb::parallel_reduce(
        tbb::blocked_range<int64_t>(0, nz), ExtremaCount{},
        [&](const tbb::blocked_range<int64_t>& zs, ExtremaCount count) {
          for (int64_t z = zs.begin(); z < zs.end(); ++z)
            for (int64_t y = 0; y < ny; ++y)
              for (int64_t x = 0; x < nx; ++x) {
                const bool interior = x > 0 && y > 0 && z > 0 && x + 1 < nx && y + 1 < ny && z + 1 < nz;
                const auto [lowest, highest] =
                    extremum(mesh, values, int32_t(x + nx * (y + ny * z)), interior, delta);
                count.minima += lowest, count.maxima += highest;
              }
          return count;
        },
        [](ExtremaCount a, const ExtremaCount& b) {
          a.minima += b.minima, a.maxima += b.maxima;
          return a;
        });
  });
}

}  // namespace topovol
