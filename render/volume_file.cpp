// Volume file dispatch by extension.
#include "render/volume_file.h"

#include <filesystem>

#include "render/vdb_volume.h"

namespace topovol {

Volume loadVolumeFile(const std::string& path, const VolumeFileOptions& options) {
  if (std::filesystem::path(path).extension() == ".vdb") {
    if (options.layout) throw InputError(path + ": --dims and --type are for raw files, not .vdb");
    return readVdbVolume(path, options.gridName);
  }
  return readRawVolume(path, options.layout);
}

}  // namespace topovol
