// Per-segment transfer-function groups and visibility from a scene's groups and hidden list.
#include "render/scene/scene_segments.h"

#include <string>

namespace topovol {

std::vector<uint32_t> segmentGroups(const Scene& scene, size_t segmentCount) {
  auto check = [&](uint32_t id, const std::string& where) {
    if (id >= segmentCount)
      throw InputError(scene.file + ": " + where + ": segment " + std::to_string(id) + " does not exist (" +
                       std::to_string(segmentCount) + " segments at this threshold)");
  };
  std::vector<uint32_t> groups(segmentCount, 0);
  for (size_t g = 0; g < scene.groups.size(); ++g)
    for (uint32_t id : scene.groups[g].segments) {
      const std::string where = "groups[" + std::to_string(g) + "].segments";
      check(id, where);
      if (groups[id] != 0 && groups[id] != g + 1)
        throw InputError(scene.file + ": " + where + ": segment " + std::to_string(id) + " is already in groups[" +
                         std::to_string(groups[id] - 1) + "]");
      groups[id] = uint32_t(g + 1);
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

const TransferFunction& groupTransferFunction(const Scene& scene, uint32_t g) {
  return g == 0 ? scene.defaultTransferFunction : scene.groups[g - 1].transferFunction;
}

}  // namespace topovol
