// NRRD input through teem: every value type and encoding teem writes reads back the same values,
// with the space directions' lengths as spacing and the space origin; bad files are refused by name.
#include "topology/input/nrrd_volume.h"

#include <sys/stat.h>
#include <teem/nrrd.h>
#include <catch2/catch.hpp>

#include <cmath>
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

struct NrrdWrite {
  const NrrdEncoding* encoding = nrrdEncodingRaw;
  int endian = airEndianLittle;
  bool space = true;  // space directions and origin, else per-axis spacings
};

// Writes `values` with teem's nrrdSave, in space directions of kWrittenSpacing's lengths at
// kWrittenOrigin, or with per-axis spacings 1.5, 1, 3.
template <class T> void writeNrrd(const std::string& path, std::vector<T> values, int type, const NrrdWrite& how = {}) {
  Nrrd* n = nrrdNew();
  REQUIRE(nrrdWrap_va(n, values.data(), type, 3, std::size_t(kFormatX), std::size_t(kFormatY), std::size_t(kFormatZ)) ==
          0);
  if (how.space) {
    REQUIRE(nrrdSpaceSet(n, nrrdSpaceRightAnteriorSuperior) == 0);
    const auto& d = kWrittenSpacing;  // (the third axis points down: only the length is kept)
    const double directions[3][3] = {{d[0], 0, 0}, {0, d[1], 0}, {0, 0, -d[2]}};
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) n->axis[a].spaceDirection[k] = directions[a][k];
    REQUIRE(nrrdSpaceOriginSet(n, kWrittenOrigin.data()) == 0);
  } else {
    const double spacings[3] = {1.5, 1, 3};
    nrrdAxisInfoSet_nva(n, nrrdAxisInfoSpacing, spacings);
  }
  NrrdIoState* io = nrrdIoStateNew();
  io->encoding = how.encoding;
  io->endian = how.endian;
  // nrrdSave records the endian asked for but writes the host's order: swap first, as `unu save` does.
  if (how.endian != airMyEndian()) nrrdSwapEndian(n);
  const int failed = nrrdSave(path.c_str(), n, io);
  nrrdIoStateNix(io);
  nrrdNix(n);
  REQUIRE(failed == 0);
}

template <class T> void checkRoundTrip(const TempFolder& dir, int nrrdType, ScalarType expected) {
  const std::vector<T> values = extremeValues<T>();
  struct Case {
    const char* name;
    NrrdWrite how;
  };
  const Case cases[] = {{"raw.nrrd", {}},
                        {"big.nrrd", {nrrdEncodingRaw, airEndianBig}},
                        {"gzip.nrrd", {nrrdEncodingGzip}},
                        {"bzip2.nrrd", {nrrdEncodingBzip2}},
                        {"ascii.nrrd", {nrrdEncodingAscii}},
                        {"hex.nrrd", {nrrdEncodingHex}},
                        {"detached.nhdr", {nrrdEncodingGzip}}};
  for (const Case& c : cases) {
    INFO(scalarTypeName(expected) << " " << c.name);
    const std::string path = dir.file(std::string(scalarTypeName(expected)) + "_" + c.name);
    writeNrrd(path, values, nrrdType, c.how);
    const Volume v = loadVolumeFile(path);
    checkReadBack(v, values, expected);
  }
}

}  // namespace

TEST_CASE("NRRD files of every type and encoding read back", "[input]") {
  const TempFolder dir("nrrd_types");
  checkRoundTrip<uint8_t>(dir, nrrdTypeUChar, ScalarType::UInt8);
  checkRoundTrip<int8_t>(dir, nrrdTypeChar, ScalarType::Int8);
  checkRoundTrip<uint16_t>(dir, nrrdTypeUShort, ScalarType::UInt16);
  checkRoundTrip<int16_t>(dir, nrrdTypeShort, ScalarType::Int16);
  checkRoundTrip<uint32_t>(dir, nrrdTypeUInt, ScalarType::UInt32);
  checkRoundTrip<int32_t>(dir, nrrdTypeInt, ScalarType::Int32);
  checkRoundTrip<float>(dir, nrrdTypeFloat, ScalarType::Float32);
  checkRoundTrip<double>(dir, nrrdTypeDouble, ScalarType::Float64);
}

TEST_CASE("NRRD spacings without space, and 2D files as one slice", "[input]") {
  const TempFolder dir("nrrd_spacing");
  const std::string path = dir.file("spacings.nrrd");
  writeNrrd(path, extremeValues<float>(), nrrdTypeFloat, {nrrdEncodingRaw, airEndianLittle, false});
  const Volume v = readNrrdVolume(path);
  CHECK(v.spacing == std::array<double, 3>{1.5, 1, 3});
  CHECK(v.origin == std::array<double, 3>{0, 0, 0});
  const std::string flat =
      dir.write("flat.nrrd", "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 3 2\nencoding: ascii\n\n1 2 3 4 5 6\n");
  const Volume f = readNrrdVolume(flat);
  CHECK(f.dims == Dims{3, 2, 1});
  CHECK(f.valueAt(5) == 6);
}

TEST_CASE("NRRD data in numbered detached files", "[input]") {
  const TempFolder dir("nrrd_numbered");
  for (int z = 0; z < 3; ++z) dir.write("slice" + std::to_string(z) + ".raw", std::string(6, char('a' + z)));
  const std::string header = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 2 3\nencoding: raw\n";
  const Volume up = readNrrdVolume(dir.write("up.nhdr", header + "data file: slice%d.raw 0 2 1 2\n"));
  const Volume down = readNrrdVolume(dir.write("down.nhdr", header + "data file: slice%01d.raw 2 0 -1 2\n"));
  CHECK(up.valueAt(0) == 'a');
  CHECK(up.valueAt(17) == 'c');
  CHECK(down.valueAt(0) == 'c');
  CHECK(down.valueAt(17) == 'a');
}

TEST_CASE("bad NRRD files are refused naming the file and the fault", "[input]") {
  const TempFolder dir("nrrd_bad");
  auto refused = [&](const std::string& path, const std::string& says) {
    INFO(path);
    CHECK_THROWS_WITH(readNrrdVolume(path), Catch::Contains(path) && Catch::Contains(says));
  };
  const std::string head = "NRRD0004\ntype: float\ndimension: 3\nencoding: raw\nendian: little\n";
  refused(dir.write("empty.nrrd", ""), "EOF");
  refused(dir.write("text.nrrd", "hello\n"), "hello");
  refused(dir.write("short.nrrd", head + "sizes: 2 2 2\n\n" + std::string(20, '\0')), "fread");
  std::string vector = head + "sizes: 2 2 2 3\n\n" + std::string(96, '\0');
  vector.replace(vector.find("dimension: 3"), 12, "dimension: 4");
  refused(dir.write("vector.nrrd", vector), "axis 3 has 3 samples");
  refused(dir.write("rgb.nrrd", head + "sizes: 3 2 2\nkinds: RGB-color space space\n\n" + std::string(48, '\0')),
          "not a spatial axis");
  refused(dir.write("llong.nrrd",
                    "NRRD0004\ntype: long long\ndimension: 3\nsizes: 1 1 1\nencoding: raw\nendian: little\n\n" +
                        std::string(8, '\0')),
          "not one TopoVol keeps");
  refused(dir.write("huge.nrrd", head + "sizes: 100000 100000 100000\n\n"), "2^31-1");
  std::string nan = head + "sizes: 1 1 2\n\n" + std::string(8, '\0');
  nan[nan.size() - 2] = char(0xc0), nan[nan.size() - 1] = char(0x7f);
  refused(dir.write("nan.nrrd", nan), "NaN");
  refused(dir.write("png.nrrd", "\x89PNG\r\n\x1a\n"), "png.nrrd");
  // A gzip stream cut short, and detached data that is missing or a FIFO (which would block).
  const std::string gz = dir.file("whole.nrrd");
  writeNrrd(gz, extremeValues<double>(), nrrdTypeDouble, {nrrdEncodingGzip});
  const std::string bytes = [&] {
    std::ifstream in(gz, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  refused(dir.write("cut.nrrd", bytes.substr(0, bytes.size() - 40)), "received");
  refused(dir.write("missing.nhdr", head + "sizes: 2 2 2\ndata file: gone.raw\n"), "gone.raw");
  REQUIRE(mkfifo(dir.file("pipe.raw").c_str(), 0600) == 0);
  refused(dir.write("fifo.nhdr", head + "sizes: 2 2 2\ndata file: pipe.raw\n"), "not a regular file");
  dir.write("slice.raw", std::string(16, '\0'));
  // A numbered pattern is expanded by TopoVol's own format: the fuzzer's "%0z" once reached snprintf.
  refused(dir.write("pattern.nhdr", head + "sizes: 2 2 2\ndata file: s%0z 0 2 50\n"), "numbered pattern");
  refused(dir.write("far.nhdr", head + "sizes: 2 2 2\ndata file: s%d 0 9000000000000000000 1\n"), "numbered pattern");
  refused(dir.write("list.nhdr", head + "sizes: 2 2 2\ndata file: LIST\nslice.raw\npipe.raw\n"), "pipe.raw");
}
