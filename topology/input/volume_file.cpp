// Volume file dispatch by extension.
#include "topology/input/volume_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "topology/input/dicom_volume.h"
#include "topology/input/nifti_volume.h"
#include "topology/input/nrrd_volume.h"
#include "topology/input/vdb_volume.h"

namespace topovol {

namespace {

enum class FileKind { Raw, Vdb, Nrrd, Nifti, Dicom };

FileKind kindOf(const std::string& path) {
  if (std::filesystem::is_directory(path)) return FileKind::Dicom;  // a series
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  auto endsWith = [&](const char* tail) {
    const std::string t(tail);
    return name.size() >= t.size() && name.compare(name.size() - t.size(), t.size(), t) == 0;
  };
  if (endsWith(".vdb")) return FileKind::Vdb;
  if (endsWith(".dcm") || endsWith(".dicom")) return FileKind::Dicom;
  if (endsWith(".nrrd") || endsWith(".nhdr")) return FileKind::Nrrd;
  for (const char* tail : {".nii", ".nii.gz", ".hdr", ".img", ".hdr.gz", ".img.gz"})
    if (endsWith(tail)) return FileKind::Nifti;
  return FileKind::Raw;
}

}  // namespace

Volume loadVolumeFile(const std::string& path, const VolumeFileOptions& options) {
  const FileKind kind = kindOf(path);
  if (kind != FileKind::Raw && options.layout)
    throw InputError(path + ": --dims and --type are for raw files; this file states its own layout");
  switch (kind) {
    case FileKind::Vdb:
      return readVdbVolume(path, options.gridName, options.work);
    case FileKind::Nrrd:
      return readNrrdVolume(path, options.work);
    case FileKind::Nifti:
      return readNiftiVolume(path, options.work);
    case FileKind::Dicom:
      return readDicomVolume(path, options.work);
    case FileKind::Raw:
      break;
  }
  return readRawVolume(path, options.layout, options.work);
}

}  // namespace topovol
