// Messages on one printable line: long words cut, line breaks as spaces, a corrupt file's bytes
// (control characters, bytes that are not UTF-8) as \xHH, UTF-8 names kept.
#include "topology/base/error.h"

#include <catch2/catch.hpp>

#include <string>

using namespace topovol;

TEST_CASE("messages are one printable line", "[base]") {
  CHECK(shortMessage("a.nrrd: data file: s\x8c\xff%0z 0 2") == "a.nrrd: data file: s\\x8c\\xff%0z 0 2");
  CHECK(shortMessage("x: bad\x01tab\there") == "x: bad\\x01tab\\x09here");
  CHECK(shortMessage("first line\nsecond") == "first line second");
  CHECK(shortMessage("Bücher/Zähne.nii: ok") == "Bücher/Zähne.nii: ok");
  CHECK(shortMessage("cut \xc3") == "cut \\xc3");  // a sequence cut at the end
  const std::string longWord(500, 'a');
  CHECK(shortMessage("f: " + longWord).size() < 300);
}
