// The total order of the vertices: by value, ties broken by vertex id (simulation of simplicity).
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

#include "topology/base/base.h"
#include "topology/input/input.h"

namespace topovol {

struct VertexOrder {
  LargeVector<int32_t> order;  // vertex ids from lowest to highest
};

// The vertices with selected[v] != 0, in vertex order, as (position in the order, vertex).
// Parallel; the result does not depend on the thread count.
std::vector<std::pair<int32_t, int32_t>> selectInOrder(const LargeVector<uint8_t>& selected, const VertexOrder& order);

// The end elements of the arcs ({lower, upper} pairs) of every list in arcLists, each once, in
// vertex order, as selectInOrder gives them.
std::vector<std::pair<int32_t, int32_t>> nodesInOrder(
    std::initializer_list<const std::vector<std::array<int32_t, 2>>*> arcLists, const VertexOrder& order);

// True if vertex a (value va) comes before vertex b (value vb) in the order. Comparing values
// instead of ranks saves a rank array, and reads a quarter of the memory for 8-bit data.
template <class T> inline bool precedes(int32_t a, T va, int32_t b, T vb) { return va < vb || (va == vb && a < b); }

// Sorts by (value, id) with a stable LSD radix sort on order-preserving integer keys: one pass
// for 8- and 16-bit data, two of 16-bit digits for 32-bit data, 11-bit digits for 64-bit. -0.0 and +0.0 count as equal values. Uses the TBB arena's threads; the
// result does not depend on their number.
VertexOrder sortVertices(const Volume& volume);

}  // namespace topovol
