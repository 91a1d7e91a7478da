// NIfTI input through nifti2_io: every value type, NIfTI-1 and -2, single files (plain and gzip)
// and .hdr/.img pairs read back the same values; the scaling is applied; the sform, else the
// qform, else pixdim gives the spacing and origin; bad files are refused by name.
#include "topology/input/nifti_volume.h"

#include <nifti2_io.h>
#include <sys/stat.h>
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "tests/support/format_checks.h"
#include "tests/support/temp_folder.h"
#include "topology/input/volume_file.h"

using namespace topovol;
using namespace topovol::test;

namespace {

struct NiftiWrite {
  int fileType = NIFTI_FTYPE_NIFTI1_1;
  int frame = 2;  // 2: an sform (kWrittenSpacing, kWrittenOrigin), 1: a qform, 0: pixdim only
  double slope = 0, intercept = 0;
  int64_t dims[8] = {3, kFormatX, kFormatY, kFormatZ, 1, 1, 1, 1};
};

// Writes `values` with nifti_image_write to `path` (the extension picks .nii, .nii.gz or .hdr).
template <class T>
void writeNifti(const std::string& path, const std::vector<T>& values, int datatype, const NiftiWrite& how = {}) {
  nifti_image* nim = nifti_make_new_nim(how.dims, datatype, 1);
  REQUIRE(nim);
  std::memcpy(nim->data, values.data(), std::min<std::size_t>(values.size() * sizeof(T), nim->nvox * nim->nbyper));
  REQUIRE(nifti_set_filenames(nim, path.c_str(), 0, 1) == 0);
  nim->nifti_type = how.fileType;
  nim->pixdim[1] = nim->dx = 1.5, nim->pixdim[2] = nim->dy = 1, nim->pixdim[3] = nim->dz = 3;
  nim->qform_code = how.frame == 1 ? 1 : 0;
  nim->sform_code = how.frame == 2 ? 1 : 0;
  const auto &d = kWrittenSpacing, &o = kWrittenOrigin;  // (the y axis flipped: only its length is kept)
  const double sform[3][4] = {{d[0], 0, 0, o[0]}, {0, -d[1], 0, o[1]}, {0, 0, d[2], o[2]}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) nim->sto_xyz.m[r][c] = sform[r][c];
  nim->qoffset_x = 1, nim->qoffset_y = 2, nim->qoffset_z = 3, nim->qfac = 1;
  nim->scl_slope = how.slope, nim->scl_inter = how.intercept;
  if (how.fileType == NIFTI_FTYPE_NIFTI2_1) {
    // nifti_image_write of this version writes no NIfTI-2 header: its own conversion does.
    nifti_2_header header;
    REQUIRE(nifti_convert_nim2n2hdr(nim, &header) == 0);
    header.vox_offset = sizeof header + 4;
    znzFile file = znzopen(path.c_str(), "wb", path.size() > 3 && path.substr(path.size() - 3) == ".gz");
    const char noExtensions[4] = {0, 0, 0, 0};
    REQUIRE(znzwrite(&header, sizeof header, 1, file) == 1);
    REQUIRE(znzwrite(noExtensions, 4, 1, file) == 1);
    REQUIRE(nifti_write_all_data(file, nim, nullptr) == 0);
    znzclose(file);
  } else {
    nifti_image_write(nim);
  }
  nifti_image_free(nim);
}

template <class T> void checkRoundTrip(const TempFolder& dir, int datatype, ScalarType expected) {
  const std::vector<T> values = extremeValues<T>();
  struct Case {
    const char* name;
    int fileType;
  };
  for (const Case& c : {Case{"one.nii", NIFTI_FTYPE_NIFTI1_1}, Case{"one.nii.gz", NIFTI_FTYPE_NIFTI1_1},
                        Case{"pair.hdr", NIFTI_FTYPE_NIFTI1_2}, Case{"two.nii", NIFTI_FTYPE_NIFTI2_1},
                        Case{"two.nii.gz", NIFTI_FTYPE_NIFTI2_1}}) {
    INFO(scalarTypeName(expected) << " " << c.name);
    const std::string path = dir.file(std::string(scalarTypeName(expected)) + "_" + c.name);
    NiftiWrite how;
    how.fileType = c.fileType;
    writeNifti(path, values, datatype, how);
    const Volume v = loadVolumeFile(path);
    checkReadBack(v, values, expected);
  }
}

}  // namespace

TEST_CASE("NIfTI files of every type and kind read back", "[input]") {
  const TempFolder dir("nifti_types");
  checkRoundTrip<uint8_t>(dir, DT_UINT8, ScalarType::UInt8);
  checkRoundTrip<int8_t>(dir, DT_INT8, ScalarType::Int8);
  checkRoundTrip<uint16_t>(dir, DT_UINT16, ScalarType::UInt16);
  checkRoundTrip<int16_t>(dir, DT_INT16, ScalarType::Int16);
  checkRoundTrip<uint32_t>(dir, DT_UINT32, ScalarType::UInt32);
  checkRoundTrip<int32_t>(dir, DT_INT32, ScalarType::Int32);
  checkRoundTrip<float>(dir, DT_FLOAT32, ScalarType::Float32);
  checkRoundTrip<double>(dir, DT_FLOAT64, ScalarType::Float64);
}

TEST_CASE("NIfTI scaling is applied and the frame comes from sform, qform or pixdim", "[input]") {
  const TempFolder dir("nifti_frame");
  std::vector<int16_t> values(kFormatCount);
  for (int64_t i = 0; i < kFormatCount; ++i) values[i] = int16_t(i - 30);
  NiftiWrite how;
  how.slope = 0.5, how.intercept = -1000;
  writeNifti(dir.file("scaled.nii"), values, DT_INT16, how);
  const Volume scaled = readNiftiVolume(dir.file("scaled.nii"));
  REQUIRE(scaled.type == ScalarType::Float32);
  for (int64_t i = 0; i < kFormatCount; ++i) CHECK(scaled.data<float>()[i] == float(0.5 * (i - 30) - 1000));
  std::vector<int32_t> wide(kFormatCount, 2'000'000'001);
  how.slope = 1, how.intercept = 1;
  writeNifti(dir.file("wide.nii"), wide, DT_INT32, how);
  const Volume w = readNiftiVolume(dir.file("wide.nii"));
  REQUIRE(w.type == ScalarType::Float64);  // float32 would round 2000000002
  CHECK(w.data<double>()[7] == 2'000'000'002.0);
  how = {};
  how.frame = 1;  // a qform without rotation: pixdim's lengths, qoffset's origin
  writeNifti(dir.file("qform.nii"), values, DT_INT16, how);
  const Volume q = readNiftiVolume(dir.file("qform.nii"));
  CHECK(q.type == ScalarType::Int16);
  CHECK(q.spacing == std::array<double, 3>{1.5, 1, 3});
  CHECK(q.origin == std::array<double, 3>{1, 2, 3});
  how.frame = 0;
  writeNifti(dir.file("pixdim.nii"), values, DT_INT16, how);
  const Volume p = readNiftiVolume(dir.file("pixdim.nii"));
  CHECK(p.spacing == std::array<double, 3>{1.5, 1, 3});
  CHECK(p.origin == std::array<double, 3>{0, 0, 0});
  how.dims[0] = 2, how.dims[3] = 1;
  writeNifti(dir.file("flat.nii"), values, DT_INT16, how);
  CHECK(readNiftiVolume(dir.file("flat.nii")).dims == Dims{kFormatX, kFormatY, 1});
}

TEST_CASE("bad NIfTI files are refused naming the file and the fault", "[input]") {
  const TempFolder dir("nifti_bad");
  auto refused = [&](const std::string& path, const std::string& says) {
    INFO(path);
    CHECK_THROWS_WITH(readNiftiVolume(path), Catch::Contains(path) && Catch::Contains(says));
  };
  auto bytesOf = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  refused(dir.write("empty.nii", ""), "not a readable NIfTI");
  refused(dir.write("text.nii", std::string(400, 'x')), "not a readable NIfTI");
  const std::vector<float> values = extremeValues<float>();
  for (const char* name : {"whole.nii", "whole.nii.gz"}) {
    writeNifti(dir.file(name), values, DT_FLOAT32);
    const std::string bytes = bytesOf(dir.file(name));
    refused(dir.write(std::string("cut_") + name, bytes.substr(0, bytes.size() - 30)), "truncated");
  }
  NiftiWrite series;
  series.dims[0] = 4, series.dims[4] = 2;
  writeNifti(dir.file("series.nii"), values, DT_FLOAT32, series);
  refused(dir.file("series.nii"), "dim[4] is 2");
  writeNifti(dir.file("rgb.nii"), std::vector<uint8_t>(3 * kFormatCount), DT_RGB24);
  refused(dir.file("rgb.nii"), "RGB24");
  writeNifti(dir.file("long.nii"), std::vector<int64_t>(kFormatCount), DT_INT64);
  refused(dir.file("long.nii"), "INT64");
  writeNifti(dir.file("nan.nii"), values, DT_FLOAT32);
  {  // the library writes a NaN as 0: set one in the file
    std::fstream file(dir.file("nan.nii"), std::ios::in | std::ios::out | std::ios::binary);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    file.seekp(352 + 3 * 4);
    file.write(reinterpret_cast<const char*>(&nan), 4);
  }
  refused(dir.file("nan.nii"), "NaN");
  NiftiWrite huge;
  huge.slope = 1e38f, huge.intercept = 0;
  writeNifti(dir.file("overflow.nii"), values, DT_FLOAT32, huge);
  refused(dir.file("overflow.nii"), "infinite");
  // A pair whose image is missing, or a FIFO (which would block the reader).
  NiftiWrite pair;
  pair.fileType = NIFTI_FTYPE_NIFTI1_2;
  writeNifti(dir.file("pair.hdr"), values, DT_FLOAT32, pair);
  std::filesystem::remove(dir.file("pair.img"));
  refused(dir.file("pair.hdr"), "pair.img");
  REQUIRE(mkfifo(dir.file("pair.img").c_str(), 0600) == 0);
  refused(dir.file("pair.hdr"), "not a regular file");
}
