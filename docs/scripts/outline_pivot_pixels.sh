#!/bin/sh
# Per-pixel ground detail with the two parallax pivots, docs/BENCHMARKS.md §26, against
# §22's and §25's per-pixel references: the bunny scene (the bench's data, 512 sectors)
# and the camel at 2^15 with 512 sectors (§25's camel512.toml and camel-ref.exr).
# The data and references are those of §25's runs: BUNNY_CACHE (the bench's data,
# default /tmp/b25/cache-bunny), CAMEL (§25's folder with camel512.toml, camel-ref.exr,
# camel-mask.png and its cache, default /tmp/c15) and OUTLINES (§22's folder with
# bunny2-ref.exr and bunny2-mask.png, default /tmp/outlines).
#   cargo build --release --features embree -p viscut
#   docs/scripts/outline_pivot_pixels.sh
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
v="$here/target/release/viscut"
bc=${BUNNY_CACHE:-/tmp/b25/cache-bunny}
c=${CAMEL:-/tmp/c15}
o=${OUTLINES:-/tmp/outlines}
w=${OUT:-$(mktemp -d)}
export VISCUT_ALLOW="$here/../shared/data:$(dirname "$bc"):$c:$o:$w"
for p in centre outline; do
  "$v" render "$here/scenes/bunny.toml" --cache "$bc" --samples 2 --ground-detail outlines \
    --parallax "$p" -q -o "$w/bunny-$p.exr"
  echo "== bunny $p"
  "$v" compare "$w/bunny-$p.exr" "$o/bunny2-ref.exr" --blocks 8 --mask "$o/bunny2-mask.png"
  "$v" render "$c/camel512.toml" --cache "$c/cache" --samples 2 --ground-detail outlines \
    --parallax "$p" -q -o "$w/camel-$p.exr"
  echo "== camel $p"
  "$v" compare "$w/camel-$p.exr" "$c/camel-ref.exr" --blocks 8 --mask "$c/camel-mask.png"
done
