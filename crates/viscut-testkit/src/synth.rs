//! Synthetic visibility functions shaped like real SVCs and VCF cuts, for benchmarks and
//! tests that must not depend on a ray tracer.
//!
//! - An **SVC-like** function at a vertex with normal n is Ṽ(ω) = max(0, n·ω), zero
//!   inside a few spherical caps standing for the object's own bumps (so its lower
//!   hemisphere is zero, as every real SVC's is).
//! - A **VCF-like** function is the binary visibility of an object seen from a sample
//!   point: zero inside an irregular cap, angle(ω, c) < ρ (1 + a sin(kφ)), whose outline
//!   wobbles like a silhouette. A *group* is the 8 sample points around a position: the
//!   same object from slightly shifted viewpoints.

use glam::Vec3;
use rand::{RngExt, SeedableRng};

use viscut_core::cut::Cut;
use viscut_core::select::{CutSelector, ErrorMeasure, SelectParams};
use viscut_core::svc::SvcFunction;
use viscut_core::tree::DirectionTree;

/// A generator of SVC- and VCF-like cuts over a tree.
#[derive(Debug)]
pub struct Synth<'t> {
    tree: &'t DirectionTree,
    rng: rand_pcg::Pcg64,
    selector: CutSelector,
    f: Vec<f32>,
}

/// A seeded stream of uniform numbers in [0, 1), for tests that draw many.
pub fn uniform(seed: u64) -> impl FnMut() -> f32 {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    move || rng.random::<f32>()
}

/// A uniformly random unit vector (rejection sampling in the unit ball).
pub fn random_unit(rng: &mut rand_pcg::Pcg64) -> Vec3 {
    loop {
        let v = Vec3::new(
            rng.random::<f32>() * 2.0 - 1.0,
            rng.random::<f32>() * 2.0 - 1.0,
            rng.random::<f32>() * 2.0 - 1.0,
        );
        let l = v.length_squared();
        if l > 1e-4 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

impl<'t> Synth<'t> {
    /// A generator with a seed.
    pub fn new(tree: &'t DirectionTree, seed: u64) -> Self {
        Self {
            tree,
            rng: rand_pcg::Pcg64::seed_from_u64(seed),
            selector: CutSelector::new(tree.height()),
            f: vec![0.0; tree.leaf_count()],
        }
    }

    /// An SVC-like cut of V·cos under `params`, with a random normal and 0..=3
    /// occluding caps.
    pub fn svc(&mut self, params: &SelectParams) -> Cut {
        self.svc_of(params, SvcFunction::VisibilityCosine)
    }

    /// The same of visibility alone (0 below the tangent plane).
    pub fn svc_visibility(&mut self, params: &SelectParams) -> Cut {
        self.svc_of(params, SvcFunction::Visibility)
    }

    fn svc_of(&mut self, params: &SelectParams, function: SvcFunction) -> Cut {
        let n = random_unit(&mut self.rng);
        let caps: Vec<(Vec3, f32)> = (0..self.rng.random_range(0..=3))
            .map(|_| {
                let mut c = random_unit(&mut self.rng);
                if c.dot(n) < 0.0 {
                    c = -c;
                }
                // Bumps sit low, towards the horizon.
                let c = (c + n * -0.5 * c.dot(n)).normalize();
                (c, self.rng.random_range(0.1f32..0.6).cos())
            })
            .collect();
        for (v, d) in self.f.iter_mut().zip(self.tree.leaf_dirs()) {
            let c = n.dot(*d);
            let cos = function.unoccluded(c);
            *v = if caps.iter().any(|(c, cr)| c.dot(*d) > *cr) {
                0.0
            } else {
                cos
            };
        }
        self.selector.select(&self.f, params)
    }

    /// A group of 8 VCF-like cuts (zero error threshold): one object seen from 8 nearby
    /// points.
    pub fn vcf_group(&mut self) -> [Cut; 8] {
        let centre = random_unit(&mut self.rng);
        let radius = self.rng.random_range(0.08f32..0.7);
        let wobble = self.rng.random_range(0.0f32..0.25);
        let lobes = self.rng.random_range(2..8) as f32;
        let helper = if centre.x.abs() < 0.9 {
            Vec3::X
        } else {
            Vec3::Y
        };
        let t1 = centre.cross(helper).normalize();
        let t2 = centre.cross(t1);
        let params = SelectParams {
            max_error: 0.0,
            max_solid_angle: f32::INFINITY,
            measure: ErrorMeasure::MeanAbsolute,
        };
        std::array::from_fn(|_| {
            let shift = 0.03 * radius;
            let c = (centre
                + t1 * self.rng.random_range(-shift..shift)
                + t2 * self.rng.random_range(-shift..shift))
            .normalize();
            let r = radius * self.rng.random_range(0.97f32..1.03);
            for (v, d) in self.f.iter_mut().zip(self.tree.leaf_dirs()) {
                let ang = c.dot(*d).clamp(-1.0, 1.0).acos();
                let phi = d.dot(t2).atan2(d.dot(t1));
                *v = if ang < r * (1.0 + wobble * (lobes * phi).sin()) {
                    0.0
                } else {
                    1.0
                };
            }
            self.selector.select(&self.f, &params)
        })
    }
}
