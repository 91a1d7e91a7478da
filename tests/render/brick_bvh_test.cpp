// A ray's hits: each leaf once, with the union of its bricks' intervals.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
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

namespace {

// The ray interval inside the box within [t0, t1], the box widened by `by` (negative: shrunk).
std::array<float, 2> slabOf(const Box3& box, float by, const std::array<float, 3>& org,
                            const std::array<float, 3>& dir, float t0, float t1) {
  for (int a = 0; a < 3; ++a) {
    const float lo = (box.lo[a] - by - org[a]) / dir[a], hi = (box.hi[a] + by - org[a]) / dir[a];
    t0 = std::max(t0, std::min(lo, hi));
    t1 = std::min(t1, std::max(lo, hi));
  }
  return {t0, t1};
}

}  // namespace

TEST_CASE("collect finds the leaves of the shown bricks a ray crosses, as testing every brick does", "[render]") {
  // Random leaves of random bricks (some without a hit box, some covered by others of their leaf),
  // random segments shown, random packets: each ray's leaves against a test of every brick.
  std::mt19937 random(7);
  const auto uniform = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(random); };
  constexpr uint32_t kLeaves = 40, kSegments = 6;
  BrickPool pool;
  pool.leaves.resize(kLeaves);
  BrickBounds bounds;
  bounds.coverStart.push_back(0);
  for (uint32_t c = 0; c < kLeaves; ++c) {
    const std::array<float, 3> o{uniform(0, 40), uniform(0, 40), uniform(0, 40)};
    bounds.leafSpan.emplace_back().extend(o, {o[0] + 8, o[1] + 8, o[2] + 8});
    const uint32_t first = uint32_t(pool.bricks.size());
    const int count = int(random() % 6);
    for (int k = 0; k < count; ++k) {
      Brick b;
      b.leaf = c, b.segment = uint32_t(random() % kSegments);
      const std::array<float, 3> lo{o[0] + uniform(0, 6), o[1] + uniform(0, 6), o[2] + uniform(0, 6)};
      b.box.extend(lo, {lo[0] + uniform(0.5f, 2), lo[1] + uniform(0.5f, 2), lo[2] + uniform(0.5f, 2)});
      pool.bricks.push_back(b);
      bounds.hit.push_back(random() % 5 == 0 ? Box3{} : b.box);
      if (k >= 2 && random() % 2)  // covered by the leaf's first two bricks
        bounds.cover.insert(bounds.cover.end(), {first, first + 1});
      bounds.coverStart.push_back(uint32_t(bounds.cover.size()));
    }
  }
  BrickBvh bvh(pool, bounds);
  for (int round = 0; round < 12; ++round) {
    std::vector<char> visible(kSegments, 1);  // as the BVH starts
    if (round > 0) {
      for (char& v : visible) v = char(random() % 3 != 0);
      bvh.setVisible(visible);
    }
    const auto shown = [&](uint32_t s) { return bool(visible[s]); };
    const auto on = [&](uint32_t b) {
      if (!shown(pool.bricks[b].segment) || bounds.hit[b].empty()) return false;
      bool allCoversShown = bounds.coverStart[b] < bounds.coverStart[b + 1];
      for (uint32_t k = bounds.coverStart[b]; k < bounds.coverStart[b + 1]; ++k)
        allCoversShown &= shown(pool.bricks[bounds.cover[k]].segment);
      return !allCoversShown;
    };
    for (int p = 0; p < 40; ++p) {
      RayPacket packet;
      for (int i = 0; i < kPacketSize; ++i) {
        packet.active[i] = random() % 4 != 0;
        packet.org[i] = {uniform(-10, 60), uniform(-10, 60), -20};
        packet.dir[i] = {uniform(-0.5f, 0.5f), uniform(-0.5f, 0.5f), 1};
        packet.tnear[i] = uniform(0, 30), packet.tfar[i] = packet.tnear[i] + uniform(0, 80);
      }
      RayHits hits[kPacketSize];
      bvh.collect(packet, hits);
      for (int i = 0; i < kPacketSize; ++i) {
        if (!packet.active[i]) continue;
        const auto& [org, dir, t0, t1] = std::tie(packet.org[i], packet.dir[i], packet.tnear[i], packet.tfar[i]);
        for (uint32_t c = 0; c < kLeaves; ++c) {
          // Crossed even with the boxes shrunk past their margin: found; missed with them grown
          // past it: not found (between, float rounding in Embree's traversal decides).
          bool surely = false, maybe = false;
          for (uint32_t b = 0; b < pool.bricks.size(); ++b) {
            if (pool.bricks[b].leaf != c || !on(b)) continue;
            const auto in = slabOf(bounds.hit[b], 0, org, dir, t0, t1);
            const auto out = slabOf(bounds.hit[b], 2 * BrickBvh::kBoxMargin, org, dir, t0, t1);
            surely |= in[0] < in[1], maybe |= out[0] < out[1];
          }
          const auto found = std::find_if(hits[i].leaves.begin(), hits[i].leaves.end(),
                                          [&](const LeafHit& h) { return h.leaf == c; });
          if (surely) REQUIRE(found != hits[i].leaves.end());
          if (!maybe) REQUIRE(found == hits[i].leaves.end());
          if (found == hits[i].leaves.end()) continue;
          // Its span: the leaf's box (widened by the margin) within [tnear, tfar].
          const auto span = slabOf(bounds.leafSpan[c], BrickBvh::kBoxMargin, org, dir, t0, t1);
          CHECK(found->enter == Approx(span[0]).margin(1e-4));
          CHECK(found->exit == Approx(span[1]).margin(1e-4));
        }
        std::set<uint32_t> leaves;  // each once
        for (const LeafHit& h : hits[i].leaves) leaves.insert(h.leaf);
        CHECK(leaves.size() == hits[i].leaves.size());
      }
    }
  }
}
