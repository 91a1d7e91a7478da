// Per-segment transfer-function groups and visibility from a scene's groups and hidden list.
#include "render/scene/scene_segments.h"

#include <utility>

#include <string>

namespace topovol {

std::vector<GroupId> segmentGroups(const Scene& scene, size_t segmentCount) {
  auto check = [&](uint32_t id, const std::string& where) {
    if (id >= segmentCount)
      throw InputError(scene.file + ": " + where + ": segment " + std::to_string(id) + " does not exist (" +
                       std::to_string(segmentCount) + " segments at this threshold)");
  };
  std::vector<GroupId> groups(segmentCount);
  for (size_t g = 0; g < scene.groups.size(); ++g)
    for (uint32_t id : scene.groups[g].segments) {
      const std::string where = "groups[" + std::to_string(g) + "].segments";
      check(id, where);
      if (!groups[id].isDefault() && groups[id] != GroupId::group(g))
        throw InputError(scene.file + ": " + where + ": segment " + std::to_string(id) + " is already in groups[" +
                         std::to_string(groups[id].index()) + "]");
      groups[id] = GroupId::group(g);
    }
  for (uint32_t id : scene.hidden) check(id, "hidden");
  return groups;
}

std::vector<char> shownSegments(const Scene& scene, size_t segmentCount) {
  std::vector<char> shown(segmentCount, 1);
  for (uint32_t id : scene.hidden)
    if (id < segmentCount) shown[id] = 0;
  return shown;
}

const TransferFunction& groupTransferFunction(const Scene& scene, GroupId g) {
  return g.isDefault() ? scene.defaultTransferFunction : scene.groups[g.index()].transferFunction;
}

TransferFunction& groupTransferFunction(Scene& scene, GroupId g) {
  return const_cast<TransferFunction&>(groupTransferFunction(std::as_const(scene), g));
}

const std::string& groupName(const Scene& scene, GroupId g) {
  static const std::string none;
  return g.isDefault() ? none : scene.groups[g.index()].name;
}

}  // namespace topovol
