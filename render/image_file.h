// Writing rendered images through OpenImageIO: 8-bit sRGB PNG, or float linear EXR.
#pragma once

#include <string>

#include "render/image.h"

namespace topovol {

// Throws InputError unless `path` ends in .png or .exr and could be written (see checkOutputPath).
void checkImagePath(const std::string& path);

// Writes `image` (linear RGB) to a temporary file beside `path`, then renames it: a failure leaves
// neither a partial file nor a damaged old one. PNG: clamped to [0, 1], sRGB-encoded, rounded.
// Throws InputError naming the file.
void writeImage(const Image& image, const std::string& path);

}  // namespace topovol
