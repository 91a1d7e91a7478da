// The marcher's sample batches over SIMD lanes, compiled once per instruction set (Highway's
// foreach_target) and dispatched at run time. Every lane repeats the per-sample loop's operations
// (render/ray_sample.h, lighting.h, transfer_table.h) in their order and precision, without fused
// multiply-adds (this file is built with -ffp-contract=off), so each instruction set gives the same
// bits; per lane they call the scalar code for the table's entries (interpolate) and the rare
// branches (gradients by six reads near a block's faces, a specular power that is not whole).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/sample_batch.cpp"
#include <hwy/foreach_target.h>  // (includes this file again, once per target)
#include <hwy/highway.h>

#include "render/ray_sample.h"
#include "render/visible_cells.h"
#include "render/sample_batch.h"

HWY_BEFORE_NAMESPACE();
namespace topovol::march::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::CappedTag<double, kBatchLanes>;  // positions and lighting
using DF = hn::Rebind<float, D>;                  // values: as many lanes
using DI = hn::Rebind<int32_t, D>;
using VD = hn::Vec<D>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// A mask over the double lanes as one over the float lanes (Highway rebinds masks only between
// lanes of one size).
hn::Mask<DF> floatMask(hn::Mask<D> m) {
  return hn::Ne(hn::DemoteTo(DF(), hn::IfThenElseZero(m, hn::Set(D(), 1.0))), hn::Zero(DF()));
}

VF lerp(VF a, VF b, VF f) { return hn::Add(hn::Mul(a, hn::Sub(hn::Set(DF(), 1.0f), f)), hn::Mul(b, f)); }

// Four consecutive values of the pool along x from `index`: for bytes one 4-byte load per lane
// (masked apart; the pool keeps kBlockSlack bytes past its last block; x86 is little-endian), for
// floats read one by one.
struct Row {
  VI index, word;
};
Row rowAt(const BatchBlocks& blocks, VI index) {
  Row row{index, index};
  if (!blocks.floats) row.word = hn::GatherOffset(DI(), reinterpret_cast<const int32_t*>(blocks.bytes), index);
  return row;
}
VF valueOf(const BatchBlocks& blocks, const Row& row, int x) {  // x in 0..3
  if (blocks.floats) return hn::GatherIndex(DF(), blocks.floats, hn::Add(row.index, hn::Set(DI(), x)));
  return hn::ConvertTo(DF(), hn::And(hn::ShiftRightSame(row.word, 8 * x), hn::Set(DI(), 0xFF)));
}

// A position in a leaf's block split into its cell's first value (an index into the pool's
// values) and the fractions within the cell.
struct Cell {
  VI index;
  VF fx, fy, fz;
};
Cell cellAt(VI leaf, VF qx, VF qy, VF qz, const BatchBlocks& blocks) {
  const VI ix = hn::ConvertTo(DI(), qx), iy = hn::ConvertTo(DI(), qy), iz = hn::ConvertTo(DI(), qz);
  const VI s = hn::Set(DI(), blocks.side);
  const VI inBlock = hn::Add(ix, hn::Mul(s, hn::Add(iy, hn::Mul(s, iz))));
  return {hn::Add(hn::Mul(leaf, hn::Set(DI(), int32_t(blocks.blockSize))), inBlock),
          hn::Sub(qx, hn::ConvertTo(DF(), ix)), hn::Sub(qy, hn::ConvertTo(DF(), iy)), hn::Sub(qz, hn::ConvertTo(DF(), iz))};
}

// As trilinear().
VF trilinearAt(const BatchBlocks& blocks, const Cell& c) {
  const int dy = blocks.side, dz = blocks.side * blocks.side;
  auto row = [&](int offset) { return rowAt(blocks, hn::Add(c.index, hn::Set(DI(), offset))); };
  const Row r00 = row(0), r10 = row(dy), r01 = row(dz), r11 = row(dz + dy);
  auto along = [&](const Row& r) { return lerp(valueOf(blocks, r, 0), valueOf(blocks, r, 1), c.fx); };
  return lerp(lerp(along(r00), along(r10), c.fy), lerp(along(r01), along(r11), c.fy), c.fz);
}

// As gradientAt()'s one read of 32 voxels (every lane inside its range), in 12 rows of four: the
// rows through the cell's four x edges from x - 1, and the rows from x at y - 1, y + 2, z - 1, z + 2.
std::array<VD, 3> gradientAt(const BatchBlocks& blocks, const Cell& c, const Vec3& spacing) {
  const int sy = blocks.side, sz = blocks.side * blocks.side;
  auto row = [&](int x, int y, int z) { return rowAt(blocks, hn::Add(c.index, hn::Set(DI(), x + sy * y + sz * z))); };
  const Row x00 = row(-1, 0, 0), x10 = row(-1, 1, 0), x01 = row(-1, 0, 1), x11 = row(-1, 1, 1);
  const Row yLow0 = row(0, -1, 0), yLow1 = row(0, -1, 1), yHigh0 = row(0, 2, 0), yHigh1 = row(0, 2, 1);
  const Row zLow0 = row(0, 0, -1), zLow1 = row(0, 1, -1), zHigh0 = row(0, 0, 2), zHigh1 = row(0, 1, 2);
  auto at = [&](int x, int y, int z) {
    if (y >= 0 && y <= 1 && z >= 0 && z <= 1) {
      const Row& r = y ? (z ? x11 : x10) : (z ? x01 : x00);
      return valueOf(blocks, r, x + 1);
    }
    if (z >= 0 && z <= 1) return valueOf(blocks, y < 0 ? (z ? yLow1 : yLow0) : (z ? yHigh1 : yHigh0), x);
    return valueOf(blocks, z < 0 ? (y ? zLow1 : zLow0) : (y ? zHigh1 : zHigh0), x);
  };
  auto acrossX = [&](int x) { return lerp(lerp(at(x, 0, 0), at(x, 1, 0), c.fy), lerp(at(x, 0, 1), at(x, 1, 1), c.fy), c.fz); };
  auto acrossY = [&](int y) { return lerp(lerp(at(0, y, 0), at(1, y, 0), c.fx), lerp(at(0, y, 1), at(1, y, 1), c.fx), c.fz); };
  auto acrossZ = [&](int z) { return lerp(lerp(at(0, 0, z), at(1, 0, z), c.fx), lerp(at(0, 1, z), at(1, 1, z), c.fx), c.fy); };
  auto difference = [&](VF m1, VF p0, VF p1, VF p2, VF f, double h) {
    const VD up = hn::PromoteTo(D(), lerp(p1, p2, f)), down = hn::PromoteTo(D(), lerp(m1, p0, f));
    return hn::Div(hn::Sub(up, down), hn::Set(D(), 2 * h));
  };
  return {difference(acrossX(-1), acrossX(0), acrossX(1), acrossX(2), c.fx, spacing[0]),
          difference(acrossY(-1), acrossY(0), acrossY(1), acrossY(2), c.fy, spacing[1]),
          difference(acrossZ(-1), acrossZ(0), acrossZ(1), acrossZ(2), c.fz, spacing[2])};
}

VD dotWith(const std::array<VD, 3>& g, const Vec3& v) {
  return hn::Add(hn::Add(hn::Mul(g[0], hn::Set(D(), v[0])), hn::Mul(g[1], hn::Set(D(), v[1]))),
                 hn::Mul(g[2], hn::Set(D(), v[2])));
}

// As SpecularPower::operator() for a whole exponent.
VF wholePower(VF x, const SpecularPower& power) {
  const auto shown = hn::Gt(x, hn::Set(DF(), power.below()));
  x = hn::IfThenElse(shown, x, hn::Set(DF(), 1.0f));  // (no subnormal squares in the lanes left out)
  VF out = hn::Set(DF(), 1.0f);
  for (unsigned n = power.whole();; x = hn::Mul(x, x)) {
    if (n & 1) out = hn::Mul(out, x);
    if (!(n >>= 1)) break;
  }
  return hn::IfThenElseZero(shown, out);
}

// As blinnPhong(): the factor and term of the lanes' lighting, and (for a power that is not
// whole) n.h and the lit lanes.
std::pair<VF, VF> lightingOf(const std::array<VD, 3>& g, const BatchShading& s, float* nhOut, uint8_t* litBits) {
  const VD norm = hn::Sqrt(hn::Add(hn::Add(hn::Mul(g[0], g[0]), hn::Mul(g[1], g[1])), hn::Mul(g[2], g[2])));
  const auto lit = floatMask(hn::And(hn::Gt(norm, hn::Zero(D())), hn::IsFinite(norm)));
  const VD inverse = hn::Div(hn::Set(D(), 1.0), norm);
  const VF nl = hn::DemoteTo(DF(), hn::Mul(hn::Abs(dotWith(g, s.towardsLight)), inverse));
  const VF nh = hn::DemoteTo(DF(), hn::Mul(hn::Abs(dotWith(g, s.halfway)), inverse));
  const VF diffuse = hn::Add(hn::Set(DF(), s.ambient), hn::Mul(hn::Set(DF(), s.diffuse), nl));
  VF specular = hn::Zero(DF());
  if (s.specular > 0 && s.power->whole()) specular = hn::Mul(hn::Set(DF(), s.specular), wholePower(nh, *s.power));
  hn::StoreU(nh, DF(), nhOut);
  hn::StoreMaskBits(DF(), lit, litBits);
  return {hn::IfThenElse(lit, diffuse, hn::Set(DF(), 1.0f)), hn::IfThenElseZero(lit, specular)};
}

// The table's lookup() for `count` lanes into out[]: where the values fall in the entries over
// the lanes, then each lane's entries interpolated.
void lookupAt(const TransferTable& table, VF value, int count, Rgba* out) {
  const TransferTable::Layout t = table.layout();
  VD x = hn::Mul(hn::Sub(hn::PromoteTo(D(), value), hn::Set(D(), t.lo)), hn::Set(D(), t.scale));
  x = hn::IfThenElse(hn::Gt(x, hn::Zero(D())), hn::IfThenElse(hn::Lt(x, hn::Set(D(), t.last)), x, hn::Set(D(), t.last)),
                     hn::Zero(D()));
  const VD whole = hn::Floor(x);  // (x >= 0: the truncation lookup() takes)
  alignas(64) std::array<float, kBatchLanes> fraction;
  alignas(64) std::array<int32_t, kBatchLanes> entry;
  hn::StoreU(hn::DemoteTo(DF(), hn::Sub(x, whole)), DF(), fraction.data());
  hn::StoreU(hn::DemoteTo(DI(), whole), DI(), entry.data());
  for (int l = 0; l < count; ++l) out[l] = table.interpolate(entry[l], fraction[l]);
}

// The run's samples `first` on, a vector of them; false once the run has ended (at the first lane
// outside it). All over the lanes: positions, leaves (that of the nearest voxel, as nearestVoxel
// and leafOf find it, gathered), whether the leaf takes the run's table, and mayBeVisible.
bool stepLanes(const SampleRun& run, int first, RunSamples& out) {
  const D d;
  const DI di;
  const int n = int(hn::Lanes(d));
  const VD t = hn::Mul(hn::Add(hn::Add(hn::Set(d, double(run.k + first)), hn::Iota(d, 0.0)), hn::Set(d, run.offset)),
                       hn::Set(d, run.step));
  auto in = floatMask(hn::Lt(t, hn::Set(d, run.end)));
  std::array<VF, 3> q;
  std::array<VI, 3> c;
  const VF blockLo = hn::Set(DF(), float(run.reach - 1)), blockHi = hn::Set(DF(), float(run.side - 1 - run.reach));
  for (int a = 0; a < 3; ++a) {
    const VD p = hn::Add(hn::Set(d, run.org[a]), hn::Mul(t, hn::Set(d, run.d[a])));
    // The nearest voxel, clamped to the volume, and its leaf's block origin.
    const VD v = hn::Min(hn::Max(hn::Sub(hn::Floor(hn::Add(p, hn::Set(d, 1.5))), hn::Set(d, 1.0)), hn::Zero(d)),
                         hn::Set(d, run.dims[a] - 1));
    const VD leafOrigin = hn::Mul(hn::Floor(hn::Mul(v, hn::Set(d, 1.0 / kBrickSide))), hn::Set(d, double(kBrickSide)));
    c[a] = hn::DemoteTo(di, hn::Mul(leafOrigin, hn::Set(d, 1.0 / kBrickSide)));
    q[a] = hn::DemoteTo(DF(), hn::Sub(p, hn::Sub(leafOrigin, hn::Set(d, double(run.border)))));
    in = hn::And(in, hn::And(hn::Gt(q[a], blockLo), hn::Lt(q[a], blockHi)));
  }
  const VI region = hn::Add(c[0], hn::Mul(hn::Set(di, int32_t(run.leafDims[0])),
                                          hn::Add(c[1], hn::Mul(hn::Set(di, int32_t(run.leafDims[1])), c[2]))));
  hn::StoreU(q[0], DF(), &out.qx[first]), hn::StoreU(q[1], DF(), &out.qy[first]), hn::StoreU(q[2], DF(), &out.qz[first]);
  // The run takes the lanes up to the first outside it or in a leaf not of its table (read for the
  // lanes inside it only: the others' positions may lie anywhere).
  const auto inside = hn::RebindMask(di, in);
  const VI leaf = hn::GatherIndex(di, run.leafIndex, hn::IfThenElseZero(inside, region));
  const auto hasLeaf = hn::And(inside, hn::Gt(leaf, hn::Set(di, -1)));
  const VI leafOrZero = hn::IfThenElseZero(hasLeaf, leaf);
  const VI table = hn::GatherIndex(di, reinterpret_cast<const int32_t*>(run.tableOfLeaf), leafOrZero);
  uint8_t takenBits = 0;
  hn::StoreMaskBits(di, hn::And(hasLeaf, hn::Eq(table, hn::Set(di, int32_t(run.table)))), &takenBits);
  const int l = std::min(n, int(__builtin_ctz(~unsigned(takenBits))));
  hn::StoreU(leaf, di, &out.leaf[first]);
  const unsigned taken = (1u << l) - 1;
  out.count = first + l;
  if (!run.visibleCells) {
    out.visible |= taken << first;
    return l == n;
  }
  // As mayBeVisible: the bit of the lane's voxel cell in its leaf's words, or visible outside them.
  const VI low = hn::Set(di, run.border - 1);
  auto outside = hn::RebindMask(di, hn::Lt(q[0], hn::Zero(DF())));
  VI cell = hn::Zero(di);
  for (int a = 2; a >= 0; --a) {
    const VI x = hn::Sub(hn::ConvertTo(di, q[a]), low);
    outside = hn::Or(outside, hn::Or(hn::RebindMask(di, hn::Lt(q[a], hn::Zero(DF()))),
                                     hn::Or(hn::Lt(x, hn::Zero(di)), hn::Gt(x, hn::Set(di, kCornerCells - 1)))));
    cell = hn::Add(hn::Mul(cell, hn::Set(di, kCornerCells)), x);
  }
  cell = hn::IfThenZeroElse(outside, cell);
  using DU64 = hn::Rebind<uint64_t, D>;
  using DI64 = hn::Rebind<int64_t, D>;
  const VI word = hn::Add(hn::Mul(leafOrZero, hn::Set(di, kUniformWords)), hn::ShiftRight<6>(cell));
  const auto words = hn::BitCast(DU64(), hn::GatherIndex(DI64(), reinterpret_cast<const int64_t*>(run.visibleCells),
                                                         hn::PromoteTo(DI64(), word)));
  const auto bit = hn::BitCast(DU64(), hn::PromoteTo(DI64(), hn::And(cell, hn::Set(di, 63))));
  const auto set = hn::Ne(hn::And(hn::Shr(words, bit), hn::Set(DU64(), 1)), hn::Zero(DU64()));
  uint8_t setBits = 0, outsideBits = 0;
  hn::StoreMaskBits(DU64(), set, &setBits);
  hn::StoreMaskBits(di, outside, &outsideBits);
  out.visible |= (unsigned(setBits | outsideBits) & taken) << first;
  return l == n;
}

void StepRun(const SampleRun& run, RunSamples& out) {
  const int n = int(hn::Lanes(D()));
  out.count = 0, out.visible = 0;
  for (int first = 0; first < kBatchSamples && stepLanes(run, first, out); first += n) {
  }
}

// Queued samples `first` on, a vector of them (lanes past the queue's end read a safe position).
void evaluateLanes(const SampleQueue& queue, const BatchBlocks& blocks, const TransferTable& table,
                   const BatchShading& shading, int first, SampleValues& out) {
  const D d;
  const int n = int(hn::Lanes(d)), count = std::min(n, queue.count - first);
  const auto queued = hn::FirstN(DF(), size_t(count));
  const VF one = hn::Set(DF(), 1.0f);
  const std::array<VF, 3> q{hn::IfThenElse(queued, hn::LoadU(DF(), &queue.qx[first]), one),
                            hn::IfThenElse(queued, hn::LoadU(DF(), &queue.qy[first]), one),
                            hn::IfThenElse(queued, hn::LoadU(DF(), &queue.qz[first]), one)};
  const VI leaf = hn::IfThenElse(hn::RebindMask(DI(), queued), hn::LoadU(DI(), &queue.leaf[first]),
                                 hn::Set(DI(), queue.leaf[0]));
  const VF value = trilinearAt(blocks, cellAt(leaf, q[0], q[1], q[2], blocks));
  hn::StoreU(value, DF(), &out.value[first]);
  lookupAt(table, value, count, &out.color[first]);
  bool anyShown = false;
  for (int l = 0; l < count; ++l) anyShown |= out.color[first + l].alpha > 0;
  if (!shading.on || !anyShown) return;

  // Gradients: lanes within the 32-read range here, the others (near the block's faces) by six reads.
  const float last = float(blocks.side - 2);
  auto inside = queued;
  for (int a = 0; a < 3; ++a) inside = hn::And(inside, hn::And(hn::Ge(q[a], one), hn::Lt(q[a], hn::Set(DF(), last))));
  uint8_t insideBits = 0;
  hn::StoreMaskBits(DF(), inside, &insideBits);
  std::array<VF, 3> safe;
  for (int a = 0; a < 3; ++a) safe[a] = hn::IfThenElse(inside, q[a], one);
  std::array<VD, 3> g = gradientAt(blocks, cellAt(leaf, safe[0], safe[1], safe[2], blocks), shading.spacing);
  const unsigned all = (1u << count) - 1;
  if ((insideBits & all) != all) {
    alignas(64) std::array<std::array<double, kBatchLanes>, 3> gl;
    for (int a = 0; a < 3; ++a) hn::StoreU(g[a], d, gl[a].data());
    for (int l = 0; l < count; ++l) {
      if (insideBits >> l & 1) continue;
      const int j = first + l;
      const std::array<float, 3> qj{queue.qx[j], queue.qy[j], queue.qz[j]};
      const int64_t start = int64_t(queue.leaf[j]) * blocks.blockSize;
      const Vec3 six = blocks.floats ? gradientBySixReads(blocks.floats + start, blocks.side, qj, shading.spacing)
                                     : gradientBySixReads(blocks.bytes + start, blocks.side, qj, shading.spacing);
      for (int a = 0; a < 3; ++a) gl[a][l] = six[a];
    }
    for (int a = 0; a < 3; ++a) g[a] = hn::LoadU(d, gl[a].data());
  }
  alignas(64) std::array<float, kBatchLanes> nh, diffuse, specular;
  uint8_t litBits = 0;
  const auto [vDiffuse, vSpecular] = lightingOf(g, shading, nh.data(), &litBits);
  hn::StoreU(vDiffuse, DF(), diffuse.data()), hn::StoreU(vSpecular, DF(), specular.data());
  const bool byPowf = shading.specular > 0 && !shading.power->whole();
  for (int l = 0; l < count; ++l) {
    Lighting& light = out.light[first + l];
    light = {diffuse[l], specular[l]};
    if (byPowf && (litBits >> l & 1)) light.specular = shading.specular * (*shading.power)(nh[l]);
  }
}

int BatchLanes() { return int(hn::Lanes(D())); }
const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

void EvaluateQueue(const SampleQueue& queue, const BatchBlocks& blocks, const TransferTable& table,
                   const BatchShading& shading, SampleValues& out) {
  const int n = int(hn::Lanes(D()));
  for (int first = 0; first < queue.count; first += n) evaluateLanes(queue, blocks, table, shading, first, out);
}

}  // namespace topovol::march::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <atomic>
#include <stdexcept>

#include "render/renderer.h"

namespace topovol {
namespace march {

HWY_EXPORT(BatchLanes);
HWY_EXPORT(TargetName);
HWY_EXPORT(StepRun);
HWY_EXPORT(EvaluateQueue);

void stepRun(const SampleRun& run, RunSamples& out) { HWY_DYNAMIC_DISPATCH(StepRun)(run, out); }

void evaluateQueue(const SampleQueue& queue, const BatchBlocks& blocks, const TransferTable& table,
                   const BatchShading& shading, SampleValues& out) {
  HWY_DYNAMIC_DISPATCH(EvaluateQueue)(queue, blocks, table, shading, out);
}

namespace {
std::atomic<int> forced{-1};  // setSimdTarget's choice: -1 none made, 0 no batches, 1 batches

// The instruction sets compiled in that this machine runs, best first, with their Highway bits
// (taken before any choice narrows what Highway reports).
const std::vector<std::pair<std::string, int64_t>>& targetsHere() {
  static const std::vector<std::pair<std::string, int64_t>> targets = [] {
    std::vector<std::pair<std::string, int64_t>> out;
    for (const int64_t t : hwy::SupportedAndGeneratedTargets()) out.emplace_back(hwy::TargetName(t), t);
    return out;
  }();
  return targets;
}
}  // namespace

// By default batches run where the best target holds at least four doubles (AVX2, AVX-512): with
// two (SSE4) they cannot pay for the queue (README, "Renderer").
bool batchesOn() {
  const int choice = forced.load(std::memory_order_relaxed);
  if (choice >= 0) return choice;
  static const bool wide = HWY_DYNAMIC_DISPATCH(BatchLanes)() >= 4;
  return wide;
}

}  // namespace march

std::vector<std::string> simdTargets() {
  std::vector<std::string> names;
  for (const auto& [name, bits] : march::targetsHere()) names.push_back(name);
  return names;
}

std::string simdTarget() { return march::batchesOn() ? HWY_DYNAMIC_DISPATCH(march::TargetName)() : "none"; }

void setSimdTarget(const std::string& name) {
  const auto& targets = march::targetsHere();
  if (name.empty() || name == "none") {
    hwy::SetSupportedTargetsForTest(0);  // (0: what the machine supports)
    march::forced = name.empty() ? -1 : 0;
    return;
  }
  for (const auto& [target, bits] : targets)
    if (target == name) {
      hwy::SetSupportedTargetsForTest(bits);
      march::forced = 1;
      return;
    }
  std::string known;
  for (const auto& [target, bits] : targets) known += " " + target;
  throw std::invalid_argument("SIMD target '" + name + "' is not one of:" + known + " (or none)");
}

}  // namespace topovol
#endif
