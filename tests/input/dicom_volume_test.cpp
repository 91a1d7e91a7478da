// DICOM input through GDCM, on files GDCM's ImageWriter makes: a series in shuffled file names is
// ordered by position, 8/12/16-bit pixels, signed and unsigned, keep their values (12-bit signed
// sign-extended), the rescale is applied (each slice's own), spacing and origin come from the
// headers, a multi-frame file reads alone; mixed, gapped and cut series are refused by slice.
#include "topology/input/dicom_volume.h"

#include <gdcmAttribute.h>
#include <gdcmImageWriter.h>
#include <gdcmTrace.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/temp_folder.h"
#include "topology/input/volume_file.h"

using namespace topovol;

namespace {

constexpr unsigned kColumns = 5, kRows = 4;

struct SliceWrite {
  gdcm::PixelFormat format = gdcm::PixelFormat::UINT16;
  double z = 0, intercept = 0, slope = 1;
  unsigned columns = kColumns, rows = kRows, frames = 1;
  std::string series = "1.2.826.0.1.3680043.2.1125.7.1";
};

// Writes one image of `pixels` (in the stored type's bytes) with GDCM's ImageWriter: CT storage,
// pixel spacing 0.5 (columns) and 0.75 (rows), at (10, 20, z), axis-aligned.
void writeSlice(const std::string& path, const std::vector<char>& pixels, const SliceWrite& how) {
  gdcm::Trace::SetWarning(false);
  gdcm::ImageWriter writer;
  gdcm::Image& image = writer.GetImage();
  image.SetNumberOfDimensions(how.frames > 1 ? 3 : 2);
  image.SetDimension(0, how.columns);
  image.SetDimension(1, how.rows);
  if (how.frames > 1) image.SetDimension(2, how.frames);
  image.SetPixelFormat(how.format);
  image.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
  const double origin[3] = {10, 20, how.z}, spacing[3] = {0.5, 0.75, 2}, cosines[6] = {1, 0, 0, 0, 1, 0};
  image.SetOrigin(origin);
  image.SetOrigin(2, how.z);  // (the array form keeps only a 2D image's first two)
  image.SetSpacing(spacing);
  image.SetDirectionCosines(cosines);
  image.SetIntercept(how.intercept);
  image.SetSlope(how.slope);
  gdcm::DataElement data(gdcm::Tag(0x7fe0, 0x0010));
  data.SetByteValue(pixels.data(), uint32_t(pixels.size()));
  image.SetDataElement(data);
  gdcm::DataSet& ds = writer.GetFile().GetDataSet();
  gdcm::Attribute<0x0008, 0x0016> sopClass{gdcm::MediaStorage::GetMSString(gdcm::MediaStorage::CTImageStorage)};
  gdcm::Attribute<0x0020, 0x000e> series{how.series.c_str()};
  ds.Replace(sopClass.GetAsDataElement());
  ds.Replace(series.GetAsDataElement());
  writer.SetFileName(path.c_str());
  REQUIRE(writer.Write());
}

template <class T> std::vector<char> bytesOf(const std::vector<T>& values) {
  return std::vector<char>(reinterpret_cast<const char*>(values.data()),
                           reinterpret_cast<const char*>(values.data() + values.size()));
}

// Slice k's values: distinct per voxel and slice, some negative for signed types.
template <class T> std::vector<T> sliceValues(int k, int lowest) {
  std::vector<T> v(kColumns * kRows);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = T(lowest + int(i) + 20 * k);
  return v;
}

// Writes `count` slices at z = 3, 5, 7, ... under names in reverse order (IM0 is the last slice).
template <class T> void writeSeries(const topovol::test::TempFolder& dir, const std::string& folder, int count,
                                    int lowest, SliceWrite how) {
  std::filesystem::create_directories(dir.path / folder);
  for (int k = 0; k < count; ++k) {
    how.z = 3 + 2 * k;
    writeSlice(dir.file(folder + "/IM" + std::to_string(count - 1 - k)), bytesOf(sliceValues<T>(k, lowest)), how);
  }
}

}  // namespace

TEST_CASE("a DICOM series is ordered by position and keeps its values", "[input]") {
  const topovol::test::TempFolder dir("dicom_series");
  writeSeries<uint16_t>(dir, "u16", 4, 0, {});
  const Volume v = loadVolumeFile(dir.file("u16"));
  REQUIRE(v.type == ScalarType::UInt16);
  CHECK(v.dims == Dims{kColumns, kRows, 4});
  CHECK(v.spacing == std::array<double, 3>{0.5, 0.75, 2});
  CHECK(v.origin == std::array<double, 3>{10, 20, 3});
  for (int k = 0; k < 4; ++k) {
    const std::vector<uint16_t> expected = sliceValues<uint16_t>(k, 0);
    CHECK(std::equal(expected.begin(), expected.end(), v.data<uint16_t>() + k * kColumns * kRows));
  }
  SliceWrite signed8;
  signed8.format = gdcm::PixelFormat::INT8;
  writeSeries<int8_t>(dir, "s8", 3, -100, signed8);
  const Volume s8 = loadVolumeFile(dir.file("s8"));
  REQUIRE(s8.type == ScalarType::Int8);
  CHECK(s8.valueAt(0) == -100);
  CHECK(s8.valueAt(2 * kColumns * kRows + 19) == -100 + 19 + 40);
}

TEST_CASE("DICOM stored bits, rescale and multi-frame files", "[input]") {
  const topovol::test::TempFolder dir("dicom_values");
  // 12 bits stored of 16, signed: bits above 11 carry junk, bit 11 is the sign.
  SliceWrite twelve;
  twelve.format = gdcm::PixelFormat(1, 16, 12, 11, 1);
  twelve.intercept = -1024;
  std::filesystem::create_directories(dir.path / "ct");
  for (int k = 0; k < 2; ++k) {
    std::vector<uint16_t> raw(kColumns * kRows);
    for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = uint16_t(0xA000 | ((int(i) * 200 - 2048 + 50 * k) & 0x0FFF));
    twelve.z = k;
    writeSlice(dir.file("ct/" + std::to_string(k) + ".dcm"), bytesOf(raw), twelve);
  }
  const Volume ct = readDicomVolume(dir.file("ct"));
  REQUIRE(ct.type == ScalarType::Int16);  // -2048 - 1024 .. 2047 - 1024 fits
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < int(kColumns * kRows); ++i) {
      const int stored = ((i * 200 - 2048 + 50 * k) & 0x0FFF) >= 2048 ? ((i * 200 - 2048 + 50 * k) & 0x0FFF) - 4096
                                                                      : ((i * 200 - 2048 + 50 * k) & 0x0FFF);
      CHECK(ct.valueAt(k * kColumns * kRows + i) == stored - 1024);
    }
  // A slope of 0.5 on one slice and 2 on the other: float32, each slice its own.
  std::filesystem::create_directories(dir.path / "pet");
  for (int k = 0; k < 2; ++k) {
    SliceWrite how;
    how.slope = k ? 2 : 0.5, how.intercept = 1, how.z = 4 * k;
    writeSlice(dir.file("pet/" + std::to_string(k)), bytesOf(sliceValues<uint16_t>(0, 10)), how);
  }
  const Volume pet = readDicomVolume(dir.file("pet"));
  REQUIRE(pet.type == ScalarType::Float32);
  CHECK(pet.spacing[2] == 4);
  CHECK(pet.data<float>()[3] == 0.5f * 13 + 1);
  CHECK(pet.data<float>()[kColumns * kRows + 3] == 2.0f * 13 + 1);
  // One multi-frame file: three frames, its own z spacing.
  SliceWrite frames;
  frames.frames = 3;
  std::vector<uint16_t> values(3 * kColumns * kRows);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = uint16_t(7 * i);
  writeSlice(dir.file("frames.dcm"), bytesOf(values), frames);
  const Volume multi = loadVolumeFile(dir.file("frames.dcm"));
  CHECK(multi.dims == Dims{kColumns, kRows, 3});
  CHECK(multi.valueAt(59) == 7 * 59);
}

TEST_CASE("bad DICOM series are refused naming the slice", "[input]") {
  const topovol::test::TempFolder dir("dicom_bad");
  auto refused = [&](const std::string& folder, const std::string& says) {
    INFO(folder);
    CHECK_THROWS_WITH(readDicomVolume(dir.file(folder)), Catch::Contains(dir.file(folder)) && Catch::Contains(says));
  };
  writeSeries<uint16_t>(dir, "gap", 5, 0, {});
  std::filesystem::remove(dir.file("gap/IM2"));  // the middle slice
  refused("gap", "IM1: 4 from IM3 where the series steps 2 (a gap");
  writeSeries<uint16_t>(dir, "twice", 3, 0, {});
  std::filesystem::copy_file(dir.file("twice/IM1"), dir.file("twice/IM9"));
  refused("twice", "at the same position as IM1");
  writeSeries<uint16_t>(dir, "mixed", 3, 0, {});
  SliceWrite other;
  other.series = "1.2.3.4", other.z = 9;
  writeSlice(dir.file("mixed/IM7"), bytesOf(sliceValues<uint16_t>(0, 0)), other);
  refused("mixed", "IM7: the series (Series Instance UID 1.2.3.4) differs");
  writeSeries<uint16_t>(dir, "size", 3, 0, {});
  SliceWrite wide;
  wide.columns = kColumns + 1, wide.z = 9;
  writeSlice(dir.file("size/IM7"), std::vector<char>(2 * (kColumns + 1) * kRows), wide);
  refused("size", "IM7: the size 6x4 differs");
  writeSeries<uint16_t>(dir, "cut", 3, 0, {});
  const std::string whole = [&] {
    std::ifstream in(dir.file("cut/IM1"), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  dir.write("cut/IM1", whole.substr(0, whole.size() - 10));
  refused("cut", "IM1: the pixel data are truncated");
  writeSeries<uint16_t>(dir, "text", 2, 0, {});
  dir.write("text/notes.txt", "not a slice\n");
  refused("text", "notes.txt: not a readable DICOM file");
  std::filesystem::create_directories(dir.path / "empty");
  refused("empty", "holds no DICOM slices");
}

// Files the fuzzer made on which Debian's GDCM aborts (its assertions: "Should not happen",
// "is.good()") or asks for gigabytes: the reader runs GDCM in a child process, so each is refused.
TEST_CASE("DICOM files that stop GDCM are refused, not a crash", "[input]") {
  const std::filesystem::path regressions = std::filesystem::path(TOPOVOL_SOURCE_DIR) / "tests/fuzz/regressions";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(regressions)) {
    if (entry.path().extension() != ".dcm") continue;
    INFO(entry.path());
    CHECK_THROWS_WITH(readDicomVolume(entry.path().string()), Catch::Contains(entry.path().string()));
    ++files;
  }
  CHECK(files >= 10);
}
