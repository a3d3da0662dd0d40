#!/usr/bin/env bash
# The bunny scene's error against the brute-force reference for Lambert and
# Blinn-Phong α = 15 and 70 (issue 4), with the images beside the reference's.
# Usage: docs/scripts/bunny-errors.sh [viscut binary] [output folder]
set -euo pipefail
viscut=${1:-target/release/viscut}
out=${2:-docs/images}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
scene=scenes/bunny.toml
for case in lambert bp15 bp70; do
  case $case in
    lambert) set=() ;;
    bp15) set=(--set bunny.model=blinn-phong --set bunny.exponent=15) ;;
    bp70) set=(--set bunny.model=blinn-phong --set bunny.exponent=70) ;;
  esac
  "$viscut" render "$scene" "${set[@]}" -q --json -o "$out/bunny-$case.png" --vertex-colors "$tmp/$case.vcol" > "$tmp/$case.render.json"
  "$viscut" reference "$scene" "${set[@]}" -q -o "$out/bunny-$case-reference.png" --vertex-colors "$tmp/$case-ref.vcol" > /dev/null
  echo "== $case"
  cat "$tmp/$case.render.json"
  "$viscut" compare "$tmp/$case.vcol" "$tmp/$case-ref.vcol" --json --scene "$scene" --heatmap "$out/bunny-$case-error.png"
done
