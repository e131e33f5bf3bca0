#!/usr/bin/env bash
# On a machine with a GPU, in one command (a few minutes on an H100; under 8 minutes is the
# budget): the speed bench of every shipped scene, a dam break of about one million fluid
# particles, and the cost per fluid-particle-step from about 10 thousand to 1 million.
#
#   scripts/gpu-bench.sh [RENDER] [OUT]
#
# RENDER is the release binary (default target/release/render: `cargo build --release`),
# OUT the folder for the CSVs, charts and Markdown tables (default out/gpu-bench). Paste
# the tables into docs/PERFORMANCE.md with the device's name that the CSVs record.
set -euo pipefail
render=${1:-target/release/render}
out=${2:-out/gpu-bench}
mkdir -p "$out"
[ -x "$render" ] || { echo "no binary at $render: run cargo build --release first" >&2; exit 1; }
started=$(date +%s)
echo "== every shipped scene (and the ~30k dam break), 3 frames x 3 runs" >&2
"$render" bench speed --frames 3 --repeats 3 --out "$out/speed" | tee "$out/speed.md"
echo "== the fed cross wheel once its buckets are full (100 frames of warm-up)" >&2
"$render" bench speed --case cross --frames 10 --repeats 3 --warm-up 100 --out "$out/cross" | tee "$out/cross.md"
# 8000 fluid particles at l0 = 7.3 mm, as l0^-3: about 1.0e6 at 1.46 mm.
echo "== about 1M fluid particles, and the cost per step from 10k to 1M" >&2
"$render" bench scaling --spacing 0.0068,0.0031,0.00218,0.00146 --frames 2 --repeats 3 \
    --out "$out/scaling" | tee "$out/scaling.md"
echo "== done in $(( $(date +%s) - started )) s; results in $out" >&2
