// Face and body saddles of the trilinear interpolant, and the corners each one's lobes reach.
#include "topology/interpolant_saddles.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "topology/vertex_order.h"

namespace topovol {

namespace {

// f(x, y, z) = a + b x + c y + d z + e xy + g xz + h yz + k xyz over the unit cell, from its
// corner values (corner bit 0 = x, 1 = y, 2 = z).
struct Trilinear {
  double a, b, c, d, e, g, h, k;
  explicit Trilinear(const std::array<double, 8>& f)
      : a(f[0]),
        b(f[1] - f[0]),
        c(f[2] - f[0]),
        d(f[4] - f[0]),
        e(f[3] - f[1] - f[2] + f[0]),
        g(f[5] - f[1] - f[4] + f[0]),
        h(f[6] - f[2] - f[4] + f[0]),
        k(f[7] - f[3] - f[5] - f[6] + f[1] + f[2] + f[4] - f[0]) {}
  double at(const std::array<double, 3>& p) const {
    const auto [x, y, z] = p;
    return a + b * x + c * y + d * z + e * x * y + g * x * z + h * y * z + k * x * y * z;
  }
};

// A body saddle: its position in the cell and its offset from the point where the interpolant's
// cross terms vanish, in which f - f(saddle) = k (X Y W + ...) takes a simple form.
struct BodyPoint {
  std::array<double, 3> position, offset;
};

// Shifting the origin to (-h/k, -g/k, -e/k) turns f into k XYZ + A X + B Y + C Z + const, whose
// gradient vanishes where XYZ = P with P^2 = -ABC / k^3: two saddles, P = +-sqrt. Each is kept
// only if it lies strictly inside the cell.
bool bodySaddle(const Trilinear& t, double sign, BodyPoint& out) {
  if (t.k == 0) return false;
  const double A = t.b - t.e * t.g / t.k, B = t.c - t.e * t.h / t.k, C = t.d - t.g * t.h / t.k;
  const double p2 = -A * B * C / (t.k * t.k * t.k);
  if (!(p2 > 0) || !std::isfinite(p2)) return false;
  const double P = sign * std::sqrt(p2);
  out.offset = {-t.k * P / A, -t.k * P / B, -t.k * P / C};
  const std::array<double, 3> origin{-t.h / t.k, -t.g / t.k, -t.e / t.k};
  for (int axis = 0; axis < 3; ++axis) {
    out.position[axis] = origin[axis] + out.offset[axis];
    if (!(out.position[axis] > 0 && out.position[axis] < 1)) return false;
  }
  return true;
}

// The face normal to `normal`: its two in-plane axes u < v and its corners (0, u, v, uv) as cell
// corners.
struct Face {
  int u, v;
  std::array<int, 4> corners;
  explicit Face(int normal)
      : u(normal == 0 ? 1 : 0), v(normal == 2 ? 1 : 2), corners{0, 1 << u, 1 << v, (1 << u) | (1 << v)} {}
};

// Divides the values by their largest magnitude, so that the products below cannot overflow even
// for values near the type's limits; returns that magnitude (1 if all are zero).
template <std::size_t N> double normalize(std::array<double, N>& f) {
  double scale = 0;
  for (double x : f) scale = std::max(scale, std::abs(x));
  if (scale == 0) return 1;
  for (double& x : f) x /= scale;
  return scale;
}

template <class T> class SaddleFinder {
 public:
  SaddleFinder(const Volume& volume, const T* values) : dims_(volume.dims), values_(values) {}

  // The saddles of the faces and cells whose base vertex lies in slab z, in a fixed order.
  void findInSlab(int64_t z, std::vector<InterpolantSaddle>& out) const {
    for (int64_t y = 0; y < dims_[1]; ++y)
      for (int64_t x = 0; x < dims_[0]; ++x) {
        const std::array<int64_t, 3> p{x, y, z};
        const auto base = static_cast<int32_t>(x + dims_[0] * (y + dims_[1] * z));
        // A constant cell (most of a scan's background) has no saddle: under the vertex order
        // neither diagonal of a constant face comes before the other.
        if (fits(p, -1) && isConstantCell(base)) continue;
        for (int normal = 0; normal < 3; ++normal)
          if (fits(p, normal)) faceSaddle(base, normal, out);
        if (fits(p, -1)) bodySaddles(base, out);
      }
  }

 private:
  // True if the face normal to `normal` (or the cell, for -1) at p lies inside the grid.
  bool fits(const std::array<int64_t, 3>& p, int normal) const {
    for (int axis = 0; axis < 3; ++axis)
      if (axis != normal && p[axis] + 1 >= dims_[axis]) return false;
    return true;
  }

  int32_t vertex(int32_t base, int corner) const { return cornerVertex(dims_, base, corner); }
  bool isConstantCell(int32_t base) const {
    const T first = values_[base];
    for (int c = 1; c < 8; ++c)
      if (!(values_[vertex(base, c)] == first)) return false;
    return true;
  }
  bool before(int32_t a, int32_t b) const { return precedes(a, values_[a], b, values_[b]); }
  // Of two corners, the one earlier (or later) in the vertex order.
  int earlier(int32_t base, int c0, int c1) const { return before(vertex(base, c0), vertex(base, c1)) ? c0 : c1; }
  int later(int32_t base, int c0, int c1) const { return earlier(base, c0, c1) == c0 ? c1 : c0; }

  // A face is ambiguous when both corners of one diagonal come before both of the other; its
  // bilinear saddle, f0 - (f0 - f1)(f0 - f2) / D, then joins the low pair and the high pair.
  void faceSaddle(int32_t base, int normal, std::vector<InterpolantSaddle>& out) const {
    const std::array<int, 4> corner = Face(normal).corners;
    int lowA = corner[0], lowB = corner[3], highA = corner[1], highB = corner[2];
    if (before(vertex(base, later(base, highA, highB)), vertex(base, earlier(base, lowA, lowB)))) {
      std::swap(lowA, highA);
      std::swap(lowB, highB);
    }
    if (!before(vertex(base, later(base, lowA, lowB)), vertex(base, earlier(base, highA, highB)))) return;
    InterpolantSaddle s;
    s.baseVertex = base;
    s.kind = static_cast<SaddleKind>(normal);
    s.lowerCorners = static_cast<uint8_t>((1 << lowA) | (1 << lowB));
    s.upperCorners = static_cast<uint8_t>((1 << highA) | (1 << highB));
    std::array<double, 4> f;
    for (int i = 0; i < 4; ++i) f[i] = static_cast<double>(values_[vertex(base, corner[i])]);
    const double scale = normalize(f);
    const double D = f[0] - f[1] - f[2] + f[3];
    s.value = (D == 0 ? f[0] : f[0] - (f[0] - f[1]) * (f[0] - f[2]) / D) * scale;
    if (placeBetweenCorners(s)) out.push_back(s);
  }

  // Along the 12 cell edges: the axis-parallel lines through a body saddle lie in its level set,
  // and on each quarter-plane between them f - f(saddle) = k X_a (y - y_s)(z - z_s) keeps one
  // sign. So the point where such a line meets an edge is below the saddle exactly when that
  // product is negative, and then the edge's lower end is reached by a path below the saddle
  // (through the quarter-plane, then along the edge); likewise above. The two lower lobes of a
  // join-type saddle are the two octants with all three quarter-planes below.
  void bodySaddles(int32_t base, std::vector<InterpolantSaddle>& out) const {
    std::array<double, 8> f;
    for (int c = 0; c < 8; ++c) f[c] = static_cast<double>(values_[vertex(base, c)]);
    const double scale = normalize(f);
    const Trilinear t(f);
    for (const double sign : {1.0, -1.0}) {
      BodyPoint b;
      if (!bodySaddle(t, sign, b)) continue;
      InterpolantSaddle s;
      s.baseVertex = base;
      s.kind = sign > 0 ? SaddleKind::BodyPlus : SaddleKind::BodyMinus;
      s.value = t.at(b.position) * scale;
      bool degenerate = false;
      for (int axis = 0; axis < 3; ++axis) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        for (int bits = 0; bits < 4; ++bits) {
          const int q1 = bits & 1, q2 = bits >> 1;
          const double side = t.k * b.offset[axis] * (q1 - b.position[a1]) * (q2 - b.position[a2]);
          const int end0 = (q1 << a1) | (q2 << a2), end1 = end0 | (1 << axis);
          if (side < 0)
            s.lowerCorners |= static_cast<uint8_t>(1 << earlier(base, end0, end1));
          else if (side > 0)
            s.upperCorners |= static_cast<uint8_t>(1 << later(base, end0, end1));
          else
            degenerate = true;
        }
      }
      if (!degenerate && placeBetweenCorners(s)) out.push_back(s);
    }
  }

  // Clamps the saddle's value between its lower and upper corners' (rounding can leave it just
  // outside); false if no value fits.
  bool placeBetweenCorners(InterpolantSaddle& s) const {
    if (s.lowerCorners == 0 || s.upperCorners == 0) return false;
    double highestLower = -INFINITY, lowestUpper = INFINITY;
    for (int c = 0; c < 8; ++c) {
      if (((s.lowerCorners | s.upperCorners) >> c & 1) == 0) continue;  // a face's other corners may lie outside
      const double value = static_cast<double>(values_[vertex(s.baseVertex, c)]);
      if (s.lowerCorners >> c & 1) highestLower = std::max(highestLower, value);
      if (s.upperCorners >> c & 1) lowestUpper = std::min(lowestUpper, value);
    }
    if (highestLower > lowestUpper) return false;
    s.value = std::isfinite(s.value) ? std::clamp(s.value, highestLower, lowestUpper) : highestLower;
    return true;
  }

  Dims dims_;
  const T* values_;
};

}  // namespace

std::vector<InterpolantSaddle> findInterpolantSaddles(const Volume& volume) {
  return visitValues(volume, [&](const auto* values) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(values)>>;
    const SaddleFinder<T> finder(volume, values);
    std::vector<std::vector<InterpolantSaddle>> slabs(static_cast<std::size_t>(volume.dims[2]));
    tbb::parallel_for(int64_t(0), volume.dims[2], [&](int64_t z) { finder.findInSlab(z, slabs[z]); });
    std::vector<InterpolantSaddle> all;
    std::size_t total = 0;
    for (const auto& slab : slabs) total += slab.size();
    all.reserve(total);
    for (const auto& slab : slabs) all.insert(all.end(), slab.begin(), slab.end());
    return all;
  });
}

std::array<double, 3> saddlePosition(const Volume& volume, const InterpolantSaddle& saddle) {
  const Dims& d = volume.dims;
  const int64_t base = saddle.baseVertex;
  const std::array<double, 3> corner{double(base % d[0]), double(base / d[0] % d[1]), double(base / (d[0] * d[1]))};
  std::array<double, 3> local{};
  if (saddle.kind == SaddleKind::BodyPlus || saddle.kind == SaddleKind::BodyMinus) {
    std::array<double, 8> f;
    for (int c = 0; c < 8; ++c) f[c] = volume.valueAt(cornerVertex(d, saddle.baseVertex, c));
    normalize(f);
    BodyPoint b;
    bodySaddle(Trilinear(f), saddle.kind == SaddleKind::BodyPlus ? 1 : -1, b);
    local = b.position;
  } else {
    const Face face(static_cast<int>(saddle.kind));
    std::array<double, 4> f;
    for (int i = 0; i < 4; ++i) f[i] = volume.valueAt(cornerVertex(d, saddle.baseVertex, face.corners[i]));
    normalize(f);
    const double D = f[0] - f[1] - f[2] + f[3];
    local[face.u] = D == 0 ? 0.5 : (f[0] - f[2]) / D;
    local[face.v] = D == 0 ? 0.5 : (f[0] - f[1]) / D;
  }
  return {corner[0] + local[0], corner[1] + local[1], corner[2] + local[2]};
}

}  // namespace topovol
