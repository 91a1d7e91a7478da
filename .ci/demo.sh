#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs TopoVol's main job on a
# generated default volume (the Tooth problem in miniature): its contour tree and segments, then
# the default scene rendered with a transfer function per segment. Outputs go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
mkdir -p out
build/src/topovol generate phantom --size 96 --noise 0.04 -o out/phantom_96x96x96_uint8.raw
build/src/topovol analyze out/phantom_96x96x96_uint8.raw --tree contour --persistence 0.1 --relative \
  --pairs out/phantom.pairs.csv --tree-json out/phantom.tree.json --segments out/phantom.segments.raw
build/src/topovol render scenes/default.json -o out/default.png
echo "outputs in out/: phantom.pairs.csv, phantom.tree.json, phantom.segments.raw (uint32 per voxel), default.png"
