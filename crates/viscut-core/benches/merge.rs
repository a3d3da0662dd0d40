//! Merge throughput: our counter merge, the paper's literal counter merge and the
//! overlap-search merge of \[2\], on SVC- and VCF-like cuts at N = 32,768.
//!
//! `cargo bench -p viscut-core --bench merge`
//!
//! Inputs: a pool of 64 SVC-like cuts (lower hemisphere zero) and 64 groups of 8
//! VCF-like cuts; one iteration merges each SVC with two groups (the shading case,
//! 1 SVC × 2 groups of 8 = 17 inputs), or with one VCF cut (a product), or interpolates
//! one group (a weighted sum of 8). Our methods read height-coded cuts with 8-bit SVC and
//! 1-bit VCF values; the baseline reads index-coded cuts with f32 values, as \[2\] stores
//! them, and, to separate traversal from value decoding, also index-coded cuts with the
//! same 8-bit / 1-bit values.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use viscut_core::cut::{Cut, CutCoding, CutStreams, HeightCutRef, IndexCutRef, ValueCoding};
use viscut_core::merge::{MergeOp, MergedCut, counter_merge, counter_merge_literal, overlap_merge};
use viscut_core::select::{ErrorMeasure, SelectParams};
use viscut_core::sphere::{RepulsionParams, generate_directions};
use viscut_core::tree::{DirectionTree, LeafOrdering};
use viscut_testkit::synth::Synth;

const BIG_H: u32 = 15;
const POOL: usize = 64;

struct Pool {
    svc_h8: CutStreams,
    vcf_h1: CutStreams,
    svc_h32: CutStreams,
    vcf_h32: CutStreams,
    svc_i32: CutStreams,
    vcf_i32: CutStreams,
    svc_i8: CutStreams,
    vcf_i1: CutStreams,
}

fn pool() -> Pool {
    let d = generate_directions(&RepulsionParams::with_log2_n(BIG_H)).unwrap();
    let tree = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
    let mut s = Synth::new(&tree, 42);
    let svc_params = SelectParams {
        max_error: 0.02,
        max_solid_angle: 4.0 * std::f32::consts::PI * 32.0 / 32768.0,
        measure: ErrorMeasure::MeanAbsolute,
    };
    let svcs: Vec<Cut> = (0..POOL).map(|_| s.svc(&svc_params)).collect();
    let vcfs: Vec<Cut> = (0..POOL).flat_map(|_| s.vcf_group()).collect();
    let stats = |c: &[Cut]| {
        let mut n: Vec<usize> = c.iter().map(|c| c.len()).collect();
        n.sort();
        (
            n[0],
            n[n.len() / 2],
            n[n.len() - 1],
            n.iter().sum::<usize>() as f64 / n.len() as f64,
        )
    };
    eprintln!("SVC sizes (min, median, max, mean): {:?}", stats(&svcs));
    eprintln!("VCF sizes (min, median, max, mean): {:?}", stats(&vcfs));
    let p = |c: &[Cut], coding, values| CutStreams::pack(BIG_H, coding, values, c);
    Pool {
        svc_h8: p(&svcs, CutCoding::Height, ValueCoding::U8),
        vcf_h1: p(&vcfs, CutCoding::Height, ValueCoding::Bit),
        svc_h32: p(&svcs, CutCoding::Height, ValueCoding::F32),
        vcf_h32: p(&vcfs, CutCoding::Height, ValueCoding::F32),
        svc_i32: p(&svcs, CutCoding::Index, ValueCoding::F32),
        vcf_i32: p(&vcfs, CutCoding::Index, ValueCoding::F32),
        svc_i8: p(&svcs, CutCoding::Index, ValueCoding::U8),
        vcf_i1: p(&vcfs, CutCoding::Index, ValueCoding::Bit),
    }
}

/// The inputs of merge j: SVC j, then the VCF cuts of its groups.
fn plan(j: usize, shape: Shape) -> (Option<usize>, Vec<usize>) {
    let g1 = (j * 7) % POOL;
    let g2 = (j * 13 + 5) % POOL;
    match shape {
        Shape::Shading => (
            Some(j),
            (0..8)
                .map(|k| g1 * 8 + k)
                .chain((0..8).map(|k| g2 * 8 + k))
                .collect(),
        ),
        Shape::Product => (Some(j), vec![g1 * 8]),
        Shape::WeightedSum => (None, (0..8).map(|k| g1 * 8 + k).collect()),
    }
}

#[derive(Clone, Copy, Debug)]
enum Shape {
    Shading,
    Product,
    WeightedSum,
}

fn op(shape: Shape, zero_skip: bool) -> MergeOp {
    let w = [0.05f32, 0.1, 0.15, 0.2, 0.1, 0.15, 0.15, 0.1];
    let mut op = MergeOp::new();
    match shape {
        Shape::Shading => {
            op.push_group(&[1.0]);
            op.push_group(&w);
            op.push_group(&w);
        }
        Shape::Product => {
            op.push_group(&[1.0]);
            op.push_group(&[1.0]);
        }
        Shape::WeightedSum => op.push_group(&w),
    }
    op.set_zero_skip(zero_skip && !matches!(shape, Shape::WeightedSum));
    op
}

fn height_inputs<'a>(
    svc: &'a CutStreams,
    vcf: &'a CutStreams,
    j: usize,
    shape: Shape,
) -> Vec<HeightCutRef<'a>> {
    let (s, v) = plan(j, shape);
    s.map(|s| svc.height_cut(s))
        .into_iter()
        .chain(v.into_iter().map(|k| vcf.height_cut(k)))
        .collect()
}

fn index_inputs<'a>(
    svc: &'a CutStreams,
    vcf: &'a CutStreams,
    j: usize,
    shape: Shape,
) -> Vec<IndexCutRef<'a>> {
    let (s, v) = plan(j, shape);
    s.map(|s| svc.index_cut(s))
        .into_iter()
        .chain(v.into_iter().map(|k| vcf.index_cut(k)))
        .collect()
}

/// The inputs of the POOL merges of one shape, in each stream format.
struct Inputs<'a> {
    /// Height-coded, 8-bit SVC and 1-bit VCF values.
    hin: Vec<Vec<HeightCutRef<'a>>>,
    /// Height-coded, f32 values.
    hin32: Vec<Vec<HeightCutRef<'a>>>,
    /// Index-coded, f32 values.
    iin32: Vec<Vec<IndexCutRef<'a>>>,
    /// Index-coded, 8-bit SVC and 1-bit VCF values.
    iin8: Vec<Vec<IndexCutRef<'a>>>,
}

fn inputs(p: &Pool, shape: Shape) -> Inputs<'_> {
    Inputs {
        hin: (0..POOL)
            .map(|j| height_inputs(&p.svc_h8, &p.vcf_h1, j, shape))
            .collect(),
        hin32: (0..POOL)
            .map(|j| height_inputs(&p.svc_h32, &p.vcf_h32, j, shape))
            .collect(),
        iin32: (0..POOL)
            .map(|j| index_inputs(&p.svc_i32, &p.vcf_i32, j, shape))
            .collect(),
        iin8: (0..POOL)
            .map(|j| index_inputs(&p.svc_i8, &p.vcf_i1, j, shape))
            .collect(),
    }
}

fn bench(c: &mut Criterion) {
    let p = pool();
    for (shape, name) in [
        (Shape::Shading, "shading_1svc_2x8"),
        (Shape::Product, "product_svc_vcf"),
        (Shape::WeightedSum, "weighted_sum_8"),
    ] {
        for zero_skip in [true, false] {
            if matches!(shape, Shape::WeightedSum) && !zero_skip {
                continue;
            }
            let o = op(shape, zero_skip);
            let ins = inputs(&p, shape);
            let mut out = MergedCut::default();
            let nodes: usize = ins
                .hin
                .iter()
                .map(|i| {
                    counter_merge(BIG_H, i, &o, &mut out);
                    out.len()
                })
                .sum();
            eprintln!(
                "{name} zero_skip={zero_skip}: {:.0} result nodes per merge",
                nodes as f64 / POOL as f64
            );
            let group = format!("merge/{name}{}", if zero_skip { "" } else { "_noskip" });
            bench_group(c, group, &o, &ins, &mut out);
        }
    }
}

/// The five traversal/format cases of one merge shape.
fn bench_group(
    c: &mut Criterion,
    group: String,
    o: &MergeOp,
    ins: &Inputs<'_>,
    out: &mut MergedCut,
) {
    let Inputs {
        hin,
        hin32,
        iin32,
        iin8,
    } = ins;
    let mut g = c.benchmark_group(group);
    g.sample_size(30)
        .measurement_time(std::time::Duration::from_secs(3))
        .warm_up_time(std::time::Duration::from_secs(1));
    g.throughput(Throughput::Elements(POOL as u64));
    g.bench_function(
        BenchmarkId::from_parameter("counter_ours_height_u8bit"),
        |b| b.iter(|| hin.iter().for_each(|i| counter_merge(BIG_H, i, o, out))),
    );
    g.bench_function(
        BenchmarkId::from_parameter("counter_paper_height_u8bit"),
        |b| {
            b.iter(|| {
                hin.iter()
                    .for_each(|i| counter_merge_literal(BIG_H, i, o, out))
            })
        },
    );
    g.bench_function(
        BenchmarkId::from_parameter("overlap_baseline_index_f32"),
        |b| b.iter(|| iin32.iter().for_each(|i| overlap_merge(BIG_H, i, o, out))),
    );
    g.bench_function(
        BenchmarkId::from_parameter("overlap_baseline_index_u8bit"),
        |b| b.iter(|| iin8.iter().for_each(|i| overlap_merge(BIG_H, i, o, out))),
    );
    g.bench_function(
        BenchmarkId::from_parameter("counter_ours_height_f32"),
        |b| b.iter(|| hin32.iter().for_each(|i| counter_merge(BIG_H, i, o, out))),
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
