//! Vertex colour from a merged cut: equation (3) of METHOD.md,
//!
//! ```text
//!     B(x, ω_o) ≈ Σ_k ṽ_k · l_k · f_r(ω_k, ω_o)
//! ```
//!
//! over the nodes k of x's merged cut: ṽ_k the cut's value of Ṽ = V · max(0, n·ω) in node
//! k, l_k the light tree's node (lighting integrated over Ω_k), ω_k the node's mean
//! direction; l_k and ω_k are found by the node's level-order index. f_r is evaluated
//! here, at render time, so BRDF edits need no precomputation.
//!
//! # Cosine in the cut or at the node (choice)
//!
//! The paper's SVCs hold Ṽ_s = V_s · max(0, n·ω), so a node's value already carries the
//! node's *mean* cosine. With [`ShadeContext::cosine`] set, the cuts hold visibility
//! alone (exactly 0 or 1 on every SVC node) and the cosine is evaluated here at the
//! node's direction, next to f_r:
//!
//! ```text
//!     B(x, ω_o) ≈ Σ_k v_k · l_k · max(0, n·ω_k) · f_r(ω_k, ω_o)
//! ```
//!
//! Together with light-weighted node directions ([`crate::light::LightTree::dirs`]) this
//! shades a sun that lies inside a large node at the sun's own direction, where a mean
//! cosine is off by up to the node's angular radius times tan θ.
//!
//! The model is matched once per vertex, not per node (pbrt-v4's closed set dispatched
//! without virtual calls); when f_r is constant (Lambert) the lighting (times the
//! cosine, if it is evaluated here) is summed first and multiplied once.
//!
//! # The kernel (hand-written)
//!
//! Shading (METHOD.md, "Shading", equation (3)) is a gather followed by arithmetic: for
//! each of the cut's ~1,500 nodes, read ω_k and l_k at a scattered index, evaluate f_r,
//! accumulate. No SIMD or BLAS crate offers that shape (a gather by index, then a
//! user formula per element, then a colour sum), and a node-at-a-time loop spends its
//! time in latency: a branch per node that the lobe cut-off makes unpredictable, a
//! `powf` call, a square root and a division on the critical path. So the sum is
//! written by hand (`kernel.rs`):
//!
//! - blocks of [`LANES`](crate::lanes::LANES) nodes are gathered into per-component
//!   arrays; with [`ShadeContext::records`] a node's direction and lighting are one
//!   [`NodeRecord`](crate::light::NodeRecord), read with two loads and transposed into
//!   the lanes in registers (`gather.rs`), and the records of a later block are
//!   prefetched; so are the cut's own indices and values, 256 elements
//!   ahead, and the start of the next vertex's cut ([`prefetch`]): a merged cut is
//!   read once per shading and comes from memory, and asking for its lines early
//!   overlaps their latencies (BENCHMARKS.md §24);
//! - the cosine and f_r are evaluated over the block without branches per node
//!   ([`PreparedBrdf::eval_lanes`]), with [`crate::lanes::pow`] and
//!   [`crate::lanes::exp`] in place of libm; a block where no node reaches a lobe skips
//!   the power;
//! - each lane keeps its own sums, added in a fixed order at the end.
//!
//! It is compiled for the baseline instruction set and, on x86-64, for AVX2, chosen at
//! run time ([`KernelPath`]); both give the same bits (see `kernel.rs`), with or
//! without records. A constant f_r with the cosine in the cut needs no direction: that
//! sum stays the node-at-a-time loop over the lighting, which is as short as it gets.
//!
//! Against the node-at-a-time loop ([`ShadeContext::shade_scalar`], kept as the
//! reference) the result differs by the order of the additions and by the error of
//! `lanes::pow`/`lanes::exp` (under 4·10⁻⁶ relative): the tests bound the difference by
//! 10⁻⁵ of the colour's largest channel (1.3·10⁻⁶ at most in them, Blinn-Phong and
//! Phong exponents up to 1,000 included).

mod block;
mod gather;
mod kernel;
mod scalar;

use glam::Vec3;

use crate::brdf::{Brdf, BrdfModel, PreparedBrdf, each_model};
use crate::light::{LightTree, NodeRecords};
use crate::merge::MergedCut;
use kernel::{CutRef, Records, Source, Split};

/// Which compiled form of the kernel runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum KernelPath {
    /// AVX2 where the CPU has it, else the baseline.
    #[default]
    Auto,
    /// The baseline instruction set (SSE2 on x86-64).
    Portable,
    /// AVX2; the baseline where the CPU lacks it.
    Avx2,
}

impl KernelPath {
    /// Whether the CPU can run this path as named.
    pub fn available(self) -> bool {
        match self {
            KernelPath::Auto | KernelPath::Portable => true,
            KernelPath::Avx2 => avx2(),
        }
    }

    /// Whether this path runs the AVX2 form on this CPU.
    fn uses_avx2(self) -> bool {
        self != KernelPath::Portable && avx2()
    }
}

#[inline]
fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Asks the memory system for the first lines of `cut`'s arrays, which a later
/// [`ShadeContext::shade`] reads: a hint with no effect on any result. Shading a run of
/// vertices, call it for the next vertex's cut before shading this one, so that the
/// next cut's first lines arrive while this one is summed.
#[inline]
pub fn prefetch(cut: &MergedCut) {
    kernel::prefetch_cut(&cut.indices, &cut.values);
}

/// What shading reads besides the cut: the light tree and the node directions.
#[derive(Clone, Copy, Debug)]
pub struct ShadeContext<'a> {
    /// Lighting per node.
    pub light: &'a LightTree,
    /// Direction per node: the tree's mean directions or the light tree's
    /// light-weighted ones.
    pub node_dirs: &'a [Vec3],
    /// Whether cuts hold visibility alone and the cosine is applied per node.
    pub cosine: bool,
    /// `light`'s nodes and `node_dirs` interleaved ([`NodeRecords::new`]), read in
    /// their place by [`ShadeContext::shade`] when present; they must hold the same
    /// values.
    pub records: Option<&'a NodeRecords>,
    /// Which compiled form of the kernel runs.
    pub kernel: KernelPath,
}

impl<'a> ShadeContext<'a> {
    /// A context without records, running the best kernel for the CPU.
    pub fn new(light: &'a LightTree, node_dirs: &'a [Vec3], cosine: bool) -> Self {
        Self {
            light,
            node_dirs,
            cosine,
            records: None,
            kernel: KernelPath::Auto,
        }
    }

    /// The same, reading `records` (built from the same light tree and directions).
    pub fn with_records(self, records: &'a NodeRecords) -> Self {
        debug_assert_eq!(records.len(), self.node_dirs.len());
        Self {
            records: Some(records),
            ..self
        }
    }

    /// The same, running `kernel`.
    pub fn with_kernel(self, kernel: KernelPath) -> Self {
        Self { kernel, ..self }
    }
}

impl ShadeContext<'_> {
    /// Outgoing radiance towards `wo` of a vertex with normal `n` and merged cut `cut`.
    /// An unlit material returns its colour ([`Brdf::emitted`]).
    pub fn shade(&self, cut: &MergedCut, brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
        assert_eq!(cut.indices.len(), cut.values.len());
        if let Brdf::Unlit(u) = brdf {
            return Vec3::from(u.color);
        }
        let c = CutRef {
            indices: &cut.indices,
            values: &cut.values,
            n,
        };
        each_model!(brdf, m => {
            let p = m.prepare(n, wo);
            match self.records {
                Some(r) => self.run(&Records(r.as_slice()), &p, c),
                None => {
                    let src = Split { light: self.light.nodes(), dirs: self.node_dirs };
                    self.run(&src, &p, c)
                }
            }
        })
    }

    fn run<S: Source, P: PreparedBrdf>(&self, src: &S, p: &P, cut: CutRef<'_>) -> Vec3 {
        if !self.cosine && p.constant().is_some() {
            // Σ v_k l_k needs no direction: the node-at-a-time loop over the lighting
            // alone is as short as it gets.
            return self.scalar_plain(p, cut.indices, cut.values);
        }
        #[cfg(target_arch = "x86_64")]
        if self.kernel.uses_avx2() {
            // SAFETY: the CPU has AVX2 (checked by `uses_avx2`).
            return unsafe { kernel::sum_avx2(src, p, cut, self.cosine) };
        }
        kernel::sum_portable(src, p, cut, self.cosine)
    }

    /// The same as [`ShadeContext::shade`], node by node with libm's `powf` and `expf`:
    /// the reference the kernel is tested and timed against. Reads `light` and
    /// `node_dirs`, never `records`.
    pub fn shade_scalar(&self, cut: &MergedCut, brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
        let (indices, values) = (&cut.indices[..], &cut.values[..]);
        if let Brdf::Unlit(u) = brdf {
            return Vec3::from(u.color);
        }
        each_model!(brdf, m => if self.cosine {
            self.scalar_cosine(&m.prepare(n, wo), n, indices, values)
        } else {
            self.scalar_plain(&m.prepare(n, wo), indices, values)
        })
    }

    /// The sum over a few leaves, given a weight for each (leaf index in leaf order,
    /// weight): Σ w · l_k · f_r(ω_k), as [`ShadeContext::shade_leaves`] takes Ṽ; the
    /// weights may be negative (a correction of another sum). An unlit material adds
    /// nothing.
    pub fn shade_leaf_list(&self, leaves: &[(u32, f32)], brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
        if let Brdf::Unlit(_) = brdf {
            return Vec3::ZERO;
        }
        self.sum_leaves(leaves.iter().copied(), brdf, n, wo)
    }

    /// The same sum over every leaf, given Ṽ at each leaf (leaf order): the no-cut
    /// discretisation the brute-force reference uses.
    pub fn shade_leaves(&self, vis_cos: &[f32], brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
        if let Brdf::Unlit(u) = brdf {
            return Vec3::from(u.color);
        }
        let nonzero = vis_cos
            .iter()
            .enumerate()
            .filter(|(_, v)| **v != 0.0)
            .map(|(k, v)| (k as u32, *v));
        self.sum_leaves(nonzero, brdf, n, wo)
    }

    /// Σ w · l_k · f_r(ω_k) over (leaf, w).
    fn sum_leaves(
        &self,
        leaves: impl Iterator<Item = (u32, f32)>,
        brdf: &Brdf,
        n: Vec3,
        wo: Vec3,
    ) -> Vec3 {
        let first = (self.light.nodes().len() / 2) as u32;
        each_model!(brdf, m => {
            let p = m.prepare(n, wo);
            let light = self.light.nodes();
            let mut s = Vec3::ZERO;
            for (k, w) in leaves {
                let i = (first + k) as usize;
                s += (w * Vec3::from(light[i])) * p.eval(self.node_dirs[i]);
            }
            s
        })
    }
}

#[cfg(test)]
mod tests;
