// A path scene from a scene's settings and the marcher's data.
#include <algorithm>
#include <cmath>

#include "render/path_sampling.h"
#include "render/path_tracer.h"

namespace topovol {

namespace {

// Medium::visibleLo and visibleHi from the majorants.
void visibleBox(Medium& m) {
  const BrickPool& pool = *m.pool;
  m.visibleLo = {INFINITY, INFINITY, INFINITY};
  m.visibleHi = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t region = 0; region < m.majorant.size(); ++region) {
    if (!(m.majorant[region] > 0)) continue;
    const size_t i = region % kRegionsPerLeaf;
    const std::array<size_t, 3> r{i % kRegionsPerAxis, i / kRegionsPerAxis % kRegionsPerAxis,
                                  i / (kRegionsPerAxis * kRegionsPerAxis)};
    for (int a = 0; a < 3; ++a) {
      const double origin = pool.leaves[region / kRegionsPerLeaf].origin[a] + double(kRegionSide * r[a]);
      m.visibleLo[a] = std::min(m.visibleLo[a], std::max(origin - 0.5, -0.5));
      m.visibleHi[a] = std::max(m.visibleHi[a], std::min(origin + kRegionSide - 0.5, double(pool.dims[a]) - 0.5));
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
  m.majorant = regionMajorants(*m.pool, *m.tableOfSegment, *m.tableOfLeaf, tables, m.hierarchy);
  for (float& x : m.majorant) x = float(x * m.perWorldUnit);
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
