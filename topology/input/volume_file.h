// Opening a volume file of any kind TopoVol reads: raw (Open SciVis names), OpenVDB, NRRD, NIfTI or
// DICOM (a file, or a folder holding a series).
#pragma once

#include <optional>
#include <string>

#include "topology/input/raw_io.h"

namespace topovol {

struct VolumeFileOptions {
  std::optional<RawLayout> layout;  // for raw files not named in the Open SciVis way
  std::string gridName;             // for .vdb files; empty: the first float grid
  WorkAfterLoad work;               // counted in the memory check before the volume is read
};

// Reads `path` by its extension (.vdb; .nrrd, .nhdr; .nii, .nii.gz, .hdr, .img; .dcm, .dicom or a
// folder; else raw). Throws InputError naming the file.
Volume loadVolumeFile(const std::string& path, const VolumeFileOptions& options = {});

}  // namespace topovol
