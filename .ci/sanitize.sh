#!/usr/bin/env bash
# The whole test suite once more under AddressSanitizer and UndefinedBehaviorSanitizer: builds every
# library, tool and test with GCC's sanitizers in build-asan/ and runs ctest there. Any sanitizer
# report fails its test. Called by test.sh after the release suite; needs what setup.sh --tests has.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOPOVOL_SANITIZERS=address,undefined \
  -DBUILD_TESTING=ON
cmake --build build-asan
# A corrupt VDB makes OpenVDB ask for exabytes: `new` then throws, as in a release build, instead of
# AddressSanitizer aborting. The suppressions name leaks that are not ours (tests/tools/lsan.supp).
export ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1:strict_string_checks=1
export LSAN_OPTIONS=suppressions=$PWD/tests/tools/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/tools/ubsan.supp
export TOPOVOL_SANITIZED=1  # tests that limit the address space skip that limit
ctest --test-dir build-asan --output-on-failure -j2 "$@"
