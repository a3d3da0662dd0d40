//! The block kernel of equation (3): the cut's nodes are taken [`LANES`] at a time,
//! their value, direction and lighting gathered into small arrays, one per component
//! (structure of arrays), and the cosine, the BRDF and the products evaluated over the
//! block by loops over the lanes that the compiler vectorises. Each lane keeps its own
//! running sum per colour channel; the lanes are added at the end in a fixed order.
//!
//! The same source is compiled twice, for the baseline instruction set and, on x86-64,
//! with AVX2 enabled (chosen at run time). Both evaluate the same IEEE operations in
//! the same order (Rust never fuses a multiply and an add on its own, and the lane
//! functions use no library calls), lane j summing nodes j, j + LANES, j + 2 LANES, …,
//! so they give the same bits. A last partial block is padded by repeating its first
//! node with value 0: its terms are finite, so the padding adds exactly 0.

use glam::Vec3;

use super::block::Block;

use crate::brdf::PreparedBrdf;
use crate::lanes::{LANES, Lanes};
use crate::light::{NodeRecord, Rgb};

/// Where a node's direction and lighting are read from, by level-order index.
pub(super) trait Source {
    /// (ω_k, l_k) of node `i`.
    fn load(&self, i: u32) -> ([f32; 3], [f32; 3]);

    /// Asks the memory system for the nodes `idx`, which a later block reads.
    #[inline(always)]
    fn prefetch(&self, idx: &[u32]) {
        let _ = idx;
    }

    /// Fills `b`'s directions and lighting with those of the [`LANES`] nodes `idx`;
    /// `AVX` is true only inside the AVX2 kernel.
    #[inline(always)]
    fn gather<const AVX: bool>(&self, idx: &[u32], b: &mut Block) {
        for (j, &i) in idx.iter().enumerate() {
            let (d, l) = self.load(i);
            for c in 0..3 {
                b.w[c][j] = d[c];
                b.l[c][j] = l[c];
            }
        }
    }
}

/// Interleaved records: one access per node, the indices of a block checked at once.
pub(super) struct Records<'a>(pub &'a [NodeRecord]);

impl Source for Records<'_> {
    #[inline(always)]
    fn load(&self, i: u32) -> ([f32; 3], [f32; 3]) {
        let r = &self.0[i as usize];
        (r.dir, r.rgb)
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn prefetch(&self, idx: &[u32]) {
        for &i in idx {
            super::gather::prefetch(self.0.as_ptr().wrapping_add(i as usize));
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn gather<const AVX: bool>(&self, idx: &[u32], b: &mut Block) {
        let idx = &idx[..LANES];
        let max = idx.iter().fold(0, |m, &i| m.max(i));
        assert!(
            (max as usize) < self.0.len(),
            "node index {max} out of range for {} records",
            self.0.len()
        );
        // SAFETY: every index of `idx` is in range (checked just above); `AVX` is true
        // only in `sum_avx2`, which runs where the CPU has AVX2.
        unsafe {
            if AVX {
                super::gather::records_avx2(self.0, idx, b);
            } else {
                super::gather::records_sse2(self.0, idx, b);
            }
        }
    }
}

/// The light tree's nodes and a direction array: two accesses per node.
pub(super) struct Split<'a> {
    /// l_k by level-order index.
    pub light: &'a [Rgb],
    /// ω_k by level-order index.
    pub dirs: &'a [Vec3],
}

impl Source for Split<'_> {
    #[inline(always)]
    fn load(&self, i: u32) -> ([f32; 3], [f32; 3]) {
        (self.dirs[i as usize].to_array(), self.light[i as usize])
    }
}

/// A merged cut and the vertex's normal.
#[derive(Clone, Copy)]
pub(super) struct CutRef<'a> {
    /// Level-order node indices.
    pub indices: &'a [u32],
    /// The cut's values, one per index.
    pub values: &'a [f32],
    /// The shading normal.
    pub n: Vec3,
}

/// How many blocks ahead the nodes are prefetched: the gathers of a cut are scattered
/// over a tree larger than the L2 cache, and a block's arithmetic is short.
const PREFETCH_BLOCKS: usize = 4;

/// How far ahead of the block being summed the cut's own arrays (indices and values)
/// are prefetched, in elements: a merged cut is a few kilobytes in a heap of hundreds
/// of megabytes, read once per shading, so its lines come from memory. Asking for the
/// lines ahead at once overlaps their latencies instead of taking one line at a time;
/// the first [`STREAM_AHEAD`] elements are asked for before the first block.
const STREAM_AHEAD: usize = 256;

/// Bytes per cache line (x86-64).
#[cfg(target_arch = "x86_64")]
const LINE: usize = 64;

/// Asks for the cache lines of `s[from..to]` (a hint, no effect on results).
#[inline(always)]
fn prefetch_stream<T>(s: &[T], from: usize, to: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        let bytes = std::mem::size_of_val(s);
        let size = std::mem::size_of::<T>();
        let (from, to) = (from * size, (to * size).min(bytes));
        let base = s.as_ptr().cast::<u8>();
        for off in (from..to).step_by(LINE) {
            super::gather::prefetch_bytes(base.wrapping_add(off));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (s, from, to);
}

/// Asks for the first [`STREAM_AHEAD`] elements of a cut's arrays (a hint).
#[inline(always)]
pub(super) fn prefetch_cut(indices: &[u32], values: &[f32]) {
    prefetch_stream(indices, 0, STREAM_AHEAD);
    prefetch_stream(values, 0, STREAM_AHEAD);
}

/// Per-lane sums of the three channels.
type Acc = [Lanes; 3];

/// Adds one block: Σ (v · [max(0, n·ω)]) · l · f_r(ω), or without f_r when `EVAL` is
/// false (a constant BRDF, applied once at the end).
#[inline(always)]
fn step<P: PreparedBrdf, const COS: bool, const EVAL: bool>(
    b: &Block,
    p: &P,
    n: Vec3,
    acc: &mut Acc,
) {
    let mut wgt = b.v;
    if COS {
        for j in 0..LANES {
            let c = n.x * b.w[0][j] + n.y * b.w[1][j] + n.z * b.w[2][j];
            wgt[j] = b.v[j] * if c > 0.0 { c } else { 0.0 };
        }
    }
    if EVAL {
        let mut f = [[0.0; LANES]; 3];
        p.eval_lanes(&b.w, &mut f);
        for c in 0..3 {
            for j in 0..LANES {
                acc[c][j] += (wgt[j] * b.l[c][j]) * f[c][j];
            }
        }
    } else {
        for c in 0..3 {
            for j in 0..LANES {
                acc[c][j] += wgt[j] * b.l[c][j];
            }
        }
    }
}

/// The sum over the cut, block by block, lanes reduced in order 0, 1, …, LANES − 1.
#[inline(always)]
fn sum<S: Source, P: PreparedBrdf, const COS: bool, const EVAL: bool, const AVX: bool>(
    src: &S,
    p: &P,
    cut: CutRef<'_>,
) -> Vec3 {
    let mut acc: Acc = [[0.0; LANES]; 3];
    let mut b = Block::default();
    let idx = cut.indices.chunks_exact(LANES);
    let val = cut.values.chunks_exact(LANES);
    let (idx_tail, val_tail) = (idx.remainder(), val.remainder());
    let mut ahead = cut.indices.chunks(LANES).skip(PREFETCH_BLOCKS);
    prefetch_cut(cut.indices, cut.values);
    for (k, (ic, vc)) in idx.zip(val).enumerate() {
        let far = k * LANES + STREAM_AHEAD;
        prefetch_stream(cut.indices, far, far + LANES);
        prefetch_stream(cut.values, far, far + LANES);
        if let Some(next) = ahead.next() {
            src.prefetch(next);
        }
        src.gather::<AVX>(ic, &mut b);
        b.v.copy_from_slice(vc);
        step::<P, COS, EVAL>(&b, p, cut.n, &mut acc);
    }
    if let Some(&first) = idx_tail.first() {
        // Padding lanes repeat a node of the block with value 0: they add exactly 0.
        let mut ic = [first; LANES];
        ic[..idx_tail.len()].copy_from_slice(idx_tail);
        b.v = [0.0; LANES];
        b.v[..val_tail.len()].copy_from_slice(val_tail);
        src.gather::<AVX>(&ic, &mut b);
        step::<P, COS, EVAL>(&b, p, cut.n, &mut acc);
    }
    let mut s = [0.0f32; 3];
    for c in 0..3 {
        for j in 0..LANES {
            s[c] += acc[c][j];
        }
    }
    Vec3::from_array(s)
}

/// The sum for a cosine mode and the BRDF's constancy.
#[inline(always)]
fn dispatch<S: Source, P: PreparedBrdf, const AVX: bool>(
    src: &S,
    p: &P,
    cut: CutRef<'_>,
    cosine: bool,
) -> Vec3 {
    match (cosine, p.constant()) {
        (false, Some(c)) => sum::<S, P, false, false, AVX>(src, p, cut) * c,
        (true, Some(c)) => sum::<S, P, true, false, AVX>(src, p, cut) * c,
        (false, None) => sum::<S, P, false, true, AVX>(src, p, cut),
        (true, None) => sum::<S, P, true, true, AVX>(src, p, cut),
    }
}

/// The kernel for the baseline instruction set.
pub(super) fn sum_portable<S: Source, P: PreparedBrdf>(
    src: &S,
    p: &P,
    cut: CutRef<'_>,
    cosine: bool,
) -> Vec3 {
    dispatch::<S, P, false>(src, p, cut, cosine)
}

/// The kernel compiled with AVX2; the caller checks the CPU has it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) fn sum_avx2<S: Source, P: PreparedBrdf>(
    src: &S,
    p: &P,
    cut: CutRef<'_>,
    cosine: bool,
) -> Vec3 {
    dispatch::<S, P, true>(src, p, cut, cosine)
}
