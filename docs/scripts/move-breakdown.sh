#!/usr/bin/env bash
# An object move broken down (docs/BENCHMARKS.md, section 15): times of `ours` (our
# counter merge) on the bench's scene set-up and moves, and a perf profile of the moves
# alone, its self time grouped into the issue-12 categories.
#
# Usage (from the repository root, data already in <out>/cache-teapot and
# <out>/cache-bunny, e.g. copied from a `viscut render ... --cache DIR` folder):
#   docs/scripts/move-breakdown.sh [out folder, default /tmp/prof/drv] [runs, default 3]
#
# It builds a small driver (a standalone cargo project in a temporary folder, depending on
# the workspace crates by path, release profile as the workspace's) that loads a scene as
# `viscut bench` does (viscut_bench::load_scene: Blinn-Phong meshes, the bench camera),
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
mkdir -p "$drv/src"
cat > "$drv/Cargo.toml" <<'CARGO'
[package]
name = "movedrv"
version = "0.1.0"
edition = "2024"

[dependencies]
viscut-bench = { path = "@REPO@/crates/viscut-bench", features = ["embree"] }
viscut-scene = { path = "@REPO@/crates/viscut-scene", features = ["embree"] }
viscut-render = { path = "@REPO@/crates/viscut-render" }
viscut-core = { path = "@REPO@/crates/viscut-core" }
viscut-trace = { path = "@REPO@/crates/viscut-trace", features = ["embree"] }
glam = "0.34"

[profile.release]
debug = "line-tables-only"
codegen-units = 4
lto = "thin"
CARGO
sed -i "s#@REPO@#$repo#g" "$drv/Cargo.toml"
cp "$repo/Cargo.lock" "$drv/"
cat > "$drv/src/main.rs" <<'RUST'
//! Drives `ours` (MergeMethod::Counter) through the bench's 10 translations, repeated,
//! on the bench's scene set-up (Blinn-Phong meshes, the bench camera), and the bench's
//! BRDF / view / lighting edits. Optional PERF_CTL=fifo: perf record is enabled only
//! around the timed moves (perf record --control=fifo:... -D -1).
//! Usage: movedrv teapot|bunny OUT MOVES EDITS
use std::io::Write;
use std::time::Instant;
use viscut_bench::{BenchOptions, BenchScene, camera_of, load_scene};
use viscut_core::brdf::ParamValue;
use viscut_render::engine::MergeMethod;
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_trace::Backend;

fn med(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n == 0 { return f64::NAN; }
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

fn ctl(cmd: &str) {
    if let Ok(p) = std::env::var("PERF_CTL") {
        let mut f = std::fs::OpenOptions::new().write(true).open(&p).expect("ctl fifo");
        f.write_all(cmd.as_bytes()).unwrap();
        if let Ok(a) = std::env::var("PERF_ACK") {
            let mut buf = [0u8; 5];
            use std::io::Read;
            let _ = std::fs::File::open(a).unwrap().read(&mut buf);
        }
    }
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let which = match a[1].as_str() { "teapot" => BenchScene::Teapot, _ => BenchScene::Bunny };
    let out = std::path::PathBuf::from(&a[2]);
    let moves: usize = a[3].parse().unwrap();
    let edits: usize = a[4].parse().unwrap();
    let opts = BenchOptions {
        scenes: vec![which], runs: 1, quick: false, out,
        scenes_dir: "scenes".into(), backend: Backend::best(),
        figures: false, sweep: false, progress: false,
    };
    let scene = load_scene(which, &opts).expect("scene");
    let t = Instant::now();
    let (mut e, _) = build_engine(&scene, &BuildOptions { backend: Backend::best(), progress: false, method: MergeMethod::Counter, force: false }).expect("engine");
    let load = t.elapsed().as_secs_f64();
    let cam = camera_of(&scene, &e);
    let eye = cam.position;
    let full = e.update(eye);
    println!("threads {} load {:.3} s full merge {:.3} s shade {:.3} s vertices {}", rayon_threads(), load, full.merge, full.shade, e.vertex_count());
    let mv = which.moves(&scene);
    let (mut tm, mut mg, mut tr, mut sh) = (vec![], vec![], vec![], vec![]);
    let mut merged = 0;
    ctl("enable\n");
    let cpu0 = cpu_time();
    let w0 = Instant::now();
    for k in 0..moves {
        let t = Instant::now();
        e.move_object(mv.object, mv.path[k % mv.path.len()]);
        let u = e.update(eye);
        tm.push(t.elapsed().as_secs_f64());
        mg.push(u.merge); tr.push(u.traversal); sh.push(u.shade); merged = u.merged;
    }
    let wall = w0.elapsed().as_secs_f64();
    let cpu = cpu_time() - cpu0;
    ctl("disable\n");
    println!("moves {moves}: wall {wall:.3} s, process CPU {cpu:.3} s (user+sys), CPU/wall {:.2}", cpu / wall);
    println!("median move {:.4} merge {:.4} traversal {:.4} shade {:.4} merged/move {merged}", med(tm.clone()), med(mg), med(tr), med(sh));
    println!("move samples {:?}", tm.iter().map(|x| (x * 1e4).round() / 1e4).collect::<Vec<_>>());
    // Edits, as the bench does them (BRDF exponent 70/15, view orbit and back, lighting rotation).
    let obj = mv.object;
    let (mut be, mut ve, mut le) = (vec![], vec![], vec![]);
    let (mut bsh, mut lsh, mut llt) = (vec![], vec![], vec![]);
    for run in 0..edits {
        let mut brdf = e.objects()[obj].brdf.clone();
        brdf.set("exponent", ParamValue::Scalar(if run % 2 == 0 { 70.0 } else { 15.0 })).unwrap();
        let t = Instant::now();
        e.set_brdf(obj, brdf);
        let u = e.update(eye);
        be.push(t.elapsed().as_secs_f64()); bsh.push(u.shaded as f64);
        let other = cam.orbit(0.25 + 0.05 * run as f32, 0.05).position;
        let t = Instant::now();
        e.update(other);
        ve.push(t.elapsed().as_secs_f64());
        e.update(eye);
        let t = Instant::now();
        e.set_rotation(((run + 1) as f32 * 17.0).to_radians()).unwrap();
        let u = e.update(eye);
        le.push(t.elapsed().as_secs_f64()); lsh.push(u.shaded as f64); llt.push(u.light);
    }
    if edits > 0 {
        println!("median BRDF edit {:.4} (shaded {}) view {:.4} lighting {:.4} (of which light tree {:.4}, shaded {})",
            med(be), med(bsh), med(ve), med(le), med(llt), med(lsh));
    }
}

fn rayon_threads() -> String { std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "default".into()) }

fn cpu_time() -> f64 {
    // utime + stime of this process from /proc/self/stat, in seconds.
    let s = std::fs::read_to_string("/proc/self/stat").unwrap();
    let rest = &s[s.rfind(')').unwrap() + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tck = 100.0; // CLK_TCK
    (f[11].parse::<f64>().unwrap() + f[12].parse::<f64>().unwrap()) / tck
}
RUST
cat > "$drv/categorise.awk" <<'AWK'
# Input: perf report --no-children --sort symbol --stdio -g none --percent-limit 0 lines "  12.34%  [.] symbol".
/%/ && ($2 == "[.]" || $2 == "[k]") {
  p = $1; sub("%", "", p); s = $3; for (i = 4; i <= NF; i++) s = s " " $i
  c = "other"
  if ($2 == "[k]") c = "kernel (futex wake/sleep, page faults, timer)"
  else if (s ~ /merge::counter|merge::literal|merge::overlap|traverse_once|Combiner|CutStreamsRef::span|StagedMerge|merge_in_stages/) c = "merge traversal"
  else if (s ~ /select::visit|PlanarOccluder|GroundCuts::fill/) c = "ground exact cuts (cut_above)"
  else if (s ~ /CutStreamWriter|CutStreams::pack/) c = "ground cuts: packing"
  else if (s ~ /lookup|field_group|FieldGeometry|GroundField/) c = "field lookups"
  else if (s ~ /ShadeContext|powf|expf|brdf|shade/) c = "shading (incl. powf)"
  else if (s ~ /malloc|free|realloc|_int_|unlink_chunk|memmove|memcpy|memset|raw_vec|grow_one|from_iter|RawVec|alloc::/) c = "allocation, memcpy"
  else if (s ~ /Fn<A> for &F/) c = "per-vertex closure (merge_vertex inlined: inputs, field lookups)"
  else if (s ~ /rayon|crossbeam|sched_yield|futex/) c = "rayon scheduling"
  else if (s ~ /clock_gettime/) c = "timers (clock_gettime)"
  t[c] += p
}
END { for (c in t) printf "%6.2f%%  %s\n", t[c], c }
AWK
CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/tmp/movedrv-target} cargo build --release --offline --manifest-path "$drv/Cargo.toml"
bin=${CARGO_TARGET_DIR:-/tmp/movedrv-target}/release/movedrv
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
