// A ray's hits: each leaf once, with the union of its bricks' intervals.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "render/brick_bvh.h"

using namespace topovol;

TEST_CASE("a ray's hits find each leaf once, however many share a slot", "[render]") {
  RayHits hits;
  for (int round = 0; round < 2; ++round) {  // the second after clear(): nothing of the first is left
    hits.clear();
    std::vector<uint32_t> added;
    for (uint32_t i = 0; i < 300; ++i) added.push_back(i % 3 == 0 ? i * 64 : i * 7 + uint32_t(round));  // many collide
    for (uint32_t c : added) {
      if (hits.contains(c)) continue;
      hits.add(c, float(c), float(c) + 1);
    }
    for (uint32_t c : added) CHECK(hits.contains(c));
    for (uint32_t c : {1u, 65u, 129u, 100000u, 6400001u}) CHECK_FALSE(hits.contains(c));
    const size_t count = hits.leaves.size();
    hits.add(added.back(), -5, 0);  // merges into the leaf's interval
    hits.add(added[1], 1e6f, 2e6f);
    CHECK(hits.leaves.size() == count);
    for (const LeafHit& h : hits.leaves) {
      if (h.leaf == added.back()) CHECK((h.enter == -5 && h.exit == float(h.leaf) + 1));
      if (h.leaf == added[1]) CHECK((h.enter == float(h.leaf) && h.exit == 2e6f));
    }
  }
}
