// Reading NRRD files (.nrrd, or a detached .nhdr header) through teem's nrrd library, which keeps
// its headers inside the .cpp.
#pragma once

#include <string>

#include "topology/input/volume.h"

namespace topovol {

// Reads a 3D scalar NRRD (1D and 2D files as X×1×1 and X×Y×1; further axes only of size 1) in any
// encoding teem reads (raw, ascii, hex, gzip, bzip2), its detached data files too. Spacing is each
// axis's length in space (space directions) or its spacing; the origin is the space origin. A
// rotation or flip in the space directions is not applied: the volume keeps its index frame.
// Throws InputError naming the file for a file that is not NRRD, a type TopoVol does not keep
// (64-bit integers, blocks), more than three axes of size above 1, a data file that is missing or
// not a regular file, truncated or corrupt data (teem's message), or NaN/Inf values.
Volume readNrrdVolume(const std::string& path, const WorkAfterLoad& work = {});

}  // namespace topovol
