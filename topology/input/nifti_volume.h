// Reading NIfTI-1 and NIfTI-2 files (.nii, .nii.gz, or a .hdr/.img pair) through the NIfTI
// reference library (nifti2_io), which keeps its headers inside the .cpp.
#pragma once

#include <string>

#include "topology/input/volume.h"

namespace topovol {

// Reads a 3D scalar image (1D and 2D as X×1×1 and X×Y×1; further dimensions only of size 1).
// The scaling slope and intercept are applied when they change the values: integer data then
// becomes float32 (float64 for 32-bit integers and doubles). Spacing and origin come from the
// sform if it is set, else the qform, else pixdim (lengths of the matrix's columns, its
// translation); a rotation or flip is not applied: the volume keeps its index frame.
// Throws InputError naming the file for a file that is not NIfTI, a type TopoVol does not keep
// (64-bit integers, complex, RGB), more than three dimensions above 1, a missing or non-regular
// image file, truncated data, a spacing that is not finite and positive, or NaN/Inf values.
Volume readNiftiVolume(const std::string& path, const WorkAfterLoad& work = {});

}  // namespace topovol
