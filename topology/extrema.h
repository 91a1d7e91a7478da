// The local minima and maxima of a volume on the Freudenthal mesh (ties broken by vertex id, as the
// sweeps break them): a merge tree has a leaf for each, and so at most two arcs for each.
#pragma once

#include <cstdint>

#include "topology/input/input.h"

namespace topovol {

struct ExtremaCount {
  int64_t minima = 0, maxima = 0;
};

// Counts them in one parallel pass over the values (no order needed); the same for any thread count.
ExtremaCount countExtrema(const Volume& volume);

}  // namespace topovol
