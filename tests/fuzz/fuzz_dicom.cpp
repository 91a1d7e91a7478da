// Fuzzes DICOM input: the bytes as a .dcm file, read by GDCM as `analyze` reads it.
#include <pthread.h>
#include <sanitizer/common_interface_defs.h>
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_volume.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  topovol::fuzz::limitMemory();
  // GDCM runs in a child process capped in memory, where AddressSanitizer ends a failed
  // allocation fatally (hundreds of times a minute) and the reader reports the child's end as a
  // failed read: libFuzzer's death callback, which would write each as a crash, is cleared in
  // each child. So a report inside the child (GDCM and the few lines that send its records) is
  // not a finding; the parent, which checks every record, is fuzzed as before.
  pthread_atfork(nullptr, nullptr, [] { __sanitizer_set_death_callback(nullptr); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topovol::fuzz::loadAsAnalyze(topovol::fuzz::asFile("f.dcm", data, size));
  return 0;
}
