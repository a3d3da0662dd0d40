#!/bin/sh
# The ground next to thin contacts, docs/BENCHMARKS.md §19: a table on legs 0.02 wide
# (thin_shapes.py), CGAL's camel and triceratops (fetch_thin_models.sh), each fitted to
# 1.0 on a ground of 257² vertices over 2.0 under sunrise.hdr, N = 2^12, with the
# ground field's refinement near contact (the default) and without (ground_contact = 0).
# Per run, contact_report prints the precomputation (bytes, seconds, points) and the
# error against the brute-force reference of the ground vertices within 0.02 (2% of
# the object's size), in distance bands.
#   cargo build --release --features embree -p viscut-scene --example contact_report
#   docs/scripts/thin_contact.sh WORKDIR [MAP]
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
w=$(mkdir -p "$1" && cd "$1" && pwd)
map=${2:-$here/../shared/data/envmaps/sunrise.hdr}
python3 "$here/docs/scripts/thin_shapes.py" "$w"
"$here/docs/scripts/fetch_thin_models.sh" "$w" >/dev/null
for m in table camel triceratops; do
  for c in 0.03 0.0; do
    cat > "$w/$m-$c.toml" <<TOML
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
log2_n = 12
ground_contact = $c
# The sectors of §19's time (512 by default since §25).
ground_sectors = 256
cache = "cache"
TOML
    echo "== $m, ground_contact = $c"
    VISCUT_ALLOW="$(dirname "$map")" "$here/target/release/examples/contact_report" "$w/$m-$c.toml" 0.02 |
      grep -E "precomputed|rel RMS error, all|^ground|distance"
  done
done
