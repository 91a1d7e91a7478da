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

TEST_CASE("a covered brick is traversed only while its segment is shown and a cover's is not", "[render]") {
  // Leaf 0 holds brick 0 (segment 0) over x in [0, 2.5], brick 2 (segment 2) over x in [2.5, 6],
  // both with y, z in [0, 6], and brick 1 (segment 1) over [2, 3]^3, which they cover together.
  // Rays along z at y = 2.5: x = 2.25 crosses bricks 0 and 1, 2.75 bricks 2 and 1, 5 brick 2.
  BrickPool pool;
  pool.leaves.resize(1);
  Brick left, covered, right;
  left.box.extend({0, 0, 0}, {2.5f, 6, 6});
  covered.segment = 1, covered.reach = true;
  covered.box.extend({2, 2, 2}, {3, 3, 3});
  right.segment = 2;
  right.box.extend({2.5f, 0, 0}, {6, 6, 6});
  pool.bricks = {left, covered, right};
  BrickBounds bounds;
  bounds.hit = {left.box, covered.box, right.box};
  bounds.leafSpan.resize(1);
  bounds.leafSpan[0].extend({0, 0, 0}, {6, 6, 6});
  bounds.coverStart = {0, 0, 2, 2};
  bounds.cover = {0, 2};
  BrickBvh bvh(pool, bounds);
  const auto found = [&](float x) {
    RayPacket packet;
    packet.org[0] = {x, 2.5f, -10}, packet.dir[0] = {0, 0, 1};
    packet.tnear[0] = 0, packet.tfar[0] = 100, packet.active[0] = true;
    RayHits hits[kPacketSize];
    bvh.collect(packet, hits);
    return int(hits[0].leaves.size());
  };
  using Case = std::tuple<std::vector<char>, std::array<int, 3>>;  // visible, found at x = 2.25, 2.75, 5
  const std::vector<Case> cases{{{1, 1, 1}, {1, 1, 1}}, {{0, 1, 1}, {1, 1, 1}}, {{1, 1, 0}, {1, 1, 0}},
                                {{0, 1, 0}, {1, 1, 0}}, {{1, 0, 1}, {1, 1, 1}}, {{0, 0, 1}, {0, 1, 1}},
                                {{0, 0, 0}, {0, 0, 0}}};
  for (int round = 0; round < 2; ++round)  // each switch undone and done again
    for (const auto& [visible, expected] : cases) {
      bvh.setVisible(visible);
      CHECK(std::array<int, 3>{found(2.25f), found(2.75f), found(5)} == expected);
    }
}
