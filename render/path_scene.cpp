// A path scene from a scene's settings and the marcher's data.
#include <algorithm>
#include <cmath>

#include "render/path_sampling.h"
#include "render/path_tracer.h"

namespace topovol {

namespace {

// Medium::visibleLo and visibleHi from the regions' boxes.
void visibleBox(Medium& m) {
  const BrickPool& pool = *m.pool;
  m.visibleLo = {INFINITY, INFINITY, INFINITY};
  m.visibleHi = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t region = 0; region < m.regionBox.size(); ++region) {
    if (m.regionBox[region] == kNoRegionBox) continue;
    const std::array<int, 3> r = regionOffset(int(region % kRegionsPerLeaf));
    const std::array<int32_t, 3>& o = pool.leaves[region / kRegionsPerLeaf].origin;
    Vec3 lo, hi;
    regionBoxBounds(m.regionBox[region], {o[0] + r[0], o[1] + r[1], o[2] + r[2]}, lo, hi);
    for (int a = 0; a < 3; ++a) {
      m.visibleLo[a] = std::min(m.visibleLo[a], std::max(lo[a], -0.5));
      m.visibleHi[a] = std::max(m.visibleHi[a], std::min(hi[a], double(pool.dims[a]) - 0.5));
    }
  }
}

}  // namespace

Medium pathMedium(const MarchScene& march, const std::vector<const TransferFunction*>& functions, double lo,
                  double hi, double perWorldUnit, std::vector<TransferTable>& tables) {
  Medium m;
  tables.clear();
  for (const TransferFunction* tf : functions) {
    tables.emplace_back(*tf, lo, hi, 1.0f);
    m.g.push_back(float(tf->g));
    m.emission.push_back(float(tf->emission));
  }
  m.pool = march.pool;
  m.tableOfSegment = march.tableOfSegment;
  m.tableOfLeaf = march.tableOfLeaf;
  m.hierarchy = march.hierarchy;
  m.uniformCorners = march.uniformCorners;
  m.tables = &tables;
  m.perWorldUnit = perWorldUnit;
  MediumBounds bounds = mediumBounds(*m.pool, *m.tableOfSegment, *m.tableOfLeaf, tables, m.hierarchy, m.uniformCorners);
  m.visibleCells = std::move(bounds.visibleCells);
  m.majorant = std::move(bounds.majorant);
  m.regionBox = std::move(bounds.box);
  for (float& x : m.majorant) x = float(x * m.perWorldUnit);
  m.regionDistance = regionDistances(*m.pool, m.majorant);
  visibleBox(m);
  return m;
}

PathScene pathScene(const MarchScene& march, const Medium& medium, const RenderSettings& settings,
                    const EnvironmentMap* skyMap) {
  PathScene s;
  s.medium = medium;
  s.origin = march.origin;
  s.spacing = march.spacing;
  s.maxBounces = settings.path.maxBounces;
  PathLights& l = s.lights;
  const PathSettings& p = settings.path;
  for (int c = 0; c < 3; ++c) {
    l.sun[c] = float(p.sun[c]);
    l.skyTop[c] = float(p.skyTop[c]);
    l.skyBottom[c] = float(p.skyBottom[c]);
    l.background[c] = srgbToLinear(float(settings.background[c]));
  }
  const auto& towards = settings.light.direction;  // the light travels along it
  l.towardsSun = normalized(Vec3{-towards[0], -towards[1], -towards[2]});
  l.cosSunRadius = std::cos(p.sunRadiusDegrees * path::kPi / 180);
  l.skyVisible = p.skyVisible;
  l.skyMap = skyMap;
  l.skyStrength = float(p.skyStrength);
  l.cosSkyTurn = std::cos(p.skyRotationDegrees * path::kPi / 180);
  l.sinSkyTurn = std::sin(p.skyRotationDegrees * path::kPi / 180);
  return s;
}

}  // namespace topovol
