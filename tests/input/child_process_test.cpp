// The child process GDCM runs in: records reach the parent, and a fault ends the child with its
// signal even where this process has a handler for it (as a fuzzer or sanitizer installs).
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>
#include <cstdlib>
#include <string>

#include "topology/input/child_process.h"

using namespace topovol;

namespace {

// Ends the process as libFuzzer's handler does: exit, not the signal.
void exitInstead(int) { _exit(77); }

std::string readAll(const RecordPipe& pipe) {
  std::string text, all;
  while (pipe.readText(text, 100)) all += text;
  return all;
}

}  // namespace

TEST_CASE("a child's records reach the parent, and its faults end it by their signal", "[input]") {
  std::string got;
  CHECK(runInChild([](const RecordPipe& p) { p.writeText("one"), p.writeText("two"); },
                   [&](const RecordPipe& p) { got = readAll(p); }) == 0);
  CHECK(got == "onetwo");
  for (const int fault : {SIGABRT, SIGSEGV}) {
    struct sigaction handler {
    }, before{};
    handler.sa_handler = exitInstead;
    sigaction(fault, &handler, &before);
    got.clear();
    const int ended = runInChild(
        [&](const RecordPipe& p) {
          p.writeText("before");
          if (fault == SIGABRT) std::abort();
          raise(fault);
        },
        [&](const RecordPipe& p) { got = readAll(p); });
    sigaction(fault, &before, nullptr);
    CHECK(ended == fault);
    CHECK(got == "before");
  }
}
