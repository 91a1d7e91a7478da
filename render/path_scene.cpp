// A path scene from a scene's settings and the marcher's data.
#include <cmath>

#include "render/path_sampling.h"
#include "render/path_tracer.h"

namespace topovol {

PathScene pathScene(const MarchScene& march, const std::vector<const TransferFunction*>& functions, double lo,
                    double hi, double voxelLength, const RenderSettings& settings, std::vector<TransferTable>& tables) {
  PathScene s;
  tables.clear();
  Medium& m = s.medium;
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
  m.perWorldUnit = settings.path.densityScale / voxelLength;
  m.majorant = leafMajorants(*m.pool, *m.tableOfSegment, *m.tableOfLeaf, tables, m.hierarchy != nullptr);
  for (float& x : m.majorant) x = float(x * m.perWorldUnit);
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
  return s;
}

}  // namespace topovol
