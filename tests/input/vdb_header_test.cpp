// The checks before OpenVDB reads a file: a "__delayedload" metadata value, which OpenVDB reads by
// its content, passes as OpenVDB writes it (raw, padded and compressed blocks) and is refused,
// naming it, when its content disagrees with its size.
#include "topology/input/vdb_header.h"

#include <catch2/catch.hpp>

#include <openvdb/openvdb.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "topology/base/base.h"
#include "tests/support/temp_folder.h"

using namespace topovol;

namespace {

// A grid of `leaves` leaf nodes in a row, written by OpenVDB with its delayed-load metadata.
std::string writeGrid(const topovol::test::TempFolder& dir, int leaves) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  auto acc = grid->getAccessor();
  for (int i = 0; i < leaves; ++i) acc.setValue({8 * i, 0, 0}, float(i + 1));
  const std::string path = dir.file("leaves_" + std::to_string(leaves) + ".vdb");
  openvdb::io::File(path).write({grid});
  return path;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Where the delayed-load value's bytes begin (after its type name and stated size).
size_t delayedLoadValue(const std::string& bytes) {
  const size_t type = bytes.find("__delayedload");
  REQUIRE(type != std::string::npos);
  return type + std::strlen("__delayedload") + 4;
}

uint32_t wordAt(const std::string& bytes, size_t at) {
  uint32_t x;
  std::memcpy(&x, bytes.data() + at, 4);
  return x;
}

void setWord(std::string& bytes, size_t at, uint32_t x) { std::memcpy(bytes.data() + at, &x, 4); }

std::string refusal(const std::string& path) {
  try {
    checkVdbFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("delayed-load metadata as OpenVDB writes it passes the check", "[input]") {
  const topovol::test::TempFolder dir("vdb_header");
  // 1 leaf: raw masks; 100: a mask block padded to 128 bytes; 3000: compressed masks and sizes.
  for (const int leaves : {1, 100, 3000}) {
    INFO(leaves << " leaves");
    const std::string path = writeGrid(dir, leaves);
    const std::string bytes = readAll(path);
    const size_t value = delayedLoadValue(bytes);
    CHECK(wordAt(bytes, value) == uint32_t(leaves));
    if (leaves == 100) CHECK(wordAt(bytes, value + 8 + 4) == 128);  // the padded block's stated bytes
    CHECK(checkVdbFile(path).size() == 1);
  }
}

TEST_CASE("delayed-load metadata that disagrees with its size is refused", "[input]") {
  const topovol::test::TempFolder dir("vdb_header_bad");
  for (const int leaves : {1, 100, 3000}) {
    const std::string good = readAll(writeGrid(dir, leaves));
    const size_t value = delayedLoadValue(good);
    const uint32_t maskBytes = wordAt(good, value + 4);  // 0: raw masks follow
    auto refused = [&](const std::string& what, size_t at, uint32_t word) {
      INFO(leaves << " leaves, " << what);
      std::string bad = good;
      setWord(bad, at, word);
      const std::string message = refusal(dir.write("bad.vdb", bad));
      CHECK(message.find("bad.vdb: not a readable OpenVDB file (a delayed-load metadata") != std::string::npos);
    };
    refused("a count past the value", value, uint32_t(good.size()));
    refused("a count of 2^30", value, 1u << 30);
    if (maskBytes == 0) {
      refused("raw masks past the value", value, 4000);
    } else {
      refused("a block larger than the value", value + 4, 100000);
      refused("a block stating other bytes", value + 8 + 4, uint32_t(leaves) + 200);
      refused("a block stating another size", value + 8 + 12, maskBytes + 1);
    }
  }
}
