// Reading DICOM images through GDCM, which keeps its headers inside the .cpp: a series (a folder
// of single-frame slices) or one file (a single or multi-frame image).
#pragma once

#include <string>

#include "topology/input/volume.h"

namespace topovol {

// Reads the grey-scale image of a DICOM file, or the series of a folder's files (every regular
// file in it, hidden files and DICOMDIR aside), slices ordered by their position along the
// slices' normal, not by file name. 8, 12, 16 and 32-bit pixels, signed and unsigned (only the
// stored bits: a 12-bit signed value is sign-extended from bit 11). Rescale slope and intercept
// are applied (each slice's own): integral ones keep integers (int16, else int32, as the stored
// bits' range maps), others give float32 (float64 from 32-bit pixels). Spacing: the pixel
// spacing and the distance between slices; origin: the first slice's position; a rotation in the
// orientation is not applied (the volume keeps its index frame). Throws InputError naming the
// folder and the slice for a file that is not DICOM, colour or float pixels, compressed data GDCM
// cannot decode, slices of another series, size, pixel format or orientation, two slices at one
// position, and a gap or an uneven step between slices.
Volume readDicomVolume(const std::string& path, const WorkAfterLoad& work = {});

}  // namespace topovol
