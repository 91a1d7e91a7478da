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

// Reads one chunk's length (negative: stored uncompressed) and then, if it is stored uncompressed
// and of the expected size, its values into `data`; if data is null, skips the chunk. Otherwise
// returns the compressed bytes (their count in `length`), refusing a length past what compressing
// numBytes can give (OpenVDB stores a chunk compressed only when that is smaller; blosc adds a
// 16-byte header), which would otherwise ask for exabytes.
std::unique_ptr<char[]> compressedChunk(std::istream& is, char* data, size_t numBytes, const char* what,
                                        int64_t& length) {
  is.read(reinterpret_cast<char*>(&length), 8);
  if (!is.good()) OPENVDB_THROW(RuntimeError, "Stream failure reading the size of a " << what << " chunk");
  // The byte count, in unsigned arithmetic: the length may be INT64_MIN, whose negation overflows.
  const uint64_t stored = length <= 0 ? 0 - uint64_t(length) : uint64_t(length);
  if (length <= 0 && stored != numBytes)
    OPENVDB_THROW(RuntimeError,
                  "Expected a " << numBytes << "-byte uncompressed " << what << " chunk, the file gives " << stored);
  if (length > 0 && stored > numBytes + numBytes / 100 + 64)
    OPENVDB_THROW(RuntimeError, "A " << what << " chunk of " << length << " bytes for " << numBytes << " bytes of values");
  if (data == nullptr) {
    is.seekg(std::streamoff(stored), std::ios_base::cur);
    return nullptr;
  }
  if (length <= 0) {
    is.read(data, std::streamsize(stored));
    return nullptr;
  }
  std::unique_ptr<char[]> compressed(new char[size_t(length)]);
  is.read(compressed.get(), length);
  return compressed;
}

}  // namespace

void unzipFromStream(std::istream& is, char* data, size_t numBytes) {
  int64_t length = 0;
  const std::unique_ptr<char[]> zipped = compressedChunk(is, data, numBytes, "zip", length);
  if (!zipped) return;
  uLongf unzipped = numBytes;
  const int status = uncompress(reinterpret_cast<Bytef*>(data), &unzipped,
                                reinterpret_cast<const Bytef*>(zipped.get()), uLongf(length));
  if (status != Z_OK || unzipped != numBytes)
    OPENVDB_THROW(RuntimeError, "Expected to decompress " << numBytes << " bytes of a zip chunk, got " << unzipped);
}

void bloscFromStream(std::istream& is, char* data, size_t numBytes) {
  int64_t length = 0;
  const std::unique_ptr<char[]> compressed = compressedChunk(is, data, numBytes, "blosc", length);
  if (!compressed) return;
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
