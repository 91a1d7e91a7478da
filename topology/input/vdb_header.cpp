// Reading an OpenVDB file's header and grid descriptors with every length and offset bounded by the
// file's size (format: openvdb/io/Archive.cc, File.cc, GridDescriptor.cc).
#include "topology/input/vdb_header.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <fstream>

#include "topology/base/base.h"

namespace topovol {

namespace {

constexpr int64_t kVdbMagic = 0x56444220;  // "VDB " little endian
// 219 (no grid map, boost UUIDs) to 224 (multipass I/O, OpenVDB 6 to 11) share the layout read here.
constexpr uint32_t kOldestVersion = 219, kNewestVersion = 224;
constexpr uint32_t kMostEntries = 1 << 20;    // metadata entries or grids
constexpr uint32_t kLongestString = 1 << 16;  // a grid, type or metadata name

class Reader {
 public:
  Reader(const std::string& path, int64_t size) : path_(path), size_(size), in_(path, std::ios::binary) {
    if (!in_) throw InputError(path + ": cannot open the file");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_ + ": not a readable OpenVDB file (" + what + " at byte " + std::to_string(at_) + ")");
  }
  template <class T> T number(const char* what) {
    T x{};
    need(sizeof x, what);
    in_.read(reinterpret_cast<char*>(&x), sizeof x);
    at_ += int64_t(sizeof x);
    return x;
  }
  std::string text(const char* what) {
    const uint32_t length = number<uint32_t>(what);
    if (length > kLongestString) fail(std::string(what) + " of " + std::to_string(length) + " bytes");
    std::string s(length, '\0');
    need(length, what);
    in_.read(s.data(), length);
    at_ += length;
    return s;
  }
  std::string bytes(uint32_t count, const char* what) {
    need(count, what);
    std::string s(count, '\0');
    in_.read(s.data(), count);
    at_ += count;
    return s;
  }
  void skip(int64_t bytes, const char* what) {
    need(bytes, what);
    seek(at_ + bytes);
  }
  void seek(int64_t to) {
    at_ = to;
    in_.seekg(to);
  }
  int64_t at() const { return at_; }
  int64_t left() const { return size_ - at_; }
  void setEnd(int64_t end) { size_ = end; }  // reads past `end` fail as truncated

 private:
  void need(int64_t bytes, const char* what) {
    if (bytes < 0 || bytes > size_ - at_) fail(std::string("truncated: ") + what + " runs past the end");
  }
  std::string path_;
  int64_t size_, at_ = 0;
  std::ifstream in_;
};

// The bytes OpenVDB reads for a value of each fixed-size metadata type, whatever size the file
// gives it (TypedMetadata::readValue): a size that differs would put OpenVDB's next read elsewhere
// than ours.
uint32_t fixedMetadataSize(const std::string& type) {
  static const std::map<std::string, uint32_t> sizes{
      {"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},  {"double", 8}, {"vec2i", 8},
      {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12}, {"vec3s", 12}, {"vec3d", 24}, {"vec4i", 16},
      {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64}, {"mat4d", 128}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

// A blosc block's header (blosc.h): its uncompressed size at byte 4, its whole size at byte 12.
// OpenVDB pads fewer than 128 bytes to 128 before compressing them (StreamCompression.cc).
constexpr uint32_t kBloscHeader = 16, kBloscPadBytes = 128;

// OpenVDB reads a "__delayedload" value by its content, not its stated size
// (DelayedLoadMetadata::readValue): a count of entries, then the one-byte masks and the 8-byte
// compressed sizes, each either raw or in one blosc block. Each part must lie within the stated
// size, a blosc block must say it holds the part's bytes (or their padding), and the count must be no more
// than the bytes left (each entry is a leaf, whose 64-byte mask the grid holds).
void checkDelayedLoad(Reader& r, uint32_t size, int64_t mostEntries) {
  const std::string value = r.bytes(size, "a delayed-load metadata value");
  if (size == 0) return;
  size_t at = 0;
  auto word = [&]() {
    if (value.size() - at < 4) r.fail("a delayed-load metadata value that ends early");
    uint32_t x;
    std::memcpy(&x, value.data() + at, 4);
    at += 4;
    return x;
  };
  const uint32_t count = word();
  if (count > mostEntries) r.fail("a delayed-load metadata value of " + std::to_string(count) + " entries");
  auto part = [&](uint32_t stored, uint64_t bytes) {
    if (stored == 0) stored = uint32_t(std::min<uint64_t>(bytes, UINT32_MAX));
    else {
      uint32_t header[4];
      if (stored < kBloscHeader || value.size() - at < kBloscHeader) r.fail("a delayed-load metadata value that ends early");
      std::memcpy(header, value.data() + at, kBloscHeader);
      const bool padded = header[1] == kBloscPadBytes && bytes <= kBloscPadBytes;
      if ((header[1] != bytes && !padded) || header[3] != stored) r.fail("a delayed-load metadata block of the wrong size");
    }
    if (value.size() - at < stored) r.fail("a delayed-load metadata value that ends early");
    at += stored;
  };
  part(word(), count);
  if (const uint32_t stored = word(); stored != UINT32_MAX) part(stored, uint64_t(count) * 8);
}

void checkMetadata(Reader& r) {
  const uint32_t entries = r.number<uint32_t>("the metadata count");
  if (entries > kMostEntries) r.fail(std::to_string(entries) + " metadata entries");
  for (uint32_t i = 0; i < entries; ++i) {
    r.text("a metadata name");
    const std::string type = r.text("a metadata type");
    const uint32_t size = r.number<uint32_t>("a metadata size"), fixed = fixedMetadataSize(type);
    if (fixed != 0 && size != fixed)
      r.fail("a " + type.substr(0, 16) + " metadata value of " + std::to_string(size) + " bytes, not " + std::to_string(fixed));
    if (type == "__delayedload") checkDelayedLoad(r, size, r.left());
    else r.skip(size, "a metadata value");
  }
}

// The start of a grid's data, whose lengths OpenVDB would allocate for: its compression flags, its
// metadata and its transform's type name, each within the grid's bytes.
void checkGridStart(Reader& r, uint32_t version, int64_t end) {
  r.setEnd(end);
  if (version >= 222) r.number<uint32_t>("a grid's compression flags");
  checkMetadata(r);
  if (version >= 216) r.text("a grid's transform type");
}

}  // namespace

std::vector<VdbGridEntry> checkVdbFile(const std::string& path) {
  std::error_code ec;
  const int64_t size = int64_t(std::filesystem::file_size(path, ec));
  if (ec) throw InputError(path + ": cannot read the file size: " + ec.message());
  Reader r(path, size);
  if (r.number<int64_t>("the magic number") != kVdbMagic) r.fail("no VDB magic number");
  const uint32_t version = r.number<uint32_t>("the format version");
  if (version < kOldestVersion || version > kNewestVersion)
    r.fail("format version " + std::to_string(version) + "; TopoVol reads " + std::to_string(kOldestVersion) + " to " +
           std::to_string(kNewestVersion));
  r.skip(8, "the library version");
  if (r.number<char>("the grid offsets flag") != 1) r.fail("written without grid offsets, as a stream");
  r.skip(36, "the file's UUID");
  checkMetadata(r);
  const int32_t grids = r.number<int32_t>("the grid count");
  if (grids < 0 || uint32_t(grids) > kMostEntries) r.fail(std::to_string(grids) + " grids");
  std::vector<VdbGridEntry> out;
  for (int32_t g = 0; g < grids; ++g) {
    VdbGridEntry e;
    e.descriptor = r.at();
    auto withoutSuffix = [](const std::string& name) { return name.substr(0, name.find('\x1e')); };  // OpenVDB's, for unique names
    e.name = withoutSuffix(r.text("a grid name"));
    e.type = r.text("a grid type");
    e.parent = withoutSuffix(r.text("a grid's instance parent"));
    const int64_t header = r.number<int64_t>("a grid position"), blocks = r.number<int64_t>("a grid position");
    e.end = r.number<int64_t>("a grid position");
    e.begin = r.at();
    if (header != e.begin || blocks < header || e.end < blocks)
      r.fail("grid '" + e.name + "' has positions out of order");
    if (e.end > size)
      throw InputError(path + ": truncated: grid '" + e.name + "' ends at byte " + std::to_string(e.end) +
                       ", the file has " + std::to_string(size));
    checkGridStart(r, version, e.end);
    r.setEnd(size);
    r.seek(e.end);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace topovol
