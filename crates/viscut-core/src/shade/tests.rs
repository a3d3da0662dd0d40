//! The kernel against the node-at-a-time formula, for every model, both cosine modes,
//! both node sources and both compiled paths; and the leaf discretisation.

use glam::Vec3;
use rand::{RngExt, SeedableRng};

use super::*;
use crate::brdf::{BlinnPhong, Ggx, Lambert, MetallicRoughness, Phong, Ward};
use crate::cut::{Cut, CutCoding, CutStreams, ValueCoding};
use crate::merge::{MergeOp, MergedCut, counter_merge};
use crate::select::{CutSelector, ErrorMeasure, SelectParams};
use crate::sphere::{RepulsionParams, generate_directions};
use crate::tree::{DirectionTree, LeafOrdering};

type Rng = rand_pcg::Pcg64;

use viscut_testkit::synth::random_unit;

/// A tree of 2^10 directions and a light tree of a sky with a sun a few leaves wide.
fn scene() -> (DirectionTree, LightTree) {
    let d = generate_directions(&RepulsionParams::with_log2_n(10)).unwrap();
    let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
    let sun = Vec3::new(0.3, 0.8, -0.5).normalize();
    let leaves: Vec<[f64; 3]> = t
        .leaf_dirs()
        .iter()
        .map(|d| {
            let up = d.y.max(0.0) as f64;
            if d.dot(sun) > 0.995 {
                [3e3, 2.8e3, 2.5e3]
            } else {
                [0.2 + up, 0.3 + up, 0.5 + 1.5 * up]
            }
        })
        .collect();
    let lt = LightTree::from_leaves(10, &leaves, t.leaf_dirs());
    (t, lt)
}

fn models() -> Vec<Brdf> {
    let bp = |exponent| {
        Brdf::BlinnPhong(BlinnPhong {
            exponent,
            ..Default::default()
        })
    };
    let phong = |exponent| {
        Brdf::Phong(Phong {
            exponent,
            ..Default::default()
        })
    };
    let ward = |roughness| {
        Brdf::Ward(Ward {
            roughness,
            ..Default::default()
        })
    };
    let ggx = |roughness| {
        Brdf::Ggx(Ggx {
            roughness,
            f0: [0.9, 0.6, 0.04],
            ..Default::default()
        })
    };
    vec![
        Brdf::Lambert(Lambert::default()),
        bp(1.0),
        bp(15.0),
        bp(70.0),
        bp(1000.0),
        phong(1.0),
        phong(30.0),
        phong(1000.0),
        ward(0.01),
        ward(0.15),
        ward(1.0),
        ggx(0.02),
        ggx(0.3),
        ggx(1.0),
        Brdf::MetallicRoughness(MetallicRoughness {
            base_color: [0.9, 0.6, 0.2],
            metallic: 0.7,
            roughness: 0.2,
        }),
        Brdf::MetallicRoughness(MetallicRoughness::default()),
    ]
}

/// The old formula, written out here: Σ (v [· max(0, n·ω)]) · l · f_r(ω, ω_o) node by
/// node, f_r from the model's own scalar `eval`; a constant f_r (Lambert) multiplies
/// the sum once.
fn reference(ctx: &ShadeContext<'_>, cut: &MergedCut, brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
    let light = ctx.light.nodes();
    let constant = matches!(brdf, Brdf::Lambert(_));
    let mut s = Vec3::ZERO;
    for (&i, &v) in cut.indices.iter().zip(&cut.values) {
        let w = ctx.node_dirs[i as usize];
        let v = if ctx.cosine { v * n.dot(w).max(0.0) } else { v };
        let vl = v * Vec3::from(light[i as usize]);
        s += if constant {
            vl
        } else {
            vl * brdf.eval(n, w, wo)
        };
    }
    if constant { s * brdf.eval(n, n, wo) } else { s }
}

/// Random cuts (any indices, values in [0, 1] with some zeros) of every length class
/// around the lane count, and cuts chosen from V·cos and V of random normals.
fn cuts(t: &DirectionTree, rng: &mut Rng) -> Vec<(MergedCut, Vec3)> {
    let nodes = 2 * t.leaf_count() as u32 - 1;
    let mut out = Vec::new();
    for len in [0usize, 1, 2, 7, 8, 9, 15, 16, 17, 31, 100, 333, 1500] {
        let mut m = MergedCut::default();
        for _ in 0..len {
            m.indices.push(rng.random_range(0..nodes));
            let v: f32 = rng.random();
            m.values.push(if v < 0.1 { 0.0 } else { v });
        }
        out.push((m, random_unit(rng)));
    }
    let mut sel = CutSelector::new(t.height());
    for k in 0..6 {
        let n = random_unit(rng);
        let f: Vec<f32> = t
            .leaf_dirs()
            .iter()
            .map(|d| {
                let c = n.dot(*d);
                if k % 2 == 0 {
                    c.max(0.0)
                } else {
                    (c > 0.0) as u32 as f32
                }
            })
            .collect();
        let c = sel.select(
            &f,
            &SelectParams {
                max_error: 0.02,
                max_solid_angle: 0.05,
                measure: ErrorMeasure::MeanAbsolute,
            },
        );
        let packed = CutStreams::pack(t.height(), CutCoding::Height, ValueCoding::F32, [&c]);
        let mut m = MergedCut::default();
        counter_merge(
            t.height(),
            &[packed.height_cut(0)],
            &MergeOp::product(1).with_zero_skip(true),
            &mut m,
        );
        assert!(m.len() > 50, "{}", m.len());
        out.push((m, n));
    }
    out
}

/// Viewer directions: random, along the normal, grazing and below the surface.
fn viewers(n: Vec3, rng: &mut Rng) -> Vec<Vec3> {
    let t = n.any_orthonormal_vector();
    vec![
        random_unit(rng),
        n,
        (t + 0.01 * n).normalize(),
        (t - 0.3 * n).normalize(),
    ]
}

/// `a` within 10⁻⁵ of the largest channel of `b`.
fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() <= 1e-5 * b.abs().max_element()
}

#[test]
fn kernel_matches_the_scalar_formula_on_every_path() {
    let (t, lt) = scene();
    let mut rng = Rng::seed_from_u64(11);
    let cuts = cuts(&t, &mut rng);
    let mut worst = 0.0f32;
    for dirs in [t.node_dirs(), lt.dirs()] {
        let records = NodeRecords::new(&lt, dirs);
        for cosine in [false, true] {
            let ctx = ShadeContext::new(&lt, dirs, cosine);
            let paths = [
                ctx.with_kernel(KernelPath::Portable),
                ctx.with_kernel(KernelPath::Portable).with_records(&records),
                ctx.with_kernel(KernelPath::Avx2),
                ctx.with_kernel(KernelPath::Avx2).with_records(&records),
                ctx,
            ];
            for brdf in models() {
                for (cut, n) in &cuts {
                    for wo in viewers(*n, &mut rng) {
                        let want = reference(&ctx, cut, &brdf, *n, wo);
                        let scalar = ctx.shade_scalar(cut, &brdf, *n, wo);
                        assert_eq!(scalar, want, "shade_scalar is the old formula");
                        let got = paths[0].shade(cut, &brdf, *n, wo);
                        assert!(
                            close(got, want),
                            "{brdf:?} cosine {cosine} len {}: {got} vs {want}",
                            cut.len()
                        );
                        if want.max_element() > 0.0 {
                            let e = (got - want).abs().max_element() / want.max_element();
                            worst = worst.max(e);
                        }
                        // Every other path gives the same bits.
                        for p in &paths[1..] {
                            let other = p.shade(cut, &brdf, *n, wo);
                            assert_eq!(
                                other.to_array().map(f32::to_bits),
                                got.to_array().map(f32::to_bits),
                                "{:?} records {}: {brdf:?} cosine {cosine}",
                                p.kernel,
                                p.records.is_some()
                            );
                        }
                    }
                }
            }
        }
    }
    eprintln!("largest relative difference from the scalar formula: {worst:e}");
}

#[test]
fn kernel_paths_report_what_they_run() {
    assert!(KernelPath::Portable.available());
    assert!(KernelPath::Auto.available());
    assert!(!KernelPath::Portable.uses_avx2());
    #[cfg(target_arch = "x86_64")]
    {
        let has = std::is_x86_feature_detected!("avx2");
        assert_eq!(KernelPath::Avx2.available(), has);
        assert_eq!(KernelPath::Avx2.uses_avx2(), has);
        assert_eq!(KernelPath::Auto.uses_avx2(), has);
        if !has {
            eprintln!("skipped: this CPU has no AVX2, only the portable path ran");
        }
    }
}

#[test]
fn empty_cut_is_black_and_records_match_their_sources() {
    let (t, lt) = scene();
    let ctx = ShadeContext::new(&lt, lt.dirs(), true);
    let m = MergedCut::default();
    for brdf in models() {
        assert_eq!(ctx.shade(&m, &brdf, Vec3::Y, Vec3::Y), Vec3::ZERO);
    }
    let r = NodeRecords::new(&lt, lt.dirs());
    assert_eq!(r.len(), lt.nodes().len());
    assert!(r.matches(&lt, lt.dirs()));
    assert!(!r.matches(&lt, t.node_dirs()));
}

#[test]
#[should_panic(expected = "out of range")]
fn records_reject_an_index_out_of_range() {
    let (_, lt) = scene();
    let r = NodeRecords::new(&lt, lt.dirs());
    let ctx = ShadeContext::new(&lt, lt.dirs(), false).with_records(&r);
    let m = MergedCut {
        indices: vec![0, lt.nodes().len() as u32],
        values: vec![1.0, 1.0],
    };
    let _ = ctx.shade(&m, &Brdf::Ggx(Ggx::default()), Vec3::Y, Vec3::Y);
}

#[test]
fn full_leaf_cut_equals_leaf_shading() {
    let d = generate_directions(&RepulsionParams::with_log2_n(10)).unwrap();
    let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
    let leaves: Vec<[f64; 3]> = t
        .leaf_dirs()
        .iter()
        .map(|d| [1.0 + d.y as f64, 0.5, 2.0 * d.x.abs() as f64])
        .collect();
    let lt = LightTree::from_leaves(10, &leaves, t.leaf_dirs());
    let ctx = ShadeContext::new(&lt, t.node_dirs(), false);
    let n = Vec3::new(0.3, 0.9, 0.1).normalize();
    let f: Vec<f32> = t.leaf_dirs().iter().map(|d| n.dot(*d).max(0.0)).collect();
    let cut = CutSelector::new(10).select(
        &f,
        &SelectParams {
            max_error: 0.0,
            max_solid_angle: 1e-6,
            measure: ErrorMeasure::MeanAbsolute,
        },
    );
    assert_eq!(cut.len(), 1024);
    let packed = CutStreams::pack(10, CutCoding::Height, ValueCoding::F32, [&cut]);
    let mut m = MergedCut::default();
    counter_merge(
        10,
        &[packed.height_cut(0)],
        &MergeOp::product(1).with_zero_skip(true),
        &mut m,
    );
    for brdf in [
        Brdf::Lambert(Lambert::default()),
        Brdf::BlinnPhong(BlinnPhong {
            exponent: 70.0,
            ..Default::default()
        }),
    ] {
        let wo = Vec3::new(-0.2, 0.8, 0.4).normalize();
        let a = ctx.shade(&m, &brdf, n, wo);
        let b = ctx.shade_leaves(&f, &brdf, n, wo);
        assert!(
            (a - b).abs().max_element() < 1e-4 * b.max_element(),
            "{a} vs {b}"
        );
    }
    let _ = Cut::default();
}
