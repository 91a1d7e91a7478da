#!/usr/bin/env bash
# The README's second command: installs what is missing (with the checking tools), builds, and runs
# the whole test suite; then the suite once more under AddressSanitizer and UndefinedBehaviorSanitizer
# (sanitize.sh) and each fuzzing harness for 60 seconds (fuzz.sh). Needs ../shared beside the
# checkout (or -DTOPOVOL_SHARED_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh --tests
ctest --test-dir build --output-on-failure -j2
bash .ci/sanitize.sh
bash .ci/fuzz.sh 60
