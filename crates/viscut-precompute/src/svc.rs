//! Self-visibility cuts: at vertex x with normal n, at every leaf direction, either
//! Ṽ_s(ω) = V(x, ω) · max(0, n·ω) (the paper) or V(x, ω) with V = 0 below the tangent
//! plane ([`SvcFunction`]), V against the vertex's own object; then cut selection with
//! the SVC thresholds. Directions with n·ω ≤ 0 are 0 without tracing.

use glam::Vec3;
use viscut_core::cut::Cut;
use viscut_core::format::SvcFunction;
use viscut_core::select::{CutSelector, SelectParams};
use viscut_core::tree::DirectionTree;
use viscut_trace::{Occluder, RayOffset};

/// Per-thread workspace for SVCs.
pub struct SvcWorker<'a> {
    tree: &'a DirectionTree,
    occluder: &'a dyn Occluder,
    offset: RayOffset,
    function: SvcFunction,
    selector: CutSelector,
    f: Vec<f32>,
    dirs: Vec<Vec3>,
    slots: Vec<u32>,
    hits: Vec<bool>,
    /// Rays traced so far.
    pub rays: u64,
}

impl<'a> SvcWorker<'a> {
    /// A worker over `tree` tracing against `occluder`.
    pub fn new(
        tree: &'a DirectionTree,
        occluder: &'a dyn Occluder,
        offset: RayOffset,
        function: SvcFunction,
    ) -> Self {
        let n = tree.leaf_count();
        Self {
            tree,
            occluder,
            offset,
            function,
            selector: CutSelector::new(tree.height()),
            f: vec![0.0; n],
            dirs: Vec::with_capacity(n),
            slots: Vec::with_capacity(n),
            hits: vec![false; n],
            rays: 0,
        }
    }

    /// The SVC's function at every leaf (leaf order) of the vertex at `x` with normal `n`.
    pub fn function(&mut self, x: Vec3, n: Vec3) -> &[f32] {
        self.dirs.clear();
        self.slots.clear();
        for (s, d) in self.tree.leaf_dirs().iter().enumerate() {
            let c = n.dot(*d);
            self.f[s] = match self.function {
                SvcFunction::VisibilityCosine => c.max(0.0),
                SvcFunction::Visibility => f32::from(c > 0.0),
            };
            if c > 0.0 {
                self.dirs.push(*d);
                self.slots.push(s as u32);
            }
        }
        let origin = x + n * self.offset.normal;
        let hits = &mut self.hits[..self.dirs.len()];
        self.occluder
            .occluded_from(origin, &self.dirs, self.offset.tnear, hits);
        self.rays += self.dirs.len() as u64;
        for (&s, &h) in self.slots.iter().zip(hits.iter()) {
            if h {
                self.f[s as usize] = 0.0;
            }
        }
        &self.f
    }

    /// The SVC of the vertex at `x` with normal `n`.
    pub fn cut(&mut self, x: Vec3, n: Vec3, params: &SelectParams) -> Cut {
        self.function(x, n);
        let mut c = Cut::default();
        self.selector.select_into(&self.f, params, &mut c);
        c
    }
}
