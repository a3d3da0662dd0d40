#!/bin/sh
# Shadow outlines per pixel, docs/BENCHMARKS.md §22: the per-pixel reference of the
# bunny scene (the repository's, at its 2 × 2 supersamples and also at 1) and of the
# camel of §19 (fetch_thin_models.sh, N = 2^12, and 2^15 for §25; ground 257² over 2),
# our image without and with the ground detail (with and without parallax), and the
# block errors of each against the reference on the ground.
#   cargo build --release --features embree -p viscut
#   docs/scripts/outlines.sh WORKDIR
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
w=$(mkdir -p "$1" && cd "$1" && pwd)
v="$here/target/release/viscut"
data="$here/../shared/data"
export VISCUT_ALLOW="$data:$w"
run() { # NAME SCENE SAMPLES [render options]
  name=$1 scene=$2 s=$3
  shift 3
  "$v" render "$scene" --cache "$w/cache" --samples "$s" "$@" -q -o "$w/$name.exr"
}
refs() { # SCENE NAME SAMPLES [options]
  scene=$1 name=$2 s=$3
  shift 3
  "$v" reference "$scene" --cache "$w/cache" --samples "$s" --per-pixel \
    -o "$w/$name-ref.exr" --mask "$w/$name-mask.png" "$@"
}
# §22 was measured with the ground fields' 256 sectors of the time (512 by default since
# §25): its part pins them.
pin="--ground-sectors 256"
compare() { # NAME REF
  echo "== $1"
  "$v" compare "$w/$1.exr" "$w/$2-ref.exr" --blocks 8 --mask "$w/$2-mask.png"
}
for s in 2 1; do
  # shellcheck disable=SC2086
  refs "$here/scenes/bunny.toml" "bunny$s" "$s" $pin
  for d in off outlines-flat outlines all; do
    case $d in
      outlines-flat) opt="--ground-detail outlines --no-parallax" ;;
      *) opt="--ground-detail $d" ;;
    esac
    # shellcheck disable=SC2086
    run "bunny$s-$d" "$here/scenes/bunny.toml" "$s" $opt $pin
    compare "bunny$s-$d" "bunny$s"
  done
  # shellcheck disable=SC2086
  "$v" reference "$here/scenes/bunny.toml" --cache "$w/cache" --samples "$s" -q \
    -o "$w/bunny$s-vertex-ref.exr" $pin
  compare "bunny$s-vertex-ref" "bunny$s"
done
"$here/docs/scripts/fetch_thin_models.sh" "$w" >/dev/null
cat > "$w/camel.toml" <<TOML
[camera]
position = [1.4, 0.9, 1.6]
target = [0.0, 0.3, 0.0]
fov = 40

[image]
width = 480
height = 270

[environment]
map = "$data/envmaps/sunrise.hdr"

[[object]]
name = "camel"
mesh = "camel.obj"
fit = 1.0
material = { model = "lambert", albedo = [0.7, 0.7, 0.7] }

[[object]]
name = "ground"
primitive = "ground"
size = 2.0
resolution = 257
material = { model = "lambert", albedo = [0.6, 0.6, 0.6] }

[precompute]
log2_n = 12
TOML
# shellcheck disable=SC2086
refs "$w/camel.toml" camel 2 $pin
for d in off outlines; do
  # shellcheck disable=SC2086
  run "camel-$d" "$w/camel.toml" 2 --ground-detail "$d" $pin
  compare "camel-$d" camel
done
# §25: the same camel over the bunny's 2^15 directions (ground field sectors as by
# default, 512 since §25; and 256, as before it).
sed 's/^log2_n = 12$/log2_n = 15/' "$w/camel.toml" > "$w/camel15.toml"
grep -q '^log2_n = 15$' "$w/camel15.toml"
sed 's/^log2_n = 12$/log2_n = 15/' "$w/camel.toml" > "$w/camel15-256.toml"
echo 'ground_sectors = 256' >> "$w/camel15-256.toml"
refs "$w/camel15.toml" camel15 2
for c in camel15 camel15-256; do
  for d in off outlines; do
    run "$c-$d" "$w/$c.toml" 2 --ground-detail "$d"
    compare "$c-$d" camel15
  done
done
# §25: the bunny scene with the default sectors (512), against §22's reference.
for d in off outlines; do
  run "bunny2-512-$d" "$here/scenes/bunny.toml" 2 --ground-detail "$d"
  compare "bunny2-512-$d" bunny2
done
