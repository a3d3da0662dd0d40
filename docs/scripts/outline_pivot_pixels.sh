#!/bin/sh
# Per-pixel ground detail with the two parallax pivots, docs/BENCHMARKS.md §26, against
# §22's and §25's per-pixel references: the bunny scene (the bench's data, 512 sectors)
# and the camel at 2^15 with 512 sectors (§25's camel512.toml and camel-ref.exr).
# Paths are those of the session that measured it; edit them to your folders.
#   cargo build --release --features embree -p viscut
set -eu
v=/work/main/target/release/viscut
export VISCUT_ALLOW="/work/shared/data:/tmp/c15:/tmp/outlines:/tmp/b25"
for p in centre outline; do
  $v render scenes/bunny.toml --cache /tmp/b25/cache-bunny --samples 2 --ground-detail outlines --parallax $p -q -o /tmp/pp26-bunny-$p.exr
  echo "== bunny $p"; $v compare /tmp/pp26-bunny-$p.exr /tmp/outlines/bunny2-ref.exr --blocks 8 --mask /tmp/outlines/bunny2-mask.png
  $v render /tmp/c15/camel512.toml --cache /tmp/c15/cache --samples 2 --ground-detail outlines --parallax $p -q -o /tmp/pp26-camel-$p.exr
  echo "== camel $p"; $v compare /tmp/pp26-camel-$p.exr /tmp/c15/camel-ref.exr --blocks 8 --mask /tmp/c15/camel-mask.png
done
