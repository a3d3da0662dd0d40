#!/bin/sh
# Ground vertices near contact coloured as ground points with the parallax correction
# of their brightest leaves, docs/BENCHMARKS.md §26: contact_report on the repository's
# teapot and bunny scenes and on §19's thin-contact shapes (the TOML files that
# thin_contact.sh writes into WORKDIR, 256 sectors as there), each as the engine shades
# its vertices, with the centre pivot, and with the outline's signed distances.
#   cargo build --release --features embree -p viscut-scene --example contact_report
#   docs/scripts/thin_contact.sh WORKDIR     # once, for the shapes and their data
#   docs/scripts/contact_outline.sh WORKDIR
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
w=$(cd "$1" && pwd)
r="$here/target/release/examples/contact_report"
export VISCUT_ALLOW="${VISCUT_ALLOW:+$VISCUT_ALLOW:}$here/../shared/data:$w"
# TEAPOT and BUNNY may name copies of the scenes whose `cache` holds their data.
for s in "${TEAPOT:-$here/scenes/teapot.toml}" "${BUNNY:-$here/scenes/bunny.toml}" "$w/table-0.03.toml" \
  "$w/camel-0.03.toml" "$w/triceratops-0.03.toml"; do
  for mode in vertices centre outline; do
    echo "== $(basename "$s") $mode"
    "$r" "$s" 0.02 "$mode" | grep -E "rel RMS error, all|^  ground|^ground" || true
  done
done
