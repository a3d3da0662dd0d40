#!/usr/bin/env bash
# An object move broken down (docs/BENCHMARKS.md, sections 15 and 16): times of `ours` (our
# counter merge) on the bench's scene set-up and moves, and a perf profile of the moves
# alone, its self time grouped into the issue-12 categories.
#
# Usage (from the repository root, data already in <out>/cache-teapot and
# <out>/cache-bunny, e.g. copied from a `viscut render ... --cache DIR` folder):
#   docs/scripts/move-breakdown.sh [out folder, default /tmp/prof/drv] [runs, default 3]
#
# It builds the driver (the example crates/viscut-bench/examples/move_driver.rs) that loads
# a scene as `viscut bench` does (viscut_bench::load_scene: Blinn-Phong meshes, the bench camera),
# merges once, then does MOVES of the bench's 10 translations (repeated) and EDITS of its
# BRDF / view / lighting edits, printing medians. perf record is enabled only around the
# moves (--control fifo, -D -1). Hardware counters are not available on the machine of
# section 15, so perf samples cpu-clock.
set -euo pipefail
repo=$(pwd)
out=${1:-/tmp/prof/drv}
runs=${2:-3}
drv=$(mktemp -d)
trap 'rm -rf "$drv"' EXIT
# The driver is the workspace's example crates/viscut-bench/examples/move_driver.rs.
cat > "$drv/categorise.awk" <<'AWK'
# Input: perf report --no-children --sort symbol --stdio -g none --percent-limit 0 lines "  12.34%  [.] symbol".
/%/ && ($2 == "[.]" || $2 == "[k]") {
  p = $1; sub("%", "", p); s = $3; for (i = 4; i <= NF; i++) s = s " " $i
  c = "other"
  if ($2 == "[k]") c = "kernel (futex wake/sleep, page faults, timer)"
  else if (s ~ /merge::counter|merge::literal|merge::overlap|traverse_once|Combiner|CutStreamsRef::span|StagedMerge|merge_in_stages/) c = "merge traversal"
  else if (s ~ /select::visit|PlanarOccluder|GroundCuts::fill|occluder::product|occluder::silhouette/) c = "ground exact cuts (cut_above, multiply)"
  else if (s ~ /CutStreamWriter|CutStreams::pack|CutStreams::push|fill_from_sparse/) c = "packing (ground cuts, partial products)"
  else if (s ~ /lookup|field_group|FieldGeometry|GroundField/) c = "field lookups"
  else if (s ~ /ShadeContext|powf|expf|brdf|shade|lanes/) c = "shading (incl. powf)"
  else if (s ~ /malloc|free|realloc|_int_|unlink_chunk|memmove|memcpy|memset|raw_vec|grow_one|from_iter|RawVec|alloc::/) c = "allocation, memcpy"
  else if (s ~ /Fn<A> for &F/) c = "per-vertex closure (merge_vertex inlined: inputs, field lookups)"
  else if (s ~ /rayon|crossbeam|sched_yield|futex/) c = "rayon scheduling"
  else if (s ~ /clock_gettime/) c = "timers (clock_gettime)"
  t[c] += p
}
END { for (c in t) printf "%6.2f%%  %s\n", t[c], c }
AWK
cargo build --release -p viscut-bench --example move_driver --features embree
bin=${CARGO_TARGET_DIR:-target}/release/examples/move_driver
for r in $(seq "$runs"); do
  for s in teapot bunny; do echo "== $s run $r, 2 threads"; "$bin" $s "$out" 20 5; done
done
for s in teapot bunny; do echo "== $s, RAYON_NUM_THREADS=1"; RAYON_NUM_THREADS=1 "$bin" $s "$out" 10 5; done
for s in teapot bunny; do
  rm -f "$drv/ctl" "$drv/ack"; mkfifo "$drv/ctl" "$drv/ack"
  PERF_CTL="$drv/ctl" PERF_ACK="$drv/ack" perf record -F 999 -g -D -1 \
    --control="fifo:$drv/ctl,$drv/ack" -o "$out/perf-$s.data" "$bin" $s "$out" 20 0
  echo "== $s: self time of the moves, top symbols"
  perf report -i "$out/perf-$s.data" --no-children --sort symbol --stdio -g none --percent-limit 0.1 2>/dev/null | grep '%' | grep -v '^#'
  echo "== $s: grouped"
  perf report -i "$out/perf-$s.data" --no-children --sort symbol --stdio -g none --percent-limit 0 2>/dev/null \
    | awk -f "$drv/categorise.awk" | sort -rn
done
