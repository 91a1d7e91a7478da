// A ray's hits: each leaf once, with the union of its bricks' intervals.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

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

TEST_CASE("a covered brick is traversed only while its segment is shown and no cover's is", "[render]") {
  // Leaf 0 holds brick 0 (segment 0) over [0, 6]^3 and brick 1 (segment 1) over [2, 3]^3, covered
  // by brick 0; a ray along z through x = y = 2.5 crosses both, one through x = y = 5 only brick 0.
  BrickPool pool;
  pool.leaves.resize(1);
  Brick cover, covered;
  cover.box.extend({0, 0, 0}, {6, 6, 6});
  covered.segment = 1, covered.reach = true;
  covered.box.extend({2, 2, 2}, {3, 3, 3});
  pool.bricks = {cover, covered};
  BrickBounds bounds;
  bounds.hit = {cover.box, covered.box};
  bounds.leafSpan = {cover.box};
  bounds.coverStart = {0, 0, 1};
  bounds.cover = {0};
  BrickBvh bvh(pool, bounds);
  const auto found = [&](float x) {
    RayPacket packet;
    packet.org[0] = {x, x, -10}, packet.dir[0] = {0, 0, 1};
    packet.tnear[0] = 0, packet.tfar[0] = 100, packet.active[0] = true;
    RayHits hits[kPacketSize];
    bvh.collect(packet, hits);
    return hits[0].leaves.size();
  };
  for (int round = 0; round < 2; ++round) {  // each switch undone and done again
    for (const auto& [visible, inside, outside] :
         {std::tuple{std::vector<char>{1, 1}, 1, 1}, {{0, 1}, 1, 0}, {{1, 0}, 1, 1}, {{0, 0}, 0, 0}, {{1, 1}, 1, 1}}) {
      bvh.setVisible(visible);
      CHECK(found(2.5f) == size_t(inside));
      CHECK(found(5) == size_t(outside));
    }
  }
}
