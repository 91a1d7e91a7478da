// The stream over a file's pieces: the pieces in the order given, our own bytes between them, and
// a failed read after the last.
#include "topology/input/file_pieces.h"

#include <catch2/catch.hpp>

#include <istream>
#include <iterator>
#include <string>

#include "tests/support/temp_folder.h"

using namespace topovol;

TEST_CASE("a file's pieces read as one stream that ends after the last", "[input]") {
  const test::TempFolder folder("file_pieces");
  std::string text;
  for (int i = 0; i < 200000; ++i) text += char('a' + i % 26);  // longer than the buffer
  const std::string path = folder.write("f.bin", text);
  FilePiecesBuffer buffer(path, {{3, 7, {}}, {0, 0, "XY"}, {100, 150000, {}}, {10, 10, {}}, {199998, 200000, {}}});
  std::istream in(&buffer);
  const std::string read{std::istreambuf_iterator<char>(in), {}};
  CHECK(read == text.substr(3, 4) + "XY" + text.substr(100, 149900) + text.substr(199998));

  FilePiecesBuffer shortFile(path, {{0, 4, {}}});
  std::istream limited(&shortFile);
  limited.exceptions(std::ios::failbit | std::ios::badbit);
  char bytes[8];
  limited.read(bytes, 4);
  CHECK(std::string(bytes, 4) == "abcd");
  CHECK_THROWS_AS(limited.read(bytes, 1), std::ios_base::failure);

  FilePiecesBuffer pastTheEnd(path, {{199990, 300000, {}}});  // a range the file does not hold
  std::istream truncated(&pastTheEnd);
  truncated.exceptions(std::ios::failbit | std::ios::badbit);
  CHECK_THROWS_AS(truncated.read(bytes, 8), std::ios_base::failure);
}
