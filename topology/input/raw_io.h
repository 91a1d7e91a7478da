// Headerless raw volumes, named in the Open SciVis way: <name>_<X>x<Y>x<Z>_<type>.raw, x fastest,
// little endian.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "topology/input/volume.h"

namespace topovol {

struct RawLayout {
  Dims dims{0, 0, 0};
  ScalarType type = ScalarType::UInt8;
};

// The layout a file name states, or nullopt when the name does not follow the convention; throws
// InputError for a dimension above 2^31-1.
std::optional<RawLayout> parseOpenSciVisName(std::string_view path);

// The Open SciVis file name for a volume of this layout: "<stem>_<X>x<Y>x<Z>_<type>.raw".
std::string openSciVisName(const std::string& stem, const RawLayout& layout);

// Reads a raw volume. The layout comes from `layout` if given, else from the file name.
// Throws InputError (naming the file) for a missing file, an unknown layout, a size that is not
// X*Y*Z*bytes, bad dimensions, or NaN/Inf in float data.
Volume readRawVolume(const std::string& path, const std::optional<RawLayout>& layout = std::nullopt,
                     const WorkAfterLoad& work = {});

// Throws InputError naming `what` if float data holds NaN or +-Inf: how many, and where the first is.
void checkFiniteValues(const Volume& volume, const std::string& what);

// Writes the values atomically (see writeFileAtomically).
void writeRawVolume(const Volume& volume, const std::string& path);

}  // namespace topovol
