#!/usr/bin/env bash
# Runs every fuzz target (or those named) for RUNS executions each (default 10^6) under
# libFuzzer's memory limits, from the committed seeds, the regression inputs and small
# or truncated copies of ../shared/data (made here, never committed), and prints each
# target's executions, time, coverage and corpus. Needs the nightly toolchain and
# cargo-fuzz (`cargo install cargo-fuzz`).
#
#   fuzz/run.sh [TARGET…]        RUNS=1000000 by default
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cd "$here"
runs=${RUNS:-1000000}
data=${VISCUT_DATA:-$here/../../shared/data}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj ply gltf hdr exr scene vcut vcol)

# Seeds from the shared data: small files whole, large ones truncated (a truncated file
# still drives the header and the first blocks, and keeps executions fast).
shared_seed() { # target file bytes
  local t=$1 f=$2 n=$3
  [ -f "$f" ] || return 0
  head -c "$n" "$f" > "corpus/$t/shared-$(basename "$f")"
}
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t" "artifacts/$t" logs
  cp -n seeds/"$t"/* regressions/"$t"/* "corpus/$t/" 2>/dev/null || true
done
# The glTF test scenes written by real exporters (tests/data/gltf).
[ -d corpus/gltf ] && cp -n ../tests/data/gltf/*.glb corpus/gltf/ 2>/dev/null || true
[ -d corpus/ply ] && shared_seed ply "$data/models/bunny_npm_1839v.ply" 16384
[ -d corpus/obj ] && shared_seed obj "$data/models/teapot_npm_792v.obj" 16384
[ -d corpus/hdr ] && shared_seed hdr "$data/envmaps/studio.hdr" 16384
[ -d corpus/exr ] && shared_seed exr "$data/envmaps/sunset-dwab.exr" 16384
[ -d corpus/exr ] && shared_seed exr "$data/envmaps/sunrise-piz.exr" 16384

cargo +nightly fuzz build -O >/dev/null
for t in "${targets[@]}"; do
  start=$(date +%s)
  status=0
  cargo +nightly fuzz run -O "$t" "corpus/$t" -- \
    -runs="$runs" -rss_limit_mb=1024 -malloc_limit_mb=1024 -max_len=65536 \
    -timeout=10 -print_final_stats=1 -artifact_prefix="artifacts/$t/" \
    > "logs/$t.log" 2>&1 || status=$?
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "logs/$t.log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "logs/$t.log" | tail -1 | grep -o '[0-9]*' || echo "?")
  ft=$(grep -o 'ft: [0-9]*' "logs/$t.log" | tail -1 | grep -o '[0-9]*' || echo "?")
  corpus=$(ls "corpus/$t" | wc -l)
  crashes=$(ls "artifacts/$t" | wc -l)
  echo "$t: exit $status, $execs executions in ${secs} s, cov $cov, ft $ft, corpus $corpus, artifacts $crashes"
done
