// A dense 3D scalar field kept in its own value type (a uint8 scan costs one byte a voxel).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "topology/base/base.h"

namespace topovol {

enum class ScalarType { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };

// Name as in the Open SciVis file convention ("uint8", "float32", ...).
std::string_view scalarTypeName(ScalarType type);
// Parses a name of scalarTypeName(); returns false for an unknown one.
bool parseScalarType(std::string_view name, ScalarType& type);
std::size_t scalarTypeSize(ScalarType type);
bool isFloatingPoint(ScalarType type);

using Dims = std::array<int64_t, 3>;

// Vertex ids are int32 (x + X*(y + Y*z)), which bounds a volume to 2^31-1 voxels.
constexpr int64_t kMaxVoxels = (int64_t{1} << 31) - 1;

struct Volume {
  Dims dims{0, 0, 0};
  ScalarType type = ScalarType::UInt8;
  std::array<double, 3> spacing{1.0, 1.0, 1.0};
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  LargeVector<std::byte> bytes;     // x fastest, in the host's byte order; empty for a view
  const std::byte* view = nullptr;  // a view's values (volumeView), owned by its caller
  std::string source;               // file or recipe it came from, for messages

  int64_t voxelCount() const { return dims[0] * dims[1] * dims[2]; }
  double valueAt(int64_t index) const;
  const std::byte* values() const { return view ? view : bytes.data(); }
  template <class T> const T* data() const { return reinterpret_cast<const T*>(values()); }
  template <class T> T* data() { return reinterpret_cast<T*>(bytes.data()); }  // to fill an owned volume
};

// What a caller will allocate per voxel once a volume is made (its tree, say): the memory check
// counts it too, so that a volume too large to work on is refused before it is read.
struct WorkAfterLoad {
  double bytesPerVoxel = 0;
  std::string what;  // e.g. "its tree"
};

// Allocates a zero-filled volume after checking the dimensions and that the memory is available
// for it and `work` (throws InputError naming `what`).
Volume makeVolume(const Dims& dims, ScalarType type, const std::string& what, const WorkAfterLoad& work = {});

// A volume over `values`, which it does not own (no copy): they must be aligned for `type`, stay
// unchanged and outlive it and its copies. Checks the dimensions and the memory for `work` alone.
Volume volumeView(const Dims& dims, ScalarType type, const std::byte* values, const std::string& what,
                  const WorkAfterLoad& work = {});

// Checks that each dimension is >= 1 and their product fits vertex ids; throws InputError.
void checkDims(const Dims& dims, const std::string& what);

// Checks that `path` is a regular file, without opening it (a FIFO or device could block); throws
// InputError ("PATH: no such KIND", "is a folder", "is not a regular file").
void checkRegularFile(const std::string& path, const std::string& kind);

// The ScalarType of a C++ value type.
template <class T> constexpr ScalarType scalarTypeOf() {
  if constexpr (std::is_same_v<T, uint8_t>)
    return ScalarType::UInt8;
  else if constexpr (std::is_same_v<T, int8_t>)
    return ScalarType::Int8;
  else if constexpr (std::is_same_v<T, uint16_t>)
    return ScalarType::UInt16;
  else if constexpr (std::is_same_v<T, int16_t>)
    return ScalarType::Int16;
  else if constexpr (std::is_same_v<T, uint32_t>)
    return ScalarType::UInt32;
  else if constexpr (std::is_same_v<T, int32_t>)
    return ScalarType::Int32;
  else if constexpr (std::is_same_v<T, float>)
    return ScalarType::Float32;
  else {
    static_assert(std::is_same_v<T, double>, "not a volume value type");
    return ScalarType::Float64;
  }
}

// Calls f(const T* values) with the volume's values in their own type.
template <class F> decltype(auto) visitValues(const Volume& v, F&& f) {
  switch (v.type) {
    case ScalarType::UInt8:
      return f(v.data<uint8_t>());
    case ScalarType::Int8:
      return f(v.data<int8_t>());
    case ScalarType::UInt16:
      return f(v.data<uint16_t>());
    case ScalarType::Int16:
      return f(v.data<int16_t>());
    case ScalarType::UInt32:
      return f(v.data<uint32_t>());
    case ScalarType::Int32:
      return f(v.data<int32_t>());
    case ScalarType::Float32:
      return f(v.data<float>());
    case ScalarType::Float64:
      return f(v.data<double>());
  }
  throw std::logic_error("unknown scalar type");
}

// Smallest and largest value of the volume (as double).
std::array<double, 2> valueRange(const Volume& v);

}  // namespace topovol
