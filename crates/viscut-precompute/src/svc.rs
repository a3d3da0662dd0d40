//! Self-visibility cuts: at vertex x with normal n, at every leaf direction, either
//! Ṽ_s(ω) = V(x, ω) · max(0, n·ω) (the paper) or V(x, ω) with V = 0 below the tangent
//! plane ([`SvcFunction`]), V against the vertex's own object; then cut selection with
//! the SVC thresholds. Directions with n·ω ≤ 0 are 0 without tracing.
//!
//! METHOD.md "Cuts" (SVC, self-visibility cut) and "Shading" (Ṽ_s); the selection
//! itself is `viscut_core::select`.

use glam::Vec3;
use viscut_core::cut::Cut;
use viscut_core::select::{CutSelector, SelectParams};
use viscut_core::svc::SvcFunction;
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
            self.f[s] = self.function.unoccluded(c);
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

#[cfg(test)]
mod tests {
    use viscut_core::select::ErrorMeasure;
    use viscut_core::sphere::RepulsionParams;
    use viscut_core::tree::{LeafOrdering, build_direction_tree};
    use viscut_trace::{Backend, build};

    use super::*;

    fn tree() -> DirectionTree {
        build_direction_tree(&RepulsionParams::with_log2_n(8), LeafOrdering::MedianSplit).unwrap()
    }

    /// Zero thresholds: the cut keeps the function exactly.
    const EXACT: SelectParams = SelectParams {
        max_error: 0.0,
        max_solid_angle: f32::INFINITY,
        measure: ErrorMeasure::MeanAbsolute,
    };

    /// The ray from `o` along `d` against the triangle (a, b, c) in the plane y = 1:
    /// `Some(hit)` away from its edges, `None` where the ray grazes one.
    fn crosses(o: Vec3, d: Vec3, [a, b, c]: [Vec3; 3]) -> Option<bool> {
        if d.y <= 0.0 {
            return Some(false);
        }
        let q = o + d * ((1.0 - o.y) / d.y);
        let edge = |p: Vec3, u: Vec3, v: Vec3| {
            let (e, w) = (v - u, p - u);
            (e.z * w.x - e.x * w.z) / e.length()
        };
        let s = [edge(q, a, b), edge(q, b, c), edge(q, c, a)];
        if s.iter().all(|&x| x > 1e-3) || s.iter().any(|&x| x < -1e-3) {
            Some(s.iter().all(|&x| x > 0.0))
        } else {
            None
        }
    }

    #[test]
    fn a_lone_triangle_shadows_the_directions_that_meet_it() {
        let t = tree();
        let tri = [
            Vec3::new(-2.0, 1.0, -1.0),
            Vec3::new(0.0, 1.0, 2.0),
            Vec3::new(2.0, 1.0, -1.0),
        ];
        let occ = build(Backend::Bvh, &tri, &[[0, 1, 2]]).unwrap();
        let offset = RayOffset::for_radius(1.0);
        let (x, n) = (Vec3::ZERO, Vec3::Y);
        for function in [SvcFunction::Visibility, SvcFunction::VisibilityCosine] {
            let mut w = SvcWorker::new(&t, occ.as_ref(), offset, function);
            let f = w.function(x, n).to_vec();
            let (mut shadowed, mut above) = (0, 0u64);
            for (d, &v) in t.leaf_dirs().iter().zip(&f) {
                let c = n.dot(*d);
                above += u64::from(c > 0.0);
                let lit = match function {
                    SvcFunction::Visibility => f32::from(c > 0.0),
                    SvcFunction::VisibilityCosine => c.max(0.0),
                };
                match crosses(x + n * offset.normal, *d, tri) {
                    Some(true) => {
                        assert_eq!(v, 0.0, "{d} meets the triangle");
                        shadowed += 1;
                    }
                    Some(false) => assert_eq!(v, lit, "{d} misses the triangle"),
                    None => assert!(v == 0.0 || v == lit),
                }
            }
            assert!(shadowed > 10, "{shadowed} directions meet the triangle");
            assert_eq!(
                w.rays, above,
                "only directions above the tangent plane are traced"
            );
        }
    }

    #[test]
    fn inside_a_closed_sphere_nothing_is_visible() {
        let t = tree();
        let s = viscut_mesh::primitives::icosphere(1.0, 2);
        let occ = build(Backend::Bvh, &s.positions, &s.triangles).unwrap();
        let mut w = SvcWorker::new(
            &t,
            occ.as_ref(),
            RayOffset::for_radius(1.0),
            SvcFunction::Visibility,
        );
        let cut = w.cut(Vec3::new(0.1, -0.2, 0.3), Vec3::X, &EXACT);
        assert_eq!(cut, Cut::root(t.height(), 0.0));
    }

    #[test]
    fn an_exact_cut_holds_the_function() {
        let t = tree();
        let tri = [
            Vec3::new(-1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 1.0),
            Vec3::new(1.0, 1.0, 0.0),
        ];
        let occ = build(Backend::Bvh, &tri, &[[0, 1, 2]]).unwrap();
        let mut w = SvcWorker::new(
            &t,
            occ.as_ref(),
            RayOffset::for_radius(1.0),
            SvcFunction::Visibility,
        );
        let n = Vec3::new(0.3, 1.0, 0.0).normalize();
        let f = w.function(Vec3::ZERO, n).to_vec();
        let cut = w.cut(Vec3::ZERO, n, &EXACT);
        assert_eq!(cut.expand(t.height()), f);
        assert!(f.contains(&0.0) && f.contains(&1.0));
    }
}
