// Transfer-function and group edits on a Scene.
#include "render/scene/scene_edit.h"

#include <algorithm>

#include "render/scene/scene_segments.h"

namespace topovol {

size_t addOpacityPoint(TransferFunction& tf, double value, double opacity) {
  const auto at = std::upper_bound(tf.opacity.begin(), tf.opacity.end(), value,
                                   [](double v, const OpacityPoint& p) { return v < p.value; });
  const auto inserted = tf.opacity.insert(at, {value, std::clamp(opacity, 0.0, 1.0)});
  return size_t(inserted - tf.opacity.begin());
}

void moveOpacityPoint(TransferFunction& tf, size_t i, double value, double opacity) {
  auto& points = tf.opacity;
  if (i >= points.size()) return;
  if (i > 0) value = std::max(value, points[i - 1].value);
  if (i + 1 < points.size()) value = std::min(value, points[i + 1].value);
  points[i] = {value, std::clamp(opacity, 0.0, 1.0)};
}

bool removeOpacityPoint(TransferFunction& tf, size_t i) {
  if (tf.opacity.size() <= 1 || i >= tf.opacity.size()) return false;
  tf.opacity.erase(tf.opacity.begin() + std::ptrdiff_t(i));
  return true;
}

bool setColorMap(TransferFunction& tf, const std::string& name, double lo, double hi) {
  std::vector<ColorPoint> points;
  if (!namedColorMap(name, lo, hi, points)) return false;
  tf.color = std::move(points);
  tf.colorMapName = name;
  return true;
}

TransferFunction rampTransferFunction(double lo, double hi) {
  TransferFunction tf;
  tf.opacity = {{lo, 0}, {lo + 0.1 * (hi - lo), 0}, {hi, 0.2}};
  if (hi <= lo) tf.opacity = {{lo, 0.2}};  // a constant volume: one point
  setColorMap(tf, "viridis", lo, hi);
  return tf;
}

GroupId addGroup(Scene& scene, const std::string& name) {
  scene.groups.push_back({name, {}, scene.defaultTransferFunction});
  return GroupId::group(scene.groups.size() - 1);
}

bool renameGroup(Scene& scene, GroupId group, const std::string& name) {
  if (group.isDefault() || group.index() >= scene.groups.size() || name.empty() || name == "default") return false;
  for (const SegmentGroup& g : scene.groups)
    if (g.name == name) return false;
  scene.groups[group.index()].name = name;
  return true;
}

void assignSegments(Scene& scene, GroupId group, const std::vector<uint32_t>& segments) {
  auto listed = [&](uint32_t id) { return std::find(segments.begin(), segments.end(), id) != segments.end(); };
  for (SegmentGroup& g : scene.groups) std::erase_if(g.segments, listed);
  if (group.isDefault() || group.index() >= scene.groups.size()) return;
  std::vector<uint32_t>& to = scene.groups[group.index()].segments;
  to.insert(to.end(), segments.begin(), segments.end());
  std::sort(to.begin(), to.end());
  to.erase(std::unique(to.begin(), to.end()), to.end());
}

std::vector<uint32_t> segmentsOfGroup(const Scene& scene, GroupId group, size_t segmentCount) {
  const std::vector<GroupId> groups = segmentGroups(scene, segmentCount);
  std::vector<uint32_t> out;
  for (uint32_t id = 0; id < segmentCount; ++id)
    if (groups[id] == group) out.push_back(id);
  return out;
}

}  // namespace topovol
