// Writing rendered images through OpenImageIO: 8-bit sRGB PNG, or float linear EXR.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/renderer.h"

namespace topovol {

// Throws InputError unless `path` ends in .png or .exr and could be written (see checkOutputPath).
void checkImagePath(const std::string& path);

// Writes `image` (linear RGB) to a temporary file beside `path`, then renames it: a failure leaves
// neither a partial file nor a damaged old one. PNG: clamped to [0, 1], sRGB-encoded, rounded.
// Throws InputError naming the file.
void writeImage(const Image& image, const std::string& path);

// Writes 8-bit sRGB pixels (3 per pixel, rows from the top), such as a window's screenshot, to a
// .png or .exr file the same way.
void writeSrgbBytes(int width, int height, const std::vector<uint8_t>& rgb, const std::string& path);

}  // namespace topovol
