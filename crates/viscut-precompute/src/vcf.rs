//! Visibility cuts fields: at sample point p, V(p, ω) against the object at every leaf,
//! then cut selection with the VCF thresholds (METHOD.md "Cuts": VCF, visibility cuts
//! field, and its sampling).
//!
//! # Culling
//!
//! A tree node whose cone (axis a, half-angle β) misses the object's bounding sphere
//! (centre c, radius r) as seen from p — angle(a, c − p) > β + asin(r/|c − p|) — is
//! visible as a whole, so its leaves are not traced. With a zero error threshold the
//! cut is then built straight from the culling test
//! ([`viscut_core::select::classifier_cut`]), which visits only the nodes that face the
//! object; with a positive threshold the culled leaves are filled with 1 and the general
//! selection runs. Both give exactly the cut that tracing every direction gives: culled
//! directions cannot hit anything inside the sphere (a test checks it).
//!
//! # Ground fields
//!
//! A ground-field point serves receivers on the ground, whose SVC is 0 below the plane:
//! with [`VcfWorker::upper_only`] the leaves below the horizon (direction y < 0) and the
//! nodes whose cone lies wholly below it are not traced and hold 1, so they cost
//! neither rays nor nodes; above the horizon the cut is the VCF cut at that point.

use glam::Vec3;
use viscut_core::cut::Cut;
use viscut_core::select::{CutSelector, NodeClass, SelectParams, classifier_cut};
use viscut_core::tree::DirectionTree;
use viscut_trace::Occluder;

/// Whether a [`VcfWorker`] culls directions that cannot meet the object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Culling {
    /// Directions whose cones miss the bounding sphere are not traced (the default of
    /// every run).
    BoundingSphere,
    /// Every direction is traced (for tests of the culling).
    Off,
}

/// Per-thread workspace for VCF cuts.
pub struct VcfWorker<'a> {
    tree: &'a DirectionTree,
    occluder: &'a dyn Occluder,
    centre: Vec3,
    radius: f32,
    culling: Culling,
    upper: bool,
    selector: CutSelector,
    f: Vec<f32>,
    dirs: Vec<Vec3>,
    slots: Vec<u32>,
    hits: Vec<bool>,
    stack: Vec<u32>,
    /// Rays traced so far.
    pub rays: u64,
    /// Rays culled so far.
    pub culled: u64,
}

impl<'a> VcfWorker<'a> {
    /// A worker for an object with bounding sphere (centre, radius); [`Culling::Off`]
    /// traces every direction (for tests of the culling).
    pub fn new(
        tree: &'a DirectionTree,
        occluder: &'a dyn Occluder,
        centre: Vec3,
        radius: f32,
        culling: Culling,
    ) -> Self {
        let n = tree.leaf_count();
        Self {
            tree,
            occluder,
            centre,
            radius,
            culling,
            upper: false,
            selector: CutSelector::new(tree.height()),
            f: vec![1.0; n],
            dirs: Vec::with_capacity(n),
            slots: Vec::with_capacity(n),
            hits: vec![false; n],
            stack: Vec::with_capacity(64),
            rays: 0,
            culled: 0,
        }
    }

    /// Leaves the lower hemisphere untraced, at 1 (for ground-field points).
    pub fn upper_only(mut self) -> Self {
        self.upper = true;
        self
    }

    /// Whether node i must be looked at: its cone can meet the bounding sphere, and
    /// (for ground-field points) it reaches above the horizon.
    #[inline]
    fn wanted(&self, i: u32, u: Vec3, alpha: Option<f32>) -> bool {
        if self.upper {
            let n = self.tree.leaf_count() as u32;
            // A cone of half-angle β about a lies wholly below the horizon when
            // a_y < −sin β (β < 90°); a margin keeps rounding on the safe side, and
            // siblings that come out alike merge again, so it cannot change the cut.
            let below = if i >= n - 1 {
                self.tree.leaf_dirs()[(i - (n - 1)) as usize].y < 0.0
            } else {
                let k = i as usize;
                self.tree.node_cone_cos()[k] > 0.0
                    && self.tree.node_dirs()[k].y < -self.tree.node_cone_sin()[k] - 1e-4
            };
            if below {
                return false;
            }
        }
        self.may_hit(i, u, alpha)
    }

    /// Whether node i's cone can meet the bounding sphere seen from p, given the
    /// direction u towards the centre and the sphere's angular radius α (None: p is
    /// inside the sphere, everything can).
    #[inline]
    fn may_hit(&self, i: u32, u: Vec3, alpha: Option<f32>) -> bool {
        let Some(alpha) = alpha else { return true };
        let a = self.tree.node_dirs()[i as usize];
        let beta = self.tree.node_cone_cos()[i as usize]
            .clamp(-1.0, 1.0)
            .acos();
        let ang = a.dot(u).clamp(-1.0, 1.0).acos();
        // A small margin keeps rounding from culling a grazing direction.
        ang <= beta + alpha + 1e-4
    }

    fn view(&self, p: Vec3) -> (Vec3, Option<f32>) {
        let to = self.centre - p;
        let d = to.length();
        if self.culling == Culling::Off || d <= self.radius * 1.0001 {
            (Vec3::Y, None)
        } else {
            (to / d, Some((self.radius / d).min(1.0).asin()))
        }
    }

    /// V at every leaf (leaf order) seen from p; culled leaves are 1.
    pub fn function(&mut self, p: Vec3) -> &[f32] {
        let (u, alpha) = self.view(p);
        let n = self.tree.leaf_count() as u32;
        self.dirs.clear();
        self.slots.clear();
        self.f.fill(1.0);
        self.stack.clear();
        self.stack.push(0);
        let leaves = self.tree.leaf_dirs();
        while let Some(i) = self.stack.pop() {
            if !self.wanted(i, u, alpha) {
                continue;
            }
            if i >= n - 1 {
                let s = i - (n - 1);
                self.dirs.push(leaves[s as usize]);
                self.slots.push(s);
            } else {
                self.stack.push(2 * i + 2);
                self.stack.push(2 * i + 1);
            }
        }
        let traced = self.dirs.len();
        let hits = &mut self.hits[..traced];
        self.occluder.occluded_from(p, &self.dirs, 0.0, hits);
        self.rays += traced as u64;
        self.culled += (n as usize - traced) as u64;
        for (&s, &h) in self.slots.iter().zip(hits.iter()) {
            if h {
                self.f[s as usize] = 0.0;
            }
        }
        &self.f
    }

    /// The VCF cut at p.
    pub fn cut(&mut self, p: Vec3, params: &SelectParams) -> Cut {
        self.function(p);
        let mut c = Cut::default();
        if params.max_error == 0.0 && params.max_solid_angle.is_infinite() {
            let (u, alpha) = self.view(p);
            let f = &self.f;
            let this = &*self;
            classifier_cut(
                self.tree.height(),
                |i| {
                    if this.wanted(i, u, alpha) {
                        NodeClass::Mixed
                    } else {
                        NodeClass::Uniform(1.0)
                    }
                },
                |s| f[s as usize],
                &mut c,
            );
        } else {
            self.selector.select_into(&self.f, params, &mut c);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use viscut_core::select::ErrorMeasure;
    use viscut_core::sphere::RepulsionParams;
    use viscut_core::tree::{LeafOrdering, build_direction_tree};
    use viscut_mesh::primitives;
    use viscut_trace::{Backend, build};

    use super::*;

    fn tree() -> DirectionTree {
        build_direction_tree(&RepulsionParams::with_log2_n(10), LeafOrdering::MedianSplit).unwrap()
    }

    fn thresholds(max_error: f32) -> SelectParams {
        SelectParams {
            max_error,
            max_solid_angle: f32::INFINITY,
            measure: ErrorMeasure::MeanAbsolute,
        }
    }

    #[test]
    fn a_far_sphere_hides_the_cone_it_subtends() {
        let t = tree();
        let s = primitives::icosphere(1.0, 3);
        let occ = build(Backend::Bvh, &s.positions, &s.triangles).unwrap();
        let mut w = VcfWorker::new(&t, occ.as_ref(), Vec3::ZERO, 1.0, Culling::BoundingSphere);
        let p = Vec3::new(0.0, 0.0, 5.0);
        let f = w.function(p).to_vec();
        let half = (1.0f32 / 5.0).asin();
        let mut hidden = 0;
        for (d, v) in t.leaf_dirs().iter().zip(&f) {
            let angle = d.dot(-p.normalize()).clamp(-1.0, 1.0).acos();
            if angle < half - 0.02 {
                assert_eq!(*v, 0.0, "{d} points at the sphere");
                hidden += 1;
            } else if angle > half + 0.02 {
                assert_eq!(*v, 1.0, "{d} points past the sphere");
            }
        }
        assert!(hidden > 5, "{hidden}");
        assert_eq!(w.rays + w.culled, t.leaf_count() as u64);
        assert!(w.culled > w.rays, "{} culled, {} traced", w.culled, w.rays);
    }

    #[test]
    fn inside_the_bounding_sphere_nothing_is_culled() {
        let t = tree();
        let s = primitives::icosphere(1.0, 2);
        let occ = build(Backend::Bvh, &s.positions, &s.triangles).unwrap();
        let mut w = VcfWorker::new(&t, occ.as_ref(), Vec3::ZERO, 1.0, Culling::BoundingSphere);
        let f = w.function(Vec3::new(0.2, 0.3, -0.1)).to_vec();
        assert!(
            f.iter().all(|&v| v == 0.0),
            "a closed sphere hides everything"
        );
        assert_eq!((w.rays, w.culled), (t.leaf_count() as u64, 0));
    }

    #[test]
    fn culling_gives_the_cuts_of_tracing_everything() {
        let t = tree();
        let s = primitives::icosphere(1.0, 2);
        let occ = build(Backend::Bvh, &s.positions, &s.triangles).unwrap();
        let mut culled = VcfWorker::new(&t, occ.as_ref(), Vec3::ZERO, 1.0, Culling::BoundingSphere);
        let mut full = VcfWorker::new(&t, occ.as_ref(), Vec3::ZERO, 1.0, Culling::Off);
        for p in [
            Vec3::new(0.0, 1.5, 0.0),
            Vec3::new(2.0, -1.0, 0.5),
            Vec3::new(-7.0, 3.0, 4.0),
        ] {
            assert_eq!(
                culled.function(p).to_vec(),
                full.function(p).to_vec(),
                "{p}"
            );
            for e in [0.0, 0.1] {
                assert_eq!(
                    culled.cut(p, &thresholds(e)),
                    full.cut(p, &thresholds(e)),
                    "{p}, {e}"
                );
            }
        }
        assert!(culled.rays < full.rays, "{} of {}", culled.rays, full.rays);
    }

    #[test]
    fn ground_points_trace_only_above_the_horizon() {
        let t = tree();
        let s = primitives::icosphere(1.0, 2);
        let occ = build(Backend::Bvh, &s.positions, &s.triangles).unwrap();
        let mut full = VcfWorker::new(&t, occ.as_ref(), Vec3::ZERO, 1.0, Culling::Off);
        let mut upper =
            VcfWorker::new(&t, occ.as_ref(), Vec3::ZERO, 1.0, Culling::BoundingSphere).upper_only();
        let p = Vec3::new(1.5, -0.5, 0.0);
        let want = full.function(p).to_vec();
        let got = upper.function(p).to_vec();
        let cut = upper.cut(p, &thresholds(0.0)).expand(t.height());
        let mut shadowed = 0;
        for (s, d) in t.leaf_dirs().iter().enumerate() {
            if d.y >= 0.0 {
                assert_eq!(got[s], want[s], "leaf {s}");
                shadowed += usize::from(want[s] == 0.0);
            } else {
                assert_eq!(got[s], 1.0, "leaf {s} below the horizon");
            }
            assert_eq!(cut[s], got[s], "the cut holds the function at leaf {s}");
        }
        assert!(shadowed > 10, "{shadowed}");
        let below = t.leaf_dirs().iter().filter(|d| d.y < 0.0).count() as u64;
        assert!(
            upper.culled >= below,
            "{} culled, {below} below",
            upper.culled
        );
    }
}
