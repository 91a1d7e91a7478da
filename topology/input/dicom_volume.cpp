// DICOM to dense volume, through GDCM.
#include "topology/input/dicom_volume.h"

#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

#include "topology/base/base.h"
#include "topology/input/child_process.h"
#include "topology/input/raw_io.h"

namespace topovol {

namespace {

using Vec = std::array<double, 3>;

// What one file's header says, as far as the volume needs it.
struct SliceHeader {
  std::string file;
  std::string series;  // Series Instance UID
  unsigned columns = 0, rows = 0, frames = 0;
  ScalarType stored = ScalarType::UInt8;
  int bitsStored = 0;
  double intercept = 0, slope = 1;
  Vec position{}, spacing{1, 1, 1};
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
  double depth = 0;  // position along the slices' normal
};

double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec normalOf(const std::array<double, 6>& o) {
  return {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3]};
}

std::string text(const gdcm::DataSet& ds, uint16_t group, uint16_t element) {
  const gdcm::Tag tag(group, element);
  if (!ds.FindDataElement(tag)) return {};
  const gdcm::ByteValue* value = ds.GetDataElement(tag).GetByteValue();
  if (!value) return {};
  std::string s(value->GetPointer(), value->GetLength());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

// The header of `file` up to the pixel data; throws naming `what` (the folder and the file).
SliceHeader readHeader(const std::string& file, const std::string& what) {
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  if (!reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010))) throw InputError(what + ": not a readable DICOM file");
  const gdcm::File& f = reader.GetFile();
  const gdcm::DataSet& ds = f.GetDataSet();
  SliceHeader h;
  h.file = file;
  h.series = text(ds, 0x0020, 0x000e);
  const std::vector<unsigned> dims = gdcm::ImageHelper::GetDimensionsValue(f);
  h.columns = dims.at(0), h.rows = dims.at(1), h.frames = dims.size() > 2 ? std::max(1u, dims[2]) : 1u;
  const gdcm::PixelFormat pf = gdcm::ImageHelper::GetPixelFormatValue(f);
  const std::string photometric = text(ds, 0x0028, 0x0004);
  if (pf.GetSamplesPerPixel() != 1 || (photometric.rfind("MONOCHROME", 0) != 0 && !photometric.empty()))
    throw InputError(what + ": photometric interpretation " + shortText(photometric) +
                     " is not grey-scale; TopoVol reads scalar images");
  const bool signedPixels = pf.GetPixelRepresentation() == 1;
  switch (pf.GetBitsAllocated()) {
    case 8:
      h.stored = signedPixels ? ScalarType::Int8 : ScalarType::UInt8;
      break;
    case 16:
      h.stored = signedPixels ? ScalarType::Int16 : ScalarType::UInt16;
      break;
    case 32:
      h.stored = signedPixels ? ScalarType::Int32 : ScalarType::UInt32;
      break;
    default:
      throw InputError(what + ": " + std::to_string(pf.GetBitsAllocated()) +
                       " bits allocated a pixel; TopoVol reads 8, 16 and 32");
  }
  h.bitsStored = pf.GetBitsStored();
  if (h.bitsStored < 1 || h.bitsStored > pf.GetBitsAllocated() || pf.GetHighBit() != h.bitsStored - 1)
    throw InputError(what + ": bits stored " + std::to_string(h.bitsStored) + " with high bit " +
                     std::to_string(pf.GetHighBit()) + " in " + std::to_string(pf.GetBitsAllocated()) + " allocated");
  const std::vector<double> rescale = gdcm::ImageHelper::GetRescaleInterceptSlopeValue(f);
  h.intercept = rescale.at(0), h.slope = rescale.at(1);
  const std::vector<double> origin = gdcm::ImageHelper::GetOriginValue(f);
  const std::vector<double> spacing = gdcm::ImageHelper::GetSpacingValue(f);
  const std::vector<double> cosines = gdcm::ImageHelper::GetDirectionCosinesValue(f);
  for (int a = 0; a < 3; ++a) h.position[a] = origin.at(a), h.spacing[a] = spacing.at(a);
  for (int k = 0; k < 6; ++k) h.orientation[k] = cosines.at(k);
  for (double v : {h.intercept, h.slope, h.position[0], h.position[1], h.position[2], h.spacing[0], h.spacing[1]})
    if (!std::isfinite(v)) throw InputError(what + ": a position, spacing or rescale value is not finite");
  if (!(h.slope != 0)) throw InputError(what + ": rescale slope 0");
  if (!(h.spacing[0] > 0 && h.spacing[1] > 0)) throw InputError(what + ": pixel spacing must be positive");
  return h;
}

// The folder's slices: every regular file but hidden ones and DICOMDIR, sorted by name for the
// messages (the volume's order comes from the positions).
std::vector<std::string> sliceFiles(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || name == "DICOMDIR") continue;
    const std::string path = entry.path().string();
    if (!entry.is_regular_file())
      throw InputError(folder + ": " + name + ": is not a regular file (a series folder holds its slices only)");
    files.push_back(path);
  }
  if (ec) throw InputError(folder + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(folder + ": the folder holds no DICOM slices");
  return files;
}

std::string sliceName(const std::string& folder, const SliceHeader& h) {
  return folder + ": " + std::filesystem::path(h.file).filename().string();
}

// Checks that the slices are one series of one size, pixel format and orientation, sorts them
// along the normal, and returns the distance between slices (refusing duplicates and gaps).
double orderSeries(std::vector<SliceHeader>& slices, const std::string& folder) {
  const SliceHeader& first = slices.front();
  for (const SliceHeader& s : slices) {
    auto differs = [&](const std::string& what) {
      throw InputError(sliceName(folder, s) + ": " + what + " differs from " +
                       std::filesystem::path(first.file).filename().string() + "'s (a mixed series)");
    };
    if (s.series != first.series) differs("the series (Series Instance UID " + shortText(s.series) + ")");
    if (s.columns != first.columns || s.rows != first.rows)
      differs("the size " + std::to_string(s.columns) + "x" + std::to_string(s.rows));
    if (s.stored != first.stored || s.bitsStored != first.bitsStored) differs("the pixel format");
    if (s.frames != 1)
      throw InputError(sliceName(folder, s) + ": a multi-frame file in a series folder; open it alone");
    for (int k = 0; k < 6; ++k)
      if (std::fabs(s.orientation[k] - first.orientation[k]) > 1e-4) differs("the orientation");
    if (s.spacing[0] != first.spacing[0] || s.spacing[1] != first.spacing[1]) differs("the pixel spacing");
  }
  const Vec normal = normalOf(first.orientation);
  for (SliceHeader& s : slices) s.depth = dot(s.position, normal);
  std::stable_sort(slices.begin(), slices.end(),
                   [](const SliceHeader& a, const SliceHeader& b) { return a.depth < b.depth; });
  if (slices.size() == 1) return first.spacing[2] > 0 ? first.spacing[2] : 1.0;
  std::vector<double> steps;
  for (std::size_t i = 1; i < slices.size(); ++i) steps.push_back(slices[i].depth - slices[i - 1].depth);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double step = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const SliceHeader& s = slices[i + 1];
    const std::string previous = std::filesystem::path(slices[i].file).filename().string();
    if (!(steps[i] > 1e-6 * std::max(1.0, std::fabs(step))))
      throw InputError(sliceName(folder, s) + ": at the same position as " + previous);
    if (std::fabs(steps[i] - step) > 0.01 * step)
      throw InputError(sliceName(folder, s) + ": " + shortNumber(steps[i]) + " from " + previous +
                       " where the series steps " + shortNumber(step) +
                       (steps[i] > step ? " (a gap: a slice missing?)" : " (uneven slices)"));
  }
  return step;
}

// The type the rescaled values keep (see readDicomVolume).
ScalarType keptType(const std::vector<SliceHeader>& slices) {
  const SliceHeader& first = slices.front();
  bool identity = true, integral = true;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const bool signedPixels =
      first.stored == ScalarType::Int8 || first.stored == ScalarType::Int16 || first.stored == ScalarType::Int32;
  const double range = std::ldexp(1.0, first.bitsStored);
  const double storedLo = signedPixels ? -range / 2 : 0, storedHi = signedPixels ? range / 2 - 1 : range - 1;
  for (const SliceHeader& s : slices) {
    identity = identity && s.slope == 1 && s.intercept == 0;
    integral = integral && s.slope == std::round(s.slope) && s.intercept == std::round(s.intercept);
    for (double v : {storedLo * s.slope + s.intercept, storedHi * s.slope + s.intercept})
      lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (identity) return first.stored;
  if (integral && lo >= -32768 && hi <= 32767) return ScalarType::Int16;
  if (integral && lo >= -2147483648.0 && hi <= 2147483647.0) return ScalarType::Int32;
  return scalarTypeSize(first.stored) == 4 ? ScalarType::Float64 : ScalarType::Float32;
}

// The stored value of pixel i: only the stored bits, sign-extended for signed pixels.
template <class T> double storedValue(const T* pixels, std::size_t i, int bitsStored) {
  if constexpr (std::is_integral_v<T>) {
    if (bitsStored < int(8 * sizeof(T))) {
      using U = std::make_unsigned_t<T>;
      const U mask = U((U(1) << bitsStored) - 1), bits = U(U(pixels[i]) & mask);
      if (std::is_signed_v<T> && (bits >> (bitsStored - 1)) & 1) return double(bits) - std::ldexp(1.0, bitsStored);
      return double(bits);
    }
  }
  return double(pixels[i]);
}

// Decodes `h`'s pixels (GDCM decompresses): the stored values, as the file holds them.
std::string decodePixels(const SliceHeader& h, const std::string& what) {
  gdcm::ImageReader reader;
  reader.SetFileName(h.file.c_str());
  // GDCM reads a file cut inside its pixel data as a whole one, only warning "Incomplete Pixel
  // Data found": its warnings are caught here to refuse such a file.
  std::ostringstream warnings;
  gdcm::Trace::SetWarningStream(warnings);
  gdcm::Trace::SetWarning(true);
  const bool read = reader.Read();
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetWarningStream(std::cerr);
  if (!read) throw InputError(what + ": the pixel data cannot be read");
  if (warnings.str().find("Incomplete Pixel Data") != std::string::npos)
    throw InputError(what + ": the pixel data are truncated");
  const gdcm::Image& image = reader.GetImage();
  const std::size_t bytes = std::size_t(h.columns) * h.rows * h.frames * scalarTypeSize(h.stored);
  if (image.GetBufferLength() != bytes)
    throw InputError(what + ": the pixel data hold " + std::to_string(image.GetBufferLength()) + " bytes where " +
                     std::to_string(bytes) + " were expected");
  std::string buffer(bytes, '\0');
  if (!image.GetBuffer(buffer.data()))
    throw InputError(what + ": the pixel data cannot be decoded (truncated or an unsupported compression)");
  return buffer;
}

// Stores `h`'s decoded pixels into `volume` from voxel `offset` on, rescaled.
void convertPixels(const SliceHeader& h, const std::string& buffer, Volume& volume, int64_t offset) {
  const std::size_t count = buffer.size() / scalarTypeSize(h.stored);
  Volume stored;  // no voxels: only to dispatch on the stored type
  stored.type = h.stored;
  visitValues(stored, [&](const auto* typed) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(typed)>>;
    const T* pixels = reinterpret_cast<const T*>(buffer.data());
    visitValues(volume, [&](const auto* out) {
      using O = std::remove_const_t<std::remove_pointer_t<decltype(out)>>;
      O* target = volume.data<O>() + offset;
      for (std::size_t i = 0; i < count; ++i)
        target[i] = O(storedValue(pixels, i, h.bitsStored) * h.slope + h.intercept);
    });
  });
}

// Every number of a header, for sending it from the reading process (see readIsolated).
template <class F> void numbersOf(SliceHeader& h, F&& f) {
  for (auto* u : {&h.columns, &h.rows, &h.frames}) f(*u);
  f(h.stored), f(h.bitsStored), f(h.intercept), f(h.slope);
  for (double& v : h.position) f(v);
  for (double& v : h.spacing) f(v);
  for (double& v : h.orientation) f(v);
}

// Runs `read(k)` for k < count in a child process (GDCM's assertions abort it on some corrupt
// files, and a corrupt length can make it allocate gigabytes or loop) and `take(k, record)` here
// on each result, a record at most `mostBytes`; the child may map 4 x `mostBytes` + 256 MiB more
// than at its start and spend 60 s a file. An InputError in the child comes back as itself, a
// child that dies as an InputError naming the file it was reading (`names[k]`).
template <class Read, class Take> void readIsolated(std::size_t count, const std::vector<std::string>& names,
                                                    std::size_t mostBytes, Read read, Take take) {
  constexpr std::size_t kReaderBytes = std::size_t{256} << 20;
  constexpr unsigned kSecondsPerFile = 60;
  std::size_t received = 0;
  const int signal = runInChild(
      [&](const RecordPipe& out) {
        limitChildMemory(4 * mostBytes + kReaderBytes);
        for (std::size_t k = 0; k < count; ++k) {
          restartChildTimer(kSecondsPerFile);
          try {
            const std::string record = read(k);
            out.write("1", 1);
            out.writeText(record);
          } catch (const InputError& e) {
            out.write("0", 1);
            out.writeText(e.what());
            return;
          }
        }
      },
      [&](const RecordPipe& in) {
        char kind = 0;
        std::string record;
        constexpr std::size_t kMostMessage = 1 << 16;
        for (; received < count && in.read(&kind, 1) && in.readText(record, std::max(mostBytes, kMostMessage));
             ++received) {
          if (kind != '1') throw InputError(record);
          take(received, record);
        }
      });
  if (received < count)
    throw InputError(names[received] + ": GDCM stopped reading it (" +
                     (signal == SIGABRT   ? "an assertion in the library"
                      : signal == SIGALRM ? "over a minute"
                      : signal            ? "signal " + std::to_string(signal)
                                          : "its reader failed, out of memory or on an error of its own") +
                     "); the file is corrupt");
}

// A header as one record: its numbers, then the series UID (which may hold any byte).
std::string headerRecord(SliceHeader h) {
  std::string record;
  numbersOf(h, [&](auto& v) { record.append(reinterpret_cast<const char*>(&v), sizeof v); });
  return record + h.series;
}

SliceHeader headerFrom(const std::string& file, const std::string& record) {
  SliceHeader h;
  h.file = file;
  std::size_t at = 0;
  numbersOf(h, [&](auto& v) {
    if (at + sizeof v > record.size()) throw std::logic_error("short header record");
    std::memcpy(&v, record.data() + at, sizeof v);
    at += sizeof v;
  });
  h.series = record.substr(at);
  return h;
}

}  // namespace

Volume readDicomVolume(const std::string& path, const WorkAfterLoad& work) {
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetError(false);
  gdcm::Trace::SetDebug(false);
  const bool folder = std::filesystem::is_directory(path);
  if (!folder) checkRegularFile(path, "DICOM file");
  const std::vector<std::string> files = folder ? sliceFiles(path) : std::vector<std::string>{path};
  std::vector<std::string> names;
  for (const std::string& file : files)
    names.push_back(folder ? path + ": " + std::filesystem::path(file).filename().string() : path);
  std::vector<SliceHeader> slices;
  constexpr std::size_t kMostHeaderRecord = 1 << 16;
  readIsolated(
      files.size(), names, kMostHeaderRecord,
      [&](std::size_t k) { return headerRecord(readHeader(files[k], names[k])); },
      [&](std::size_t k, const std::string& record) { slices.push_back(headerFrom(files[k], record)); });
  const double step = folder ? orderSeries(slices, path) : (slices[0].spacing[2] > 0 ? slices[0].spacing[2] : 1.0);
  const SliceHeader& first = slices.front();
  const Dims dims{first.columns, first.rows, folder ? int64_t(slices.size()) : int64_t(first.frames)};
  const ScalarType type = keptType(slices);
  // The decoded pixels of one file come as one record before they are converted: for a multi-frame
  // file that is a copy of the whole volume in its stored type, counted with it.
  const std::size_t storedBytes = std::size_t(first.columns) * first.rows * first.frames * scalarTypeSize(first.stored);
  WorkAfterLoad withRecord = work;
  withRecord.bytesPerVoxel += double(storedBytes) / double(first.columns * first.rows * std::max<int64_t>(1, dims[2]));
  withRecord.what = work.what.empty() ? "a file's decoded pixels" : work.what + " and a file's decoded pixels";
  Volume volume = makeVolume(dims, type, path, withRecord);
  volume.spacing = {first.spacing[0], first.spacing[1], step};
  volume.origin = first.position;
  const int64_t perSlice = int64_t(first.columns) * first.rows * first.frames;
  std::vector<std::string> sorted;
  for (const SliceHeader& h : slices) sorted.push_back(folder ? sliceName(path, h) : path);
  readIsolated(
      slices.size(), sorted, storedBytes, [&](std::size_t k) { return decodePixels(slices[k], sorted[k]); },
      [&](std::size_t k, const std::string& record) {
        if (record.size() != storedBytes)
          throw InputError(sorted[k] + ": the pixel data differ in size from the header's");
        convertPixels(slices[k], record, volume, int64_t(k) * perSlice);
      });
  checkFiniteValues(volume, path);
  return volume;
}

}  // namespace topovol
