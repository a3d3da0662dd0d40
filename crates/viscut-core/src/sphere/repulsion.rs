//! Point repulsion (see [`crate::sphere`], "Generation"): a Fibonacci lattice, turned by
//! a random rotation and jittered, relaxed by Jacobi steps of the truncated potential
//! φ(d) = r_c/d + d/r_c − 2 (d < r_c), with the force
//! F_i = Σ_j (r_c/d_ij² − 1/r_c) · (p_i − p_j)/d_ij projected on the tangent plane.

use glam::{DVec3, Vec3};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

use super::grid::{SphereGrid, mean_spacing};
use crate::error::CoreError;

/// Smallest supported log2 of the direction count.
pub const MIN_LOG2_N: u32 = 6;
/// Largest supported log2 of the direction count.
pub const MAX_LOG2_N: u32 = 16;

/// Parameters of the point-repulsion generator.
///
/// | name | default | meaning |
/// |---|---|---|
/// | `log2_n` | 15 | N = 2^log2_n directions (6..=16; the paper uses 15 or 16) |
/// | `seed` | 1 | seed of the initial rotation and jitter |
/// | `iterations` | 30 | repulsion iterations (more makes lattice defects sharper, not the set more even: see `docs/BENCHMARKS.md`) |
/// | `cutoff` | 2.5 | cut-off radius of the repulsion, in mean spacings |
/// | `step` | 0.12 | step factor η |
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RepulsionParams {
    /// N = 2^log2_n directions.
    pub log2_n: u32,
    /// Seed of the initial rotation and jitter.
    pub seed: u64,
    /// Number of repulsion iterations.
    pub iterations: u32,
    /// Cut-off radius in mean spacings a = √(4π/N).
    pub cutoff: f64,
    /// Step factor η of the gradient step.
    pub step: f64,
}

impl Default for RepulsionParams {
    fn default() -> Self {
        Self {
            log2_n: 15,
            seed: 1,
            iterations: 30,
            cutoff: 2.5,
            step: 0.12,
        }
    }
}

impl RepulsionParams {
    /// Default parameters for N = 2^log2_n directions.
    pub fn with_log2_n(log2_n: u32) -> Self {
        Self {
            log2_n,
            ..Self::default()
        }
    }

    /// Number of directions N.
    pub fn count(&self) -> usize {
        1usize << self.log2_n
    }

    fn validate(&self) -> Result<(), CoreError> {
        if !(MIN_LOG2_N..=MAX_LOG2_N).contains(&self.log2_n) {
            return Err(CoreError::InvalidParameter(format!(
                "log2 of the direction count must be in {MIN_LOG2_N}..={MAX_LOG2_N}, got {}",
                self.log2_n
            )));
        }
        if !(self.cutoff >= 1.0 && self.cutoff <= 6.0) {
            return Err(CoreError::InvalidParameter(format!(
                "repulsion cut-off must be within 1..=6 mean spacings, got {}",
                self.cutoff
            )));
        }
        if !(self.step > 0.0 && self.step <= 1.0) {
            return Err(CoreError::InvalidParameter(format!(
                "repulsion step must be within (0, 1], got {}",
                self.step
            )));
        }
        Ok(())
    }
}

/// Generates N = 2^k evenly spread unit directions by point repulsion.
///
/// Deterministic: the same parameters give the same directions, bit for bit.
pub fn generate_directions(params: &RepulsionParams) -> Result<Vec<Vec3>, CoreError> {
    params.validate()?;
    let n = params.count();
    let a = mean_spacing(n);
    let rc = params.cutoff * a;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(params.seed);

    // Fibonacci lattice, turned by a random rotation, jittered by a/5.
    let rotation = random_rotation(&mut rng);
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut pts: Vec<DVec3> = (0..n)
        .map(|i| {
            let y = 1.0 - (2.0 * i as f64 + 1.0) / n as f64;
            let r = (1.0 - y * y).max(0.0).sqrt();
            let phi = golden * i as f64;
            let p = DVec3::new(r * phi.cos(), y, r * phi.sin());
            let jitter = DVec3::new(
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
            ) * (0.4 * a);
            (rotation * p + jitter).normalize()
        })
        .collect();

    let tau = params.step * a * a * a / rc;
    let cap = 0.25 * a;
    let mut next = vec![DVec3::ZERO; n];
    for _ in 0..params.iterations {
        let grid = SphereGrid::new_f64(&pts, rc);
        next.par_iter_mut().enumerate().for_each(|(i, out)| {
            let p = pts[i];
            let mut f = DVec3::ZERO;
            grid.for_each_near_f64(p, |j| {
                if j as usize == i {
                    return;
                }
                let d = p - pts[j as usize];
                let dist2 = d.length_squared();
                if dist2 >= rc * rc || dist2 == 0.0 {
                    return;
                }
                let dist = dist2.sqrt();
                f += d * ((rc / dist2 - 1.0 / rc) / dist);
            });
            let f_tan = f - p * f.dot(p);
            let mut step = f_tan * tau;
            let len = step.length();
            if len > cap {
                step *= cap / len;
            }
            *out = (p + step).normalize();
        });
        std::mem::swap(&mut pts, &mut next);
    }
    Ok(pts.into_iter().map(|p| p.as_vec3().normalize()).collect())
}

fn random_rotation(rng: &mut rand_pcg::Pcg64) -> glam::DMat3 {
    // Uniform random rotation from a uniform unit quaternion (Shoemake).
    let u1: f64 = rng.random();
    let u2: f64 = rng.random::<f64>() * std::f64::consts::TAU;
    let u3: f64 = rng.random::<f64>() * std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = glam::DQuat::from_xyzw(a * u2.sin(), a * u2.cos(), b * u3.sin(), b * u3.cos());
    glam::DMat3::from_quat(q.normalize())
}
