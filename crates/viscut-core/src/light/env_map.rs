//! Equirectangular environment maps (METHOD.md, "Rendering", step 1; orientation in
//! the module docs of [`crate::light`]): texel (r, c) of a W × H map is the direction
//! with φ = 2π(c + ½)/W, θ = π(r + ½)/H, d = (sin φ sin θ, cos θ, −cos φ sin θ), and has
//! the exact solid angle (2π/W)(cos θ_top − cos θ_bottom).

use glam::Vec3;

use crate::error::CoreError;

/// Linear RGB.
pub type Rgb = [f32; 3];

/// An equirectangular environment map (linear RGB, row 0 up).
#[derive(Clone, Debug, PartialEq)]
pub struct EnvMap {
    width: usize,
    height: usize,
    texels: Vec<Rgb>,
}

impl EnvMap {
    /// A map from row-major texels. Non-finite texels are refused; negative ones (lossy
    /// compression ringing) are clamped to 0 and counted in the returned number.
    pub fn new(
        width: usize,
        height: usize,
        mut texels: Vec<Rgb>,
    ) -> Result<(Self, usize), CoreError> {
        if width < 2 || height < 1 || texels.len() != width * height {
            return Err(CoreError::InvalidEnvironment(format!(
                "{width} × {height} map with {} texels",
                texels.len()
            )));
        }
        let mut clamped = 0;
        for (i, t) in texels.iter_mut().enumerate() {
            for c in t.iter_mut() {
                if !c.is_finite() {
                    return Err(CoreError::InvalidEnvironment(format!(
                        "texel (row {}, column {}) is not finite",
                        i / width,
                        i % width
                    )));
                }
                if *c < 0.0 {
                    *c = 0.0;
                    clamped += 1;
                }
            }
        }
        Ok((
            Self {
                width,
                height,
                texels,
            },
            clamped,
        ))
    }

    /// Width in texels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Row-major texels.
    pub fn texels(&self) -> &[Rgb] {
        &self.texels
    }

    /// Texel at (row, column).
    pub fn texel(&self, row: usize, col: usize) -> Rgb {
        self.texels[row * self.width + col]
    }

    /// Direction of texel centre (row, column).
    pub fn texel_direction(&self, row: usize, col: usize) -> Vec3 {
        let phi = std::f32::consts::TAU * (col as f32 + 0.5) / self.width as f32;
        let theta = std::f32::consts::PI * (row as f32 + 0.5) / self.height as f32;
        spherical_direction(theta, phi)
    }

    /// Exact solid angle of a texel of `row`.
    pub fn texel_solid_angle(&self, row: usize) -> f64 {
        let h = self.height as f64;
        let (t0, t1) = (
            std::f64::consts::PI * row as f64 / h,
            std::f64::consts::PI * (row + 1) as f64 / h,
        );
        std::f64::consts::TAU / self.width as f64 * (t0.cos() - t1.cos())
    }

    /// ∫ L dω over the sphere, per channel.
    pub fn integral(&self) -> [f64; 3] {
        let mut s = [0.0f64; 3];
        for r in 0..self.height {
            let w = self.texel_solid_angle(r);
            for c in 0..self.width {
                let t = self.texel(r, c);
                for k in 0..3 {
                    s[k] += t[k] as f64 * w;
                }
            }
        }
        s
    }

    /// Radiance arriving from world direction `d` with the environment rotated by
    /// `rotation` radians about the vertical axis, right-handed about +Y (the module
    /// docs of [`crate::light`]; bilinear, for backgrounds).
    pub fn radiance(&self, d: Vec3, rotation: f32) -> Rgb {
        let d = d.normalize_or(Vec3::Y);
        let theta = d.y.clamp(-1.0, 1.0).acos();
        // The content now at world azimuth φ came from the map's azimuth φ + ψ.
        let phi = d.x.atan2(-d.z) + rotation;
        let u = (phi / std::f32::consts::TAU).rem_euclid(1.0) * self.width as f32 - 0.5;
        let v = (theta / std::f32::consts::PI) * self.height as f32 - 0.5;
        let (c0, tu) = (u.floor(), u - u.floor());
        let (r0, tv) = (v.floor(), v - v.floor());
        let col = |c: f32| (c as i64).rem_euclid(self.width as i64) as usize;
        let row = |r: f32| (r as i64).clamp(0, self.height as i64 - 1) as usize;
        let (ca, cb, ra, rb) = (col(c0), col(c0 + 1.0), row(r0), row(r0 + 1.0));
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            let top = self.texel(ra, ca)[k] * (1.0 - tu) + self.texel(ra, cb)[k] * tu;
            let bot = self.texel(rb, ca)[k] * (1.0 - tu) + self.texel(rb, cb)[k] * tu;
            *o = top * (1.0 - tv) + bot * tv;
        }
        out
    }

    /// Multiplies every texel by `s`.
    pub fn scale(&mut self, s: f32) {
        for t in &mut self.texels {
            for c in t.iter_mut() {
                *c *= s;
            }
        }
    }
}

/// The direction with polar angle θ (from +Y) and azimuth φ, in the map's convention.
pub fn spherical_direction(theta: f32, phi: f32) -> Vec3 {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new(sp * st, ct, -cp * st)
}
