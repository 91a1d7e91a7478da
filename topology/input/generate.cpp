// Deterministic synthetic volumes.
#include "topology/input/generate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "topology/base/base.h"

namespace topovol {

namespace {

struct Bump {
  double cx, cy, cz, sigma, height;
};

std::vector<Bump> randomBumps(const GenerateRecipe& r) {
  std::vector<Bump> bumps;
  const double size = static_cast<double>(*std::min_element(r.dims.begin(), r.dims.end()));
  for (int k = 0; k < r.count; ++k) {
    auto u = [&](int i) { return unitInterval(mixBits(r.seed * 1000003ull + static_cast<uint64_t>(k) * 16 + i)); };
    bumps.push_back({(0.15 + 0.7 * u(0)) * r.dims[0], (0.15 + 0.7 * u(1)) * r.dims[1], (0.15 + 0.7 * u(2)) * r.dims[2],
                     (0.05 + 0.12 * u(3)) * size, 0.4 + 0.6 * u(4)});
  }
  return bumps;
}

// Smooth step from 0 (d <= -w) to 1 (d >= w).
double smoothStep(double d, double w) {
  const double s = std::clamp(0.5 + 0.5 * d / w, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

// The field in [0, 1] at voxel (x, y, z), before noise.
double phantom(const Dims& dims, double x, double y, double z) {
  const double s = static_cast<double>(*std::min_element(dims.begin(), dims.end()));
  const double nx = (x - 0.5 * (dims[0] - 1)) / s, ny = (y - 0.5 * (dims[1] - 1)) / s,
               nz = (z - 0.5 * (dims[2] - 1)) / s;
  const double outer = std::sqrt(nx * nx / 0.16 + ny * ny / 0.12 + nz * nz / 0.16) - 1.0;  // shell surface
  const double inner = std::sqrt(nx * nx + ny * ny + nz * nz) / 0.17 - 1.0;                // cavity surface
  const double edge = 1.2 / s;
  const double background = 0.25, shell = 0.62, cap = 0.9;
  const double inShell = smoothStep(-outer, edge * 3) * smoothStep(inner, edge * 3);
  const double capWeight = smoothStep(ny - 0.12, edge * 4);
  return background + inShell * ((shell - background) + capWeight * (cap - shell));
}

template <class T> void fill(Volume& v, const GenerateRecipe& r, const std::vector<Bump>& bumps) {
  T* out = v.data<T>();
  const double top = std::is_floating_point_v<T> ? 1.0 : static_cast<double>(std::numeric_limits<T>::max());
  const int64_t X = v.dims[0], Y = v.dims[1];
  tbb::parallel_for(int64_t(0), v.voxelCount(), [&](int64_t i) {
    const double x = static_cast<double>(i % X), y = static_cast<double>((i / X) % Y),
                 z = static_cast<double>(i / (X * Y));
    const double jitter = unitInterval(mixBits(r.seed ^ (static_cast<uint64_t>(i) * 0x2545f4914f6cdd1dull)));
    double f = 0;
    if (r.name == "noise") {
      out[i] = static_cast<T>(std::floor(jitter * r.levels) * (r.levels > 1 ? top / (r.levels - 1) : 0));
      return;
    }
    if (r.name == "phantom") {
      f = phantom(v.dims, x, y, z);
    } else {
      for (const Bump& b : bumps) {
        const double dx = x - b.cx, dy = y - b.cy, dz = z - b.cz;
        f += b.height * std::exp(-(dx * dx + dy * dy + dz * dz) / (2 * b.sigma * b.sigma));
      }
      f = std::min(f, 1.0);
    }
    f = std::clamp(f + r.noise * (2 * jitter - 1), 0.0, 1.0);
    out[i] = std::is_floating_point_v<T> ? static_cast<T>(f) : static_cast<T>(std::lround(f * top));
  });
}

}  // namespace

const std::vector<std::string>& recipeNames() {
  static const std::vector<std::string> names{"gaussians", "phantom", "noise"};
  return names;
}

Volume generateVolume(const GenerateRecipe& r, const WorkAfterLoad& work) {
  if (std::find(recipeNames().begin(), recipeNames().end(), r.name) == recipeNames().end())
    throw InputError("generate: unknown volume '" + r.name + "' (known: gaussians, phantom, noise)");
  if (r.name == "gaussians" && !(r.count >= 1 && r.count <= kMaxBumps))
    throw InputError("generate: --count must be between 1 and " + std::to_string(kMaxBumps) + " (got " +
                     std::to_string(r.count) + ")");
  if (r.name == "noise" && r.levels < 1) throw InputError("generate: --levels must be at least 1");
  if (!(r.noise >= 0 && r.noise <= 1)) throw InputError("generate: --noise must be in [0, 1]");
  Volume v = makeVolume(r.dims, r.type, "generated " + r.name, work);
  const std::vector<Bump> bumps = r.name == "gaussians" ? randomBumps(r) : std::vector<Bump>{};
  visitValues(v, [&](const auto* values) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(values)>>;
    fill<T>(v, r, bumps);
  });
  return v;
}

}  // namespace topovol
