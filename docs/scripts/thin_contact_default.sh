#!/bin/sh
# The ground next to thin contacts at the default settings, docs/BENCHMARKS.md §28: the
# shapes of thin_contact.sh (a table on legs 0.02 wide, CGAL's camel and triceratops),
# each fitted to 1.0 on a ground of 257² vertices over 2.0 under sunrise.hdr, with the
# precomputation's defaults (N = 2^15, 512 sectors, the refinement near contact).
# Per shape, contact_report three times: `contact-blend` (ground vertices in refined
# cells blend their corners, as before BENCHMARKS §29), `vertices` (the engine's vertex
# colours with its defaults), `outline` (every ground vertex coloured with the
# outline's signed distances, a choice); each prints the error against the brute-force reference of the
# ground vertices within 0.02 (2% of the object's size), in distance bands, and writes
# them to WORKDIR/SHAPE-MODE.csv.
#   cargo build --release --features embree -p viscut-scene --example contact_report
#   docs/scripts/thin_contact_default.sh WORKDIR [MAP]
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
w=$(mkdir -p "$1" && cd "$1" && pwd)
map=${2:-$here/../shared/data/envmaps/sunrise.hdr}
python3 "$here/docs/scripts/thin_shapes.py" "$w"
"$here/docs/scripts/fetch_thin_models.sh" "$w" >/dev/null
for m in table camel triceratops; do
  cat > "$w/$m-15.toml" <<TOML
[camera]
position = [1.4, 0.9, 1.6]
target = [0.0, 0.3, 0.0]

[environment]
map = "$map"

[[object]]
name = "$m"
mesh = "$m.obj"
fit = 1.0
# Off the ground's grid, so that no ground vertex lies exactly on a flat face.
translation = [0.00317, 0.0, 0.00213]
material = { model = "lambert", albedo = [0.7, 0.7, 0.7] }

[[object]]
name = "ground"
primitive = "ground"
size = 2.0
resolution = 257
material = { model = "lambert", albedo = [0.6, 0.6, 0.6] }

[precompute]
cache = "cache15"
TOML
  for mode in contact-blend vertices outline; do
    echo "== $m, $mode"
    VISCUT_ALLOW="$(dirname "$map")" "$here/target/release/examples/contact_report" "$w/$m-15.toml" 0.02 \
      "$mode" "dump=$w/$m-$mode.csv" | grep -E "precomputed|rel RMS error, all|^  ground|^ground|distance"
  done
done
# The same shapes in `viscut bench`'s output (its near-contact table; needs the CLI:
# cargo build --release --features embree -p viscut).
VISCUT_ALLOW="$(dirname "$map")" "$here/target/release/viscut" bench --scene none \
  --contact-scene "$w/table-15.toml" --contact-scene "$w/camel-15.toml" \
  --contact-scene "$w/triceratops-15.toml" -o "$w/bench" -q | sed -n '/further scenes/,/^$/p' 
