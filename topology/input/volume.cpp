// Scalar types and the dense volume container.
#include "topology/input/volume.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "topology/base/base.h"

namespace topovol {

namespace {
struct TypeInfo {
  ScalarType type;
  std::string_view name;
  std::size_t size;
};
constexpr TypeInfo kTypes[] = {
    {ScalarType::UInt8, "uint8", 1},     {ScalarType::Int8, "int8", 1},       {ScalarType::UInt16, "uint16", 2},
    {ScalarType::Int16, "int16", 2},     {ScalarType::UInt32, "uint32", 4},   {ScalarType::Int32, "int32", 4},
    {ScalarType::Float32, "float32", 4}, {ScalarType::Float64, "float64", 8},
};
const TypeInfo& info(ScalarType type) {
  for (const auto& t : kTypes)
    if (t.type == type) return t;
  throw std::logic_error("unknown scalar type");
}
}  // namespace

std::string_view scalarTypeName(ScalarType type) { return info(type).name; }
std::size_t scalarTypeSize(ScalarType type) { return info(type).size; }
bool isFloatingPoint(ScalarType type) { return type == ScalarType::Float32 || type == ScalarType::Float64; }

bool parseScalarType(std::string_view name, ScalarType& type) {
  for (const auto& t : kTypes) {
    if (t.name == name) {
      type = t.type;
      return true;
    }
  }
  return false;
}

void checkDims(const Dims& dims, const std::string& what) {
  for (int64_t d : dims) {
    if (d < 1)
      throw InputError(what + ": dimensions " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                       std::to_string(dims[2]) + " have a dimension below 1");
  }
  int64_t product = 1;
  for (int64_t d : dims) {
    if (__builtin_mul_overflow(product, d, &product) || product > kMaxVoxels)
      throw InputError(what + ": dimensions " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                       std::to_string(dims[2]) + " give more than 2^31-1 voxels, the most TopoVol supports");
  }
}

void checkRegularFile(const std::string& path, const std::string& kind) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) throw InputError(path + ": " + ec.message());
  if (!std::filesystem::exists(status)) throw InputError(path + ": no such " + kind);
  const std::string article = std::string("aeiouAEIOU").find(kind.substr(0, 1)) != std::string::npos ? "an " : "a ";
  if (std::filesystem::is_directory(status)) throw InputError(path + ": is a folder, not " + article + kind);
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path + ": is not a regular file (a FIFO or a device?), not " + article + kind);
}

namespace {

// A volume of `dims` and `type` without values, once the memory for `valueBytes` a voxel and `work`
// is found available.
Volume emptyVolume(const Dims& dims, ScalarType type, double valueBytes, const std::string& what,
                   const WorkAfterLoad& work) {
  checkDims(dims, what);
  std::string how = valueBytes > 0 ? "the volume" : work.what;
  if (valueBytes > 0 && work.bytesPerVoxel > 0) how += " and " + work.what;
  checkMemory(double(dims[0]) * double(dims[1]) * double(dims[2]) * (valueBytes + work.bytesPerVoxel), what, how);
  Volume v;
  v.dims = dims;
  v.type = type;
  v.source = what;
  return v;
}

}  // namespace

Volume makeVolume(const Dims& dims, ScalarType type, const std::string& what, const WorkAfterLoad& work) {
  Volume v = emptyVolume(dims, type, double(scalarTypeSize(type)), what, work);
  v.bytes.resize(static_cast<std::size_t>(v.voxelCount()) * scalarTypeSize(type));
  return v;
}

Volume volumeView(const Dims& dims, ScalarType type, const std::byte* values, const std::string& what,
                  const WorkAfterLoad& work) {
  Volume v = emptyVolume(dims, type, 0, what, work);
  v.view = values;
  return v;
}

double Volume::valueAt(int64_t index) const {
  return visitValues(*this, [index](const auto* values) { return static_cast<double>(values[index]); });
}

std::array<double, 2> valueRange(const Volume& v) {
  return visitValues(v, [&](const auto* values) {
    using Range = std::array<double, 2>;
    const Range empty{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    return tbb::parallel_reduce(
        tbb::blocked_range<int64_t>(0, v.voxelCount(), 1 << 16), empty,
        [&](const tbb::blocked_range<int64_t>& r, Range acc) {
          for (int64_t i = r.begin(); i != r.end(); ++i) {
            const double x = static_cast<double>(values[i]);
            acc[0] = std::min(acc[0], x);
            acc[1] = std::max(acc[1], x);
          }
          return acc;
        },
        [](Range a, const Range& b) {
          return Range{std::min(a[0], b[0]), std::max(a[1], b[1])};
        });
  });
}

}  // namespace topovol
