// Raw volume input: names, sizes, types and every way a file can be wrong.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "tests/support/temp_folder.h"
#include "topology/input/raw_io.h"

using namespace topovol;
namespace fs = std::filesystem;

namespace {

struct TempDir : topovol::test::TempFolder {
  TempDir() : TempFolder("raw_io") {}
};

void writeBytes(const std::string& path, std::size_t count, char value = 1) {
  std::ofstream out(path, std::ios::binary);
  std::string bytes(count, value);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Open SciVis names state the layout", "[input]") {
  const auto layout = parseOpenSciVisName("/data/bonsai_256x128x64_uint16.raw");
  REQUIRE(layout);
  CHECK(layout->dims == Dims{256, 128, 64});
  CHECK(layout->type == ScalarType::UInt16);
  CHECK_FALSE(parseOpenSciVisName("bonsai.raw"));
  CHECK_FALSE(parseOpenSciVisName("bonsai_2x2x2_uint7.raw"));
  CHECK(openSciVisName("a", {{3, 4, 5}, ScalarType::Float64}) == "a_3x4x5_float64.raw");
}

TEST_CASE("every value type reads back in its own type", "[input]") {
  TempDir dir;
  for (ScalarType type : {ScalarType::UInt8, ScalarType::Int8, ScalarType::UInt16, ScalarType::Int16,
                          ScalarType::UInt32, ScalarType::Int32, ScalarType::Float32, ScalarType::Float64}) {
    Volume v = makeVolume({3, 2, 2}, type, "t");
    for (std::size_t i = 0; i < v.bytes.size(); ++i) v.bytes[i] = std::byte(i % 7 + 1);
    const std::string path = dir.file(openSciVisName("v", {v.dims, type}));
    writeRawVolume(v, path);
    const Volume back = readRawVolume(path);
    CHECK(back.type == type);
    CHECK(back.bytes.size() == 12 * scalarTypeSize(type));
    CHECK(back.bytes == v.bytes);
  }
}

TEST_CASE("a view reads its caller's values, counts no memory for them, and writes as its copy would", "[input]") {
  TempDir dir;
  const std::vector<float> values{1, 2, 3, 4, 5, 6};
  const auto* bytes = reinterpret_cast<const std::byte*>(values.data());
  const Volume view = volumeView({3, 2, 1}, ScalarType::Float32, bytes, "array");
  CHECK(view.bytes.empty());
  CHECK(view.values() == bytes);
  CHECK(view.valueAt(4) == 5);
  const std::string path = dir.file(openSciVisName("view", {view.dims, view.type}));
  writeRawVolume(view, path);
  const Volume back = readRawVolume(path);
  CHECK(std::equal(back.data<float>(), back.data<float>() + 6, values.begin()));
  CHECK_THROWS_WITH(volumeView({3, 0, 1}, ScalarType::Float32, bytes, "array"), Catch::Contains("array"));
  // Only the work is counted: 2^31-1 voxels of a view, with nothing to do, pass the check...
  CHECK_NOTHROW(volumeView({1 << 30, 1, 1}, ScalarType::Float64, bytes, "array"));
  // ...and a tree of a terabyte for them does not.
  CHECK_THROWS_WITH(volumeView({1 << 30, 1, 1}, ScalarType::Float64, bytes, "array", {1024, "its tree"}),
                    Catch::Contains("its tree"));
}

TEST_CASE("bad raw files are named with what is wrong", "[input]") {
  TempDir dir;
  CHECK_THAT(errorOf([&] { readRawVolume(dir.file("missing_2x2x2_uint8.raw")); }),
             Catch::Contains("missing_2x2x2_uint8.raw") && Catch::Contains("no such volume file"));

  const std::string truncated = dir.file("t_4x4x4_uint16.raw");
  writeBytes(truncated, 100);
  CHECK_THAT(errorOf([&] { readRawVolume(truncated); }),
             Catch::Contains("t_4x4x4_uint16.raw") && Catch::Contains("100 bytes") && Catch::Contains("128 bytes"));

  const std::string zero = dir.file("z_0x4x4_uint8.raw");
  writeBytes(zero, 0);
  CHECK_THAT(errorOf([&] { readRawVolume(zero); }), Catch::Contains("below 1"));

  const std::string huge = dir.file("h_100000x100000x100000_uint8.raw");
  writeBytes(huge, 1);
  CHECK_THAT(errorOf([&] { readRawVolume(huge); }), Catch::Contains("2^31-1"));
  const std::string absurd = dir.file("h_99999999999999999999x9x9_uint8.raw");
  writeBytes(absurd, 1);
  CHECK_THAT(errorOf([&] { readRawVolume(absurd); }), Catch::Contains("2^31-1"));

  const std::string unnamed = dir.file("volume.raw");
  writeBytes(unnamed, 8);
  CHECK_THAT(errorOf([&] { readRawVolume(unnamed); }), Catch::Contains("--dims"));
  CHECK(readRawVolume(unnamed, RawLayout{{2, 2, 2}, ScalarType::UInt8}).voxelCount() == 8);

  const std::string unknownType = dir.file("u_2x2x2_complex.raw");
  writeBytes(unknownType, 8);
  CHECK_THAT(errorOf([&] { readRawVolume(unknownType); }), Catch::Contains("does not state the layout"));
  CHECK_THAT(errorOf([&] { readRawVolume(dir.path.string()); }), Catch::Contains("folder"));
}

TEST_CASE("NaN and infinity are refused with their count and first position", "[input]") {
  TempDir dir;
  for (ScalarType type : {ScalarType::Float32, ScalarType::Float64}) {
    Volume v = makeVolume({4, 3, 2}, type, "t");
    visitValues(v, [&](const auto* values) {
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(values)>>;
      T* w = const_cast<T*>(values);
      w[1 + 4 * (2 + 3 * 1)] = std::numeric_limits<T>::quiet_NaN();
      w[23] = -std::numeric_limits<T>::infinity();
      w[0] = std::numeric_limits<T>::max();  // large but finite is fine
    });
    const std::string path = dir.file(openSciVisName("nan", {v.dims, type}));
    writeRawVolume(v, path);
    CHECK_THAT(errorOf([&] { readRawVolume(path); }),
               Catch::Contains("2 voxel(s)") && Catch::Contains("(1,2,1)") && Catch::Contains("nan_4x3x2"));
  }
}
