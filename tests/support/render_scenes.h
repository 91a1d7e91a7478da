// Small scenes for the render tests: transfer-function ramps, two Gaussian bumps segmented at
// 10 %, rendering with a given thread count, and pixel counts.
#pragma once

#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "render/renderer.h"
#include "tests/support/test_volumes.h"
#include "topology/topology.h"

namespace topovol::test {

inline TransferFunction ramp(double lo, double hi, double opacity) {
  TransferFunction tf;
  tf.opacity = {{lo, 0}, {hi, opacity}};
  namedColorMap("viridis", lo, hi, tf.color);
  tf.colorMapName = "viridis";
  return tf;
}

inline Scene sceneFor(const Volume& v, double opacity = 0.3) {
  const auto range = valueRange(v);
  Scene s;
  s.file = "test scene";
  s.defaultTransferFunction = ramp(range[0], range[1], opacity);
  s.render.width = 40;
  s.render.height = 32;
  s.render.step = 0.7;
  return s;
}

// Two bumps: the contour tree at 10 % keeps the two peaks apart from the rest.
inline Volume twoBumps() {
  return floatVolume({24, 20, 18}, [](int x, int y, int z) {
    return gaussian(x, y, z, 7, 9, 9, 3.5) + 0.8 * gaussian(x, y, z, 16, 10, 8, 3);
  });
}

// Twelve bumps of different heights and widths with a little noise, 40^3: a contour tree of some
// depth, so that the exact rule's paths between corners pass segments that no corner holds.
inline Volume manyBumps() {
  uint32_t state = 99;
  auto next = [&] { return double((state = state * 1664525u + 1013904223u) >> 8) / double(1 << 24); };
  std::array<std::array<double, 5>, 12> bumps;
  for (auto& b : bumps) b = {4 + 32 * next(), 4 + 32 * next(), 4 + 32 * next(), 2 + 4 * next(), 0.3 + next()};
  return floatVolume({40, 40, 40}, [&](int x, int y, int z) {
    double f = 0.02 * next();
    for (const auto& b : bumps) f += b[4] * gaussian(x, y, z, b[0], b[1], b[2], b[3]);
    return f;
  });
}

// The scene at 10 % persistence: the peaks apart from the rest.
inline Scene segmentedScene(const Volume& v) {
  Scene s = sceneFor(v);
  s.persistence = 0.1;
  s.relative = true;
  return s;
}

struct Segmented {
  Topology topology;
  Segmentation segmentation;
};

inline Segmented segment(const Volume& v, const Scene& s) {
  Segmented out{computeTopology(v, s.tree), {}};
  const double threshold = s.relative ? absoluteThreshold(out.topology, s.persistence) : s.persistence;
  out.segmentation = segmentAtThreshold(out.topology.tree, out.topology.pruning, threshold, true);
  return out;
}

inline Image render(const Volume& v, const Scene& s, int passes = 2, int threads = 2) {
  const Segmented seg = segment(v, s);
  Image image;
  // Raising the limit lets 16 threads really run on a 2-core machine (oversubscribed).
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  tbb::task_arena(threads).execute([&] {
    Renderer r(v, seg.segmentation, s);
    for (int p = 0; p < passes; ++p) r.renderPass();
    image = r.image();
  });
  return image;
}

inline bool allFinite(const Image& image) {
  for (float c : image.rgb)
    if (!std::isfinite(c) || c < 0) return false;
  return true;
}

inline int differingPixels(const Image& a, const Image& b, float tolerance = 0) {
  int n = 0;
  for (size_t p = 0; p < a.rgb.size(); p += 3)
    for (int c = 0; c < 3; ++c)
      if (std::abs(a.rgb[p + c] - b.rgb[p + c]) > tolerance) {
        ++n;
        break;
      }
  return n;
}

// Pixels that are not black (the scenes here have a black background).
inline int litPixels(const Image& image) { return differingPixels(image, Image(image.width, image.height)); }

// The largest segment that ends at a maximum: one of the bumps.
inline uint32_t peakSegment(const Segmentation& seg) {
  int64_t best = -1;
  for (uint32_t s = 0; s < seg.segments.size(); ++s)
    if (seg.segments[s].upperType == NodeType::Maximum &&
        (best < 0 || seg.segments[s].stats.voxelCount > seg.segments[best].stats.voxelCount))
      best = s;
  REQUIRE(best >= 0);
  return uint32_t(best);
}

}  // namespace topovol::test
