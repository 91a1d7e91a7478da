// All-or-nothing output files: a failed write leaves the old file and no temporary.
#include "topology/base/atomic_file.h"
#include "topology/base/error.h"

#include <catch2/catch.hpp>

#include <fstream>

#include "tests/support/temp_folder.h"

using namespace topovol;
namespace fs = std::filesystem;

TEST_CASE("a failed write leaves the old file and no temporary", "[base]") {
  const topovol::test::TempFolder dir("atomic");
  const std::string path = dir.write("keep.raw", "kkkkk");
  CHECK_THROWS(writeFileAtomically(path, [](std::ostream& out) {
    out << "partial";
    throw InputError("interrupted");
  }));
  CHECK(fs::file_size(path) == 5);
  CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 1);
  CHECK_THROWS_AS(writeFileAtomically(dir.file("no/such/folder.raw"), [](std::ostream&) {}), InputError);
}
