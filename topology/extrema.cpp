// The extrema count: each vertex against its 14 mesh neighbours.
#include "topology/extrema.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "topology/grid_mesh.h"
#include "topology/vertex_order.h"

namespace topovol {

ExtremaCount countExtrema(const Volume& volume) {
  const GridMesh mesh(volume.dims);
  return visitValues(volume, [&](const auto* values) {
    return tbb::parallel_reduce(
        tbb::blocked_range<int32_t>(0, mesh.vertexCount()), ExtremaCount{},
        [&](const tbb::blocked_range<int32_t>& vertices, ExtremaCount count) {
          for (int32_t v = vertices.begin(); v < vertices.end(); ++v) {
            // (Most vertices have a lower and a higher neighbour among the first few: stop there.)
            bool lower = false, higher = false;
            mesh.forEachNeighborWhile(v, [&](int32_t u) {
              const bool below = precedes(u, values[u], v, values[v]);
              lower |= below, higher |= !below;
              return !(lower && higher);
            });
            count.minima += !lower, count.maxima += !higher;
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
