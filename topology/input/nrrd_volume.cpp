// NRRD to dense volume, through teem.
#include "topology/input/nrrd_volume.h"

#include <teem/nrrd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include "topology/base/base.h"
#include "topology/input/raw_io.h"

namespace topovol {

namespace {

// teem's own nrrd, freed with its data.
struct NrrdDeleter {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
struct IoDeleter {
  void operator()(NrrdIoState* io) const { nrrdIoStateNix(io); }
};
using NrrdPtr = std::unique_ptr<Nrrd, NrrdDeleter>;

// The innermost line of teem's error stack ("[nrrd] _nrrdEncodingRaw_read: ..."), without its
// key and function, so that the message stays one line.
std::string teemError() {
  char* text = biffGetDone(NRRD);
  std::string all = text ? text : "unknown error";
  free(text);
  std::istringstream lines(all);
  std::string line, last;
  while (std::getline(lines, line))
    if (!line.empty()) last = line;
  if (last.rfind("[nrrd] ", 0) == 0) last.erase(0, 7);
  const std::size_t colon = last.find(": ");
  if (colon != std::string::npos && last.find(' ') > colon) last.erase(0, colon + 2);
  return last;
}

bool scalarTypeOfNrrd(int nrrdType, ScalarType& type) {
  switch (nrrdType) {
    case nrrdTypeChar:
      type = ScalarType::Int8;
      return true;
    case nrrdTypeUChar:
      type = ScalarType::UInt8;
      return true;
    case nrrdTypeShort:
      type = ScalarType::Int16;
      return true;
    case nrrdTypeUShort:
      type = ScalarType::UInt16;
      return true;
    case nrrdTypeInt:
      type = ScalarType::Int32;
      return true;
    case nrrdTypeUInt:
      type = ScalarType::UInt32;
      return true;
    case nrrdTypeFloat:
      type = ScalarType::Float32;
      return true;
    case nrrdTypeDouble:
      type = ScalarType::Float64;
      return true;
    default:
      return false;
  }
}

// teem formats its error messages into a fixed buffer of about 1 KB and overflows it (a
// fortified abort) when a field it cannot parse is long: 955 bytes of "spacings:", "kinds:" or an
// unknown field's name did. Comments and key/value pairs are never echoed and may be longer.
constexpr std::size_t kLongestField = 512;

// Whether a header line is a comment or a key/value pair, as teem tells them: a pair's first colon
// begins ":=" ("endian...: x:=y" is a field, echoed when teem cannot parse it).
bool commentOrPair(const std::string& line) {
  const std::size_t colon = line.find(':');
  return line[0] == '#' || (colon != std::string::npos && line.compare(colon, 2, ":=") == 0);
}

// One line of at most `most` bytes kept and its length; false at the end of the file. Past `most`
// bytes, only a comment or key/value pair is read on to its end; any other line stops there, its
// length most + 1, to be refused (a binary file need not hold an end of line for gigabytes).
bool boundedLine(std::istream& in, std::string& line, std::size_t most, std::size_t& length) {
  line.clear();
  length = 0;
  int c;
  while ((c = in.get()) != EOF && c != '\n') {
    if (length++ < most)
      line.push_back(char(c));
    else if (length == most + 1 && !commentOrPair(line))  // (decided once, at the first byte past)
      return true;
  }
  return c != EOF || length > 0;
}

// Checks what teem would read of the header before it reads it: each field line's length, and the
// data files it names ("data file: NAME", "LIST" and the names after it, or a printf pattern with
// min, max and step), relative to the header's folder. teem opens them even for the header alone,
// and opening a FIFO would block, so each is checked to be a regular file first.
void checkHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t length = 0;
  constexpr int kMostHeaderLines = 4096, kMostDataFiles = 1 << 20;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  auto check = [&](const std::string& name) {
    const std::filesystem::path file(name);
    try {
      checkRegularFile(file.is_absolute() ? name : (folder / file).string(), "data file");
    } catch (const InputError& e) {
      throw InputError(path + ": data file: " + e.what());
    }
  };
  auto checkLength = [&](int n, const std::string& what) {
    if (length > kLongestField)
      throw InputError(path + ": " + what + " (line " + std::to_string(n) + ") is over " +
                       std::to_string(kLongestField) + " bytes long; TopoVol reads NRRD header lines of at most " +
                       std::to_string(kLongestField) + " bytes, comments and key/value pairs apart");
  };
  for (int n = 1; n <= kMostHeaderLines && boundedLine(in, line, kLongestField, length) && length > 0 && line != "\r";
       ++n) {
    if (commentOrPair(line)) continue;
    const std::size_t colon = line.find(':');
    checkLength(n, colon == std::string::npos || colon > 64 ? "a header line" : "field \"" + line.substr(0, colon) + "\"");
    std::string rest;
    for (const char* key : {"data file:", "datafile:"})
      if (line.rfind(key, 0) == 0) rest = line.substr(std::strlen(key));
    std::istringstream words(rest);
    std::string first;
    if (!(words >> first)) continue;
    if (first == "LIST") {
      for (int k = 1; k <= kMostDataFiles && boundedLine(in, line, kLongestField, length); ++k) {
        checkLength(n + k, "a data file's name");
        if (length > 0) check(line);
      }
      return;
    }
    long long lo = 0, hi = 0, step = 0;
    if (first.find('%') != std::string::npos && words >> lo >> hi >> step) {
      // A printf pattern with min, max and step: expanded here by a format of TopoVol's own (the
      // file's is never handed to printf), the numbers bounded as teem's ints are.
      static const std::regex pattern(R"(^([^%]*)%(0?)([0-9]{0,3})d([^%]*)$)");
      std::smatch m;
      constexpr long long kMostNumber = 1 << 30;
      if (!std::regex_match(first, m, pattern) || step == 0 || std::llabs(lo) > kMostNumber ||
          std::llabs(hi) > kMostNumber || (hi - lo) / step < 0 || (hi - lo) / step >= kMostDataFiles)
        throw InputError(path + ": data file: " + shortText(line) +
                         ": a numbered pattern holds one %d and a min, max and step that reach max");
      const int width = m[3].length() ? std::stoi(m[3].str()) : 0;
      for (long long i = lo; step > 0 ? i <= hi : i >= hi; i += step) {
        char number[64];
        std::snprintf(number, sizeof number, m[2].length() ? "%0*lld" : "%*lld", width, i);
        check(m[1].str() + number + m[4].str());
      }
    } else if (first != "." && first.find('%') == std::string::npos) {
      check(first);
    }
    return;
  }
}

// Reads the header (teem's skipData) or the whole file into a new nrrd; throws teem's message.
NrrdPtr load(const std::string& path, bool headerOnly) {
  NrrdPtr n(nrrdNew());
  std::unique_ptr<NrrdIoState, IoDeleter> io(nrrdIoStateNew());
  io->skipData = headerOnly ? 1 : 0;
  nrrdStateVerboseIO = 0;
  if (nrrdLoad(n.get(), path.c_str(), io.get())) throw InputError(path + ": " + teemError());
  if (io->format != nrrdFormatNRRD) throw InputError(path + ": not a NRRD file (no NRRD000x magic)");
  return n;
}

}  // namespace

Volume readNrrdVolume(const std::string& path, const WorkAfterLoad& work) {
  checkRegularFile(path, "volume file");
  checkHeader(path);
  const NrrdPtr header = load(path, true);
  ScalarType type;
  if (!scalarTypeOfNrrd(header->type, type))
    throw InputError(path + ": type: " + airEnumStr(nrrdType, header->type) +
                     " is not one TopoVol keeps (int8 to int32, uint8 to uint32, float, double)");
  Dims dims{1, 1, 1};
  for (unsigned a = 0; a < header->dim; ++a) {
    const auto size = static_cast<int64_t>(header->axis[a].size);
    const int kind = header->axis[a].kind;
    if (a < 3 && kind != nrrdKindUnknown && !nrrdKindIsDomain(kind))
      throw InputError(path + ": kinds: axis " + std::to_string(a) + " is " + airEnumStr(nrrdKind, kind) +
                       ", not a spatial axis; TopoVol reads scalar volumes");
    if (a < 3)
      dims[a] = size;
    else if (size != 1)
      throw InputError(path + ": sizes: axis " + std::to_string(a) + " has " + std::to_string(size) +
                       " samples; TopoVol reads scalar volumes of at most three axes");
  }
  // teem allocates its own copy of the values while reading: count it with the volume.
  WorkAfterLoad withCopy = work;
  withCopy.bytesPerVoxel += double(scalarTypeSize(type));
  withCopy.what = work.what.empty() ? "teem's copy while reading" : work.what + " and teem's copy while reading";
  Volume volume = makeVolume(dims, type, path, withCopy);
  for (unsigned a = 0; a < std::min(3u, header->dim); ++a) {
    double spacing = 1, direction[NRRD_SPACE_DIM_MAX];
    const int status = nrrdSpacingCalculate(header.get(), a, &spacing, direction);
    if (status != nrrdSpacingStatusDirection && status != nrrdSpacingStatusScalarNoSpace &&
        status != nrrdSpacingStatusScalarWithSpace)
      continue;  // no spacing given: one unit
    if (!(std::isfinite(spacing) && spacing > 0))
      throw InputError(path + ": axis " + std::to_string(a) + " has spacing " + shortNumber(spacing) +
                       "; it must be finite and positive");
    volume.spacing[a] = spacing;
  }
  double origin[NRRD_SPACE_DIM_MAX];
  if (nrrdSpaceOriginGet(header.get(), origin) == 3 && std::isfinite(origin[0] + origin[1] + origin[2]))
    volume.origin = {origin[0], origin[1], origin[2]};
  const NrrdPtr full = load(path, false);
  if (nrrdElementNumber(full.get()) != static_cast<std::size_t>(volume.voxelCount()) || full->type != header->type)
    throw InputError(path + ": the data do not match the header read before (the file changed while reading)");
  std::memcpy(volume.bytes.data(), full->data, volume.bytes.size());
  checkFiniteValues(volume, path);
  return volume;
}

}  // namespace topovol
