//! Times vertex shading (equation (3) over a merged cut) per BRDF model and cosine mode,
//! in ns per cut node and µs per vertex, on one thread: the node-at-a-time formula
//! (`shade_scalar`) against the kernel on each path, with and without node records.
//! Columns: median (minimum) over interleaved repeats.
//!
//! `cargo run --release -p viscut-core --example shade_kernel -- [repeats] [log2 N]`
//! (`SHADE_MODEL=blinn-phong` times one model only)
//!
//! The case is shaped like a bunny-scene vertex: N = 2^15 directions (repulsion with few
//! iterations, enough for timing), a light tree of a sky gradient with a bright sun a
//! few leaves wide, and 64 merged cuts of an SVC-like cut times two groups of 8 VCF-like
//! cuts (about 1,500 nodes each, spread over the sphere).
use std::time::Instant;

use glam::Vec3;
use viscut_core::brdf::{BlinnPhong, Brdf, Ggx, Lambert, Phong, Ward};
use viscut_core::cut::{Cut, CutCoding, CutStreams, ValueCoding};
use viscut_core::light::{EnvMap, EnvProjector, LightTree, NodeRecords};
use viscut_core::merge::{MergeOp, MergedCut, counter_merge};
use viscut_core::select::{ErrorMeasure, SelectParams};
use viscut_core::shade::{KernelPath, ShadeContext};
use viscut_core::sphere::{RepulsionParams, generate_directions};
use viscut_core::tree::{DirectionTree, LeafOrdering};
use viscut_testkit::synth::Synth;

const CUTS: usize = 64;

/// A sky gradient plus a sun of about 0.5° radius, integrated per leaf (solid angle
/// 4π/N each).
fn light_tree(tree: &DirectionTree) -> LightTree {
    let sun = Vec3::new(0.4, 0.7, -0.3).normalize();
    let omega = 4.0 * std::f64::consts::PI / tree.leaf_count() as f64;
    let leaves: Vec<[f64; 3]> = tree
        .leaf_dirs()
        .iter()
        .map(|d| {
            let up = d.y.max(0.0) as f64;
            let mut l = [0.3 + 0.5 * up, 0.4 + 0.6 * up, 0.6 + 0.9 * up];
            if d.y < 0.0 {
                l = [0.15, 0.12, 0.1];
            }
            if d.dot(sun) > (1.5f32).to_radians().cos() {
                l = [40_000.0, 38_000.0, 33_000.0];
            }
            l.map(|c| c * omega)
        })
        .collect();
    LightTree::from_leaves(tree.height(), &leaves, tree.leaf_dirs())
}

/// Merged cuts with their normals, for cuts holding V·cos (`cosine == false`) or V.
fn cuts(tree: &DirectionTree, cosine: bool) -> Vec<(MergedCut, Vec3)> {
    let big_h = tree.height();
    let mut s = Synth::new(tree, 7);
    let params = SelectParams {
        max_error: 0.02,
        max_solid_angle: 4.0 * std::f32::consts::PI * 32.0 / tree.leaf_count() as f32,
        measure: ErrorMeasure::MeanAbsolute,
    };
    let w = [0.05f32, 0.1, 0.15, 0.2, 0.1, 0.15, 0.15, 0.1];
    let mut op = MergeOp::new();
    op.push_group(&[1.0]);
    op.push_group(&w);
    op.push_group(&w);
    op.set_zero_skip(true);
    (0..CUTS)
        .map(|_| {
            let svc = if cosine {
                s.svc_visibility(&params)
            } else {
                s.svc(&params)
            };
            let mut all: Vec<Cut> = vec![svc];
            all.extend(s.vcf_group());
            all.extend(s.vcf_group());
            let packed = CutStreams::pack(big_h, CutCoding::Height, ValueCoding::F32, &all);
            let refs: Vec<_> = (0..all.len()).map(|k| packed.height_cut(k)).collect();
            let mut m = MergedCut::default();
            counter_merge(big_h, &refs, &op, &mut m);
            // The normal: the direction of the largest unoccluded value's node.
            let n = normal_of(tree, &m);
            (m, n)
        })
        .collect()
}

fn normal_of(tree: &DirectionTree, m: &MergedCut) -> Vec3 {
    let mut s = Vec3::ZERO;
    for (&i, &v) in m.indices.iter().zip(&m.values) {
        s += v * tree.node_dirs()[i as usize];
    }
    s.normalize_or(Vec3::Y)
}

fn models() -> Vec<Brdf> {
    vec![
        Brdf::Lambert(Lambert::default()),
        Brdf::BlinnPhong(BlinnPhong {
            exponent: 70.0,
            ..Default::default()
        }),
        Brdf::Phong(Phong::default()),
        Brdf::Ward(Ward::default()),
        Brdf::Ggx(Ggx::default()),
    ]
}

/// A way to shade: the node-at-a-time formula or the kernel on a path.
struct Method<'a> {
    name: &'static str,
    ctx: ShadeContext<'a>,
    scalar: bool,
}

impl Method<'_> {
    fn shade(&self, m: &MergedCut, brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
        if self.scalar {
            self.ctx.shade_scalar(m, brdf, n, wo)
        } else {
            self.ctx.shade(m, brdf, n, wo)
        }
    }
}

/// One pass over every cut (8 times), in ns per node.
fn pass(cuts: &[(MergedCut, Vec3)], method: &Method<'_>, brdf: &Brdf, wo: Vec3) -> f64 {
    let nodes: usize = cuts.iter().map(|(m, _)| m.len()).sum();
    let mut sink = Vec3::ZERO;
    let start = Instant::now();
    for _ in 0..8 {
        for (m, n) in cuts {
            sink += method.shade(m, brdf, *n, wo);
        }
    }
    std::hint::black_box(sink);
    start.elapsed().as_secs_f64() * 1e9 / (8 * nodes) as f64
}

/// Median and minimum over `repeats` interleaved passes of each method, so that load
/// from other processes falls on all methods alike.
fn time_all(
    repeats: usize,
    cuts: &[(MergedCut, Vec3)],
    methods: &[Method<'_>],
    brdf: &Brdf,
) -> Vec<(f64, f64)> {
    let wo = Vec3::new(0.2, 0.9, 0.4).normalize();
    let mut t: Vec<Vec<f64>> = vec![Vec::new(); methods.len()];
    for _ in 0..repeats {
        for (k, m) in methods.iter().enumerate() {
            t[k].push(pass(cuts, m, brdf, wo));
        }
    }
    t.into_iter()
        .map(|mut v| {
            v.sort_by(f64::total_cmp);
            (v[v.len() / 2], v[0])
        })
        .collect()
}

/// Times every model on `cuts` and prints one line each.
fn report(repeats: usize, light: &LightTree, cuts: &[(MergedCut, Vec3)], cosine: bool) {
    let nodes: usize = cuts.iter().map(|(m, _)| m.len()).sum();
    let mean = nodes as f64 / cuts.len() as f64;
    println!("cosine {cosine}: {} cuts, mean {mean:.0} nodes", cuts.len());
    let records = NodeRecords::new(light, light.dirs());
    let ctx = ShadeContext::new(light, light.dirs(), cosine);
    let method = |name, ctx, scalar| Method { name, ctx, scalar };
    let methods: Vec<Method<'_>> = [
        method("scalar", ctx, true),
        method("portable", ctx.with_kernel(KernelPath::Portable), false),
        method(
            "portable+rec",
            ctx.with_records(&records).with_kernel(KernelPath::Portable),
            false,
        ),
        method("avx2", ctx.with_kernel(KernelPath::Avx2), false),
        method(
            "avx2+rec",
            ctx.with_records(&records).with_kernel(KernelPath::Avx2),
            false,
        ),
    ]
    .into_iter()
    .filter(|m| m.ctx.kernel.available())
    .collect();
    let only = std::env::var("SHADE_MODEL").ok();
    for brdf in models() {
        if only.as_deref().is_some_and(|m| m != brdf.name()) {
            continue;
        }
        let t = time_all(repeats, cuts, &methods, &brdf);
        let mut line = format!("  {:<12}", brdf.name());
        for (m, (med, min)) in methods.iter().zip(&t) {
            line += &format!(" {} {med:5.2} ({min:5.2})", m.name);
        }
        let best = t[1..].iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
        line += &format!(
            " ns/node; vertex {:6.2} -> {:6.2} µs ({:.1}x)",
            t[0].0 * mean / 1e3,
            best * mean / 1e3,
            t[0].0 / best
        );
        println!("{line}");
    }
}

/// Times a lighting edit's light tree: projecting a 1024 × 512 map and building the
/// tree from its leaves (medians).
fn time_light_tree(repeats: usize, tree: &DirectionTree) {
    let (w, h) = (1024, 512);
    let texels: Vec<[f32; 3]> = (0..w * h)
        .map(|i| {
            let (r, c) = (i / w, i % w);
            let v = 1.0 + ((r * 7 + c * 3) % 11) as f32 * 0.1;
            if r < 40 && (300..310).contains(&c) {
                [5e4; 3]
            } else {
                [v, v * 0.9, v * 0.8]
            }
        })
        .collect();
    let map = EnvMap::new(w, h, texels).expect("a map").0;
    let proj =
        EnvProjector::new(tree, w, h, EnvProjector::DEFAULT_SUBSAMPLES).expect("a projector");
    let median = |f: &dyn Fn()| {
        let mut t: Vec<f64> = (0..repeats)
            .map(|_| {
                let s = Instant::now();
                f();
                s.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    };
    let project = median(&|| {
        std::hint::black_box(proj.project(&map, 0.3).expect("same size"));
    });
    let leaves = proj
        .project(&map, 0.3)
        .expect("same size")
        .leaves()
        .to_vec();
    let leaves: Vec<[f64; 3]> = leaves.iter().map(|l| l.map(f64::from)).collect();
    let build = median(&|| {
        std::hint::black_box(LightTree::from_leaves(
            tree.height(),
            &leaves,
            tree.leaf_dirs(),
        ));
    });
    println!("light tree: project {project:.2} ms (of which from_leaves {build:.2} ms)");
}

fn main() {
    let mut args = std::env::args().skip(1);
    let repeats: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(9);
    let log2_n: u32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(15);
    let mut p = RepulsionParams::with_log2_n(log2_n);
    p.iterations = p.iterations.min(8);
    let d = generate_directions(&p).expect("valid parameters");
    let tree = DirectionTree::build(&d, LeafOrdering::MedianSplit).expect("a tree");
    let light = light_tree(&tree);
    time_light_tree(repeats, &tree);
    for cosine in [false, true] {
        report(repeats, &light, &cuts(&tree, cosine), cosine);
    }
}
