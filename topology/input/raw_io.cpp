// Reading and writing raw volumes.
#include "topology/input/raw_io.h"

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "topology/base/base.h"

namespace topovol {

static_assert(std::endian::native == std::endian::little, "raw volumes are read as little endian");

std::optional<RawLayout> parseOpenSciVisName(std::string_view path) {
  const std::string name = std::filesystem::path(path).filename().string();
  static const std::regex pattern(R"(^.*_(\d+)x(\d+)x(\d+)_([a-z0-9]+)\.raw$)");
  std::smatch m;
  if (!std::regex_match(name, m, pattern)) return std::nullopt;
  RawLayout layout;
  for (int i = 0; i < 3; ++i) {
    const std::string digits = m[i + 1].str();
    if (digits.size() > 10 || std::stoll(digits) > kMaxVoxels)
      throw InputError(std::string(path) + ": the name states a dimension of " + shortText(digits) +
                       ", more than the 2^31-1 voxels TopoVol supports");
    layout.dims[i] = std::stoll(digits);
  }
  if (!parseScalarType(m[4].str(), layout.type)) return std::nullopt;
  return layout;
}

std::string openSciVisName(const std::string& stem, const RawLayout& layout) {
  return stem + "_" + std::to_string(layout.dims[0]) + "x" + std::to_string(layout.dims[1]) + "x" +
         std::to_string(layout.dims[2]) + "_" + std::string(scalarTypeName(layout.type)) + ".raw";
}

Volume readRawVolume(const std::string& path, const std::optional<RawLayout>& given, const WorkAfterLoad& work) {
  namespace fs = std::filesystem;
  std::error_code ec;
  checkRegularFile(path, "volume file");
  const std::optional<RawLayout> layout = given ? given : parseOpenSciVisName(path);
  if (!layout)
    throw InputError(path +
                     ": the name does not state the layout (<name>_<X>x<Y>x<Z>_<type>.raw with type one of "
                     "uint8 int8 uint16 int16 uint32 int32 float32 float64); give --dims X,Y,Z --type T");
  checkDims(layout->dims, path);
  const auto actual = static_cast<int64_t>(fs::file_size(path, ec));
  if (ec) throw InputError(path + ": cannot read the file size: " + ec.message());
  const int64_t expected =
      layout->dims[0] * layout->dims[1] * layout->dims[2] * static_cast<int64_t>(scalarTypeSize(layout->type));
  if (actual != expected)
    throw InputError(path + ": size is " + std::to_string(actual) + " bytes but " + std::to_string(layout->dims[0]) +
                     "x" + std::to_string(layout->dims[1]) + "x" + std::to_string(layout->dims[2]) + " " +
                     std::string(scalarTypeName(layout->type)) + " needs " + std::to_string(expected) + " bytes");
  Volume volume = makeVolume(layout->dims, layout->type, path, work);
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(volume.bytes.data()), static_cast<std::streamsize>(expected)))
    throw InputError(path + ": read failed after " + std::to_string(in.gcount()) + " bytes");
  checkFiniteValues(volume, path);
  return volume;
}

void checkFiniteValues(const Volume& volume, const std::string& what) {
  if (!isFloatingPoint(volume.type)) return;
  visitValues(volume, [&](const auto* values) {
    int64_t count = 0, first = -1;
    for (int64_t i = 0, n = volume.voxelCount(); i < n; ++i) {
      if (!std::isfinite(static_cast<double>(values[i]))) {
        if (count++ == 0) first = i;
      }
    }
    if (count == 0) return;
    const int64_t x = first % volume.dims[0], y = (first / volume.dims[0]) % volume.dims[1],
                  z = first / (volume.dims[0] * volume.dims[1]);
    throw InputError(what + ": " + std::to_string(count) + " voxel(s) are NaN or infinite; the first is voxel " +
                     std::to_string(first) + " at (" + std::to_string(x) + "," + std::to_string(y) + "," +
                     std::to_string(z) + ") = " + std::to_string(static_cast<double>(values[first])));
  });
}

void writeRawVolume(const Volume& volume, const std::string& path) {
  writeFileAtomically(path, [&](std::ostream& out) {
    const auto size = static_cast<std::streamsize>(volume.voxelCount() * int64_t(scalarTypeSize(volume.type)));
    out.write(reinterpret_cast<const char*>(volume.values()), size);
  });
}

}  // namespace topovol
