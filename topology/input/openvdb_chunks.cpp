// OpenVDB 10.0's readers of one compressed chunk of values, with the length check first.
//
// OpenVDB 10.0 (Debian 12's) reads an uncompressed chunk's length from the file and then that many
// bytes into a buffer sized for the chunk it expects, comparing the two only afterwards (later
// OpenVDB releases compare first): a corrupt length overflows the heap (found by the VDB fuzz
// harness under AddressSanitizer; before, as glibc's "free(): invalid next size" in a later free).
// The library calls these two functions through its dynamic symbol table, so definitions in the
// executable take their place (the CMake target exports them, see CMakeLists.txt). Otherwise they
// do what OpenVDB 10.0's do, and a blosc chunk is validated against its bytes before decoding.
#include <blosc.h>
#include <zlib.h>

#include <cstdint>
#include <istream>
#include <memory>

#include <openvdb/Exceptions.h>
#include <openvdb/io/Compression.h>

namespace openvdb {
OPENVDB_USE_VERSION_NAMESPACE
namespace OPENVDB_VERSION_NAME {
namespace io {

namespace {

// The chunk's length as the file gives it: negative for values stored uncompressed. Such a chunk
// is read (or skipped) only if it is the expected size; returns true once it is.
bool readPlainChunk(std::istream& is, char* data, size_t numBytes, int64_t length, const char* what) {
  if (length > 0) return false;
  if (uint64_t(-length) != numBytes)
    OPENVDB_THROW(RuntimeError,
                  "Expected a " << numBytes << "-byte uncompressed " << what << " chunk, the file gives " << -length);
  if (data == nullptr)
    is.seekg(-length, std::ios_base::cur);
  else
    is.read(data, -length);
  return true;
}

// The chunk's length, refused past what compressing numBytes can give (OpenVDB stores a chunk
// compressed only when that is smaller; blosc adds a 16-byte header): a corrupt length would
// otherwise ask for exabytes.
int64_t chunkLength(std::istream& is, size_t numBytes, const char* what) {
  int64_t length = 0;
  is.read(reinterpret_cast<char*>(&length), 8);
  if (!is.good()) OPENVDB_THROW(RuntimeError, "Stream failure reading the size of a " << what << " chunk");
  if (length > 0 && uint64_t(length) > numBytes + numBytes / 100 + 64)
    OPENVDB_THROW(RuntimeError, "A " << what << " chunk of " << length << " bytes for " << numBytes << " bytes of values");
  return length;
}

}  // namespace

void unzipFromStream(std::istream& is, char* data, size_t numBytes) {
  const int64_t length = chunkLength(is, numBytes, "zip");
  if (readPlainChunk(is, data, numBytes, length, "zip")) return;
  if (data == nullptr) {
    is.seekg(length, std::ios_base::cur);
    return;
  }
  std::unique_ptr<Bytef[]> zipped(new Bytef[size_t(length)]);
  is.read(reinterpret_cast<char*>(zipped.get()), length);
  uLongf unzipped = numBytes;
  const int status = uncompress(reinterpret_cast<Bytef*>(data), &unzipped, zipped.get(), uLongf(length));
  if (status != Z_OK || unzipped != numBytes)
    OPENVDB_THROW(RuntimeError, "Expected to decompress " << numBytes << " bytes of a zip chunk, got " << unzipped);
}

void bloscFromStream(std::istream& is, char* data, size_t numBytes) {
  const int64_t length = chunkLength(is, numBytes, "blosc");
  if (readPlainChunk(is, data, numBytes, length, "blosc")) return;
  if (data == nullptr) {
    is.seekg(length, std::ios_base::cur);
    return;
  }
  std::unique_ptr<char[]> compressed(new char[size_t(length)]);
  is.read(compressed.get(), length);
  size_t decoded = 0;
  if (blosc_cbuffer_validate(compressed.get(), size_t(length), &decoded) != 0 || decoded != numBytes)
    OPENVDB_THROW(RuntimeError, "A blosc chunk of " << length << " bytes that does not decode to " << numBytes);
  const int unpacked = blosc_decompress_ctx(compressed.get(), data, numBytes, 1);
  if (unpacked != int64_t(numBytes))
    OPENVDB_THROW(RuntimeError, "Expected to decompress " << numBytes << " bytes of a blosc chunk, got " << unpacked);
}

}  // namespace io
}  // namespace OPENVDB_VERSION_NAME
}  // namespace openvdb
