// Volume file dispatch by extension.
#include "topology/input/volume_file.h"

#include <filesystem>

#include "topology/input/vdb_volume.h"

namespace topovol {

Volume loadVolumeFile(const std::string& path, const VolumeFileOptions& options) {
  if (std::filesystem::path(path).extension() == ".vdb") {
    if (options.layout) throw InputError(path + ": --dims and --type are for raw files, not .vdb");
    return readVdbVolume(path, options.gridName, options.work);
  }
  return readRawVolume(path, options.layout, options.work);
}

}  // namespace topovol
