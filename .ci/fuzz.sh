#!/usr/bin/env bash
# Fuzzes the readers of user input (tests/fuzz/): builds the libFuzzer harnesses with clang++-14
# under AddressSanitizer and UndefinedBehaviorSanitizer in build-fuzz/, seeds each from the bundled
# scenes, the shared volumes' names and small files made here, and runs each for SECONDS (default
# 60) or, with RUNS, for that many executions. A finding is written to build-fuzz/findings/ and
# makes the script fail. Installs clang-14 and its runtime, and the NRRD, NIfTI and DICOM tools that
# make those harnesses' seeds, if missing.
#
# Usage: bash .ci/fuzz.sh [SECONDS] [RUNS] [HARNESS ...]   (default: all eight)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
runs=${2:-}
harnesses=("${@:3}")
((${#harnesses[@]})) || harnesses=(raw_name raw_reader vdb nrrd nifti dicom scene script)
missing=()
for p in clang-14 libclang-rt-14-dev teem-apps nifti-bin libgdcm-tools; do dpkg -s "$p" > /dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  ${SUDO:-$( ((EUID)) && echo sudo)} apt-get install -y --no-install-recommends "${missing[@]}"
fi
CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DTOPOVOL_FUZZ=ON -DTOPOVOL_FUZZ_SANITIZERS=address,undefined \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build-fuzz -j2

seeds=build-fuzz/seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{raw_name,raw_reader,vdb,nrrd,nifti,dicom,scene,script} build-fuzz/findings
for f in ../shared/data/*.raw; do basename "$f" > "$seeds/raw_name/$(basename "$f")"; done
printf '\x02\x02\x02\x00abcdefgh' > "$seeds/raw_reader/bytes"
printf '\x01\x02\x00\x06\x00\x00\x80\x3f\x00\x00\x00\x40' > "$seeds/raw_reader/floats"
cp scenes/*.json "$seeds/scene/"
cp tests/bench/viewer_orbit.txt "$seeds/script/"
/usr/bin/python3 - "$seeds/vdb" <<'PY'
import sys, numpy as np, pyopenvdb as vdb
values = np.arange(5 * 4 * 3, dtype=np.float32).reshape(5, 4, 3)
one = vdb.FloatGrid(); one.copyFromArray(values); one.name = "density"
two = vdb.FloatGrid(); two.copyFromArray(values * 2); two.name = "value"
vdb.write(sys.argv[1] + "/two.vdb", grids=[one, two])
vdb.write(sys.argv[1] + "/one.vdb", grids=[one])
PY
cp tests/fuzz/regressions/*.vdb "$seeds/vdb/"
cp tests/fuzz/regressions/*.nrrd "$seeds/nrrd/"
cp tests/fuzz/regressions/*.dcm "$seeds/dicom/"
# NRRD seeds by teem's unu (raw, gzip and ascii encodings, a 2-byte type), NIfTI by nifti_tool
# (single file, gzip, float), DICOM by gdcmimg (8-bit, 12 of 16 bits stored, three frames).
head -c 60 ../shared/data/nucleon_41x41x41_uint8.raw > "$seeds/values.raw"
for enc in raw gzip ascii; do
  teem-unu make -i "$seeds/values.raw" -t uchar -s 5 4 3 -sp 1 2 0.5 2> /dev/null | teem-unu save -f nrrd -e $enc -o "$seeds/nrrd/$enc.nrrd"
done
teem-unu make -i "$seeds/values.raw" -t uchar -s 5 4 3 2> /dev/null | teem-unu convert -t short | teem-unu save -f nrrd -en big -o "$seeds/nrrd/big.nrrd"
nifti_tool -make_im -prefix "$seeds/nifti/one.nii" -new_dim 3 5 4 3 0 0 0 0 -new_datatype 2 > /dev/null
nifti_tool -make_im -prefix "$seeds/nifti/one.nii.gz" -new_dim 3 5 4 3 0 0 0 0 -new_datatype 16 > /dev/null
gdcmimg -i "$seeds/values.raw" -o "$seeds/dicom/one.dcm" --size 5,4,3 --depth 8
head -c 40 ../shared/data/nucleon_41x41x41_uint8.raw > "$seeds/values.raw"
gdcmimg -i "$seeds/values.raw" -o "$seeds/dicom/ct.dcm" --size 5,4 --depth 16 --pf 16,12,11 -C 1.2.840.10008.5.1.4.1.1.2
rm "$seeds/values.raw"

# OpenVDB leaks the nodes it had read when a grid's data turns out corrupt (not ours to fix): leaks
# are not findings, per input or at exit. Every other sanitizer report, a crash, a 20 s input or
# 2 GB is.
# The harnesses write each input to a file (the readers take paths): on a tmpfs, not the disk.
[[ -d /dev/shm && -w /dev/shm ]] && export TMPDIR=/dev/shm
limit=(-max_total_time="$seconds")
[[ -n "$runs" ]] && limit=(-runs="$runs")
status=0
for h in "${harnesses[@]}"; do
  bin=build-fuzz/tests/fuzz/fuzz_$h
  mkdir -p "build-fuzz/corpus/$h"
  echo "fuzz_$h: ${runs:-$seconds s}"
  # OpenVDB's leaks on corrupt grids add up in one process to the 2 GB limit within a minute or
  # two: the VDB harness runs its inputs in child processes (-fork=1), each starting afresh.
  extra=()
  [[ $h == vdb ]] && extra=(-fork=1)
  if ! ASAN_OPTIONS=detect_leaks=0 "$bin" "${limit[@]}" "${extra[@]}" -detect_leaks=0 -rss_limit_mb=2048 -timeout=20 \
      -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$h-" "build-fuzz/corpus/$h" "$seeds/$h" \
      > "build-fuzz/fuzz_$h.log" 2>&1; then
    echo "fuzz_$h: a finding (build-fuzz/fuzz_$h.log, build-fuzz/findings/)"
    # AddressSanitizer's reports say ERROR; UndefinedBehaviorSanitizer's say "runtime error".
    grep -a -m1 -E "ERROR:|runtime error:" "build-fuzz/fuzz_$h.log" | sed "s/^/  /" || true
    status=1
  fi
  { grep -aE "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz_$h.log" ||
    grep -aE "oom/timeout/crash" "build-fuzz/fuzz_$h.log" | tail -1; } | sed "s/^/  /" || true
done
exit $status
