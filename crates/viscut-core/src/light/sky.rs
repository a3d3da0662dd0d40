//! The built-in procedural sky: a sharp sun disc (its rim supersampled 8 × 8) over a
//! horizon-to-zenith gradient and a dark ground, rendered into an [`EnvMap`].

use glam::Vec3;
use rayon::prelude::*;

use super::env_map::{EnvMap, Rgb, spherical_direction};
use crate::error::CoreError;

/// Parameters of the built-in procedural sky: a sharp sun over a sky gradient and a
/// dark ground.
///
/// | name | default | meaning |
/// |---|---|---|
/// | `sun_elevation` | 35° | sun height above the horizon, degrees |
/// | `sun_azimuth` | 60° | sun azimuth φ, degrees (map convention) |
/// | `sun_radius` | 1.5° | sun angular radius, degrees (≈ 8 texels across at 1024 × 512) |
/// | `sun_radiance` | 2,000 | sun radiance (per channel, times `sun_color`) |
/// | `sun_color` | (1, 0.95, 0.85) | sun tint |
/// | `zenith` | (0.25, 0.45, 0.95) | sky radiance straight up |
/// | `horizon` | (0.85, 0.9, 1.0) | sky radiance at the horizon |
/// | `ground` | (0.12, 0.12, 0.12) | radiance from below the horizon |
/// | `width` | 1024 | map width (height is half) |
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SkyParams {
    /// Sun elevation, degrees.
    pub sun_elevation: f32,
    /// Sun azimuth, degrees.
    pub sun_azimuth: f32,
    /// Sun angular radius, degrees.
    pub sun_radius: f32,
    /// Sun radiance.
    pub sun_radiance: f32,
    /// Sun tint.
    pub sun_color: Rgb,
    /// Sky radiance at the zenith.
    pub zenith: Rgb,
    /// Sky radiance at the horizon.
    pub horizon: Rgb,
    /// Radiance from below the horizon.
    pub ground: Rgb,
    /// Map width in texels.
    pub width: usize,
}

impl Default for SkyParams {
    fn default() -> Self {
        Self {
            sun_elevation: 35.0,
            sun_azimuth: 60.0,
            sun_radius: 1.5,
            sun_radiance: 2000.0,
            sun_color: [1.0, 0.95, 0.85],
            zenith: [0.25, 0.45, 0.95],
            horizon: [0.85, 0.9, 1.0],
            ground: [0.12, 0.12, 0.12],
            width: 1024,
        }
    }
}

impl SkyParams {
    /// A sky with only the sun (everything else black), for analytic tests.
    pub fn sun_only(elevation: f32, azimuth: f32, radius: f32, radiance: f32) -> Self {
        Self {
            sun_elevation: elevation,
            sun_azimuth: azimuth,
            sun_radius: radius,
            sun_radiance: radiance,
            sun_color: [1.0; 3],
            zenith: [0.0; 3],
            horizon: [0.0; 3],
            ground: [0.0; 3],
            ..Self::default()
        }
    }

    /// Unit direction towards the sun's centre.
    pub fn sun_direction(&self) -> Vec3 {
        let theta = (90.0 - self.sun_elevation).to_radians();
        spherical_direction(theta, self.sun_azimuth.to_radians())
    }

    /// Refuses parameters that make no sky: the error names the parameter, its value
    /// and the range.
    pub fn validate(&self) -> Result<(), CoreError> {
        let bad = |m: String| Err(CoreError::InvalidEnvironment(m));
        if !(self.width >= 8 && self.width <= 16384 && self.width.is_multiple_of(2)) {
            return bad(format!(
                "sky width must be even and within 8..=16384, got {}",
                self.width
            ));
        }
        if !(self.sun_elevation >= -90.0 && self.sun_elevation <= 90.0) {
            return bad(format!(
                "sun_elevation must be within -90°..=90°, got {}",
                self.sun_elevation
            ));
        }
        if !self.sun_azimuth.is_finite() {
            return bad(format!(
                "sun_azimuth must be finite, got {}",
                self.sun_azimuth
            ));
        }
        if !(self.sun_radius > 0.0 && self.sun_radius < 45.0) {
            return bad(format!(
                "sun_radius must be within (0°, 45°), got {}",
                self.sun_radius
            ));
        }
        let radiances = [
            ("sun_radiance", vec![self.sun_radiance]),
            ("sun_color", self.sun_color.to_vec()),
            ("zenith", self.zenith.to_vec()),
            ("horizon", self.horizon.to_vec()),
            ("ground", self.ground.to_vec()),
        ];
        for (name, v) in radiances {
            if v.iter().any(|c| !(c.is_finite() && *c >= 0.0 && *c <= 1e9)) {
                return bad(format!("{name} must be within 0..=1e9, got {v:?}"));
            }
        }
        Ok(())
    }

    /// Renders the sky into a map. Texels on the sun's rim are supersampled 8 × 8, so
    /// the disc's energy is right to a fraction of a percent.
    pub fn render(&self) -> Result<EnvMap, CoreError> {
        self.validate()?;
        let (w, h) = (self.width, self.width / 2);
        let sun = self.sun_direction();
        let cos_r = self.sun_radius.to_radians().cos();
        let texel_r = std::f32::consts::PI / h as f32;
        let texels: Vec<Rgb> = (0..h * w)
            .into_par_iter()
            .map(|i| {
                let (r, c) = (i / w, i % w);
                let phi = std::f32::consts::TAU * (c as f32 + 0.5) / w as f32;
                let theta = std::f32::consts::PI * (r as f32 + 0.5) / h as f32;
                let d = spherical_direction(theta, phi);
                let mut out = self.sky(d);
                // Sun coverage of this texel.
                let ang = d.dot(sun).clamp(-1.0, 1.0).acos();
                let rim = self.sun_radius.to_radians() + 1.5 * texel_r;
                if ang < rim {
                    let mut inside = 0;
                    let ss = 8;
                    for a in 0..ss {
                        for b in 0..ss {
                            let ph = std::f32::consts::TAU
                                * (c as f32 + (b as f32 + 0.5) / ss as f32)
                                / w as f32;
                            let th = std::f32::consts::PI
                                * (r as f32 + (a as f32 + 0.5) / ss as f32)
                                / h as f32;
                            if spherical_direction(th, ph).dot(sun) >= cos_r {
                                inside += 1;
                            }
                        }
                    }
                    let f = inside as f32 / (ss * ss) as f32;
                    for k in 0..3 {
                        out[k] = out[k] * (1.0 - f) + f * self.sun_radiance * self.sun_color[k];
                    }
                }
                out
            })
            .collect();
        Ok(EnvMap::new(w, h, texels)?.0)
    }

    fn sky(&self, d: Vec3) -> Rgb {
        if d.y < 0.0 {
            return self.ground;
        }
        // Horizon to zenith by the elevation's sine, with a soft horizon band.
        let t = d.y.clamp(0.0, 1.0).powf(0.6);
        let mut o = [0.0; 3];
        for k in 0..3 {
            o[k] = self.horizon[k] * (1.0 - t) + self.zenith[k] * t;
        }
        o
    }

    /// Analytic irradiance of the sun disc on a plane facing `normal` (unoccluded, disc
    /// wholly above the plane's horizon): π L sin²(δ) cos θ.
    pub fn sun_irradiance(&self, normal: Vec3) -> f32 {
        let s = self.sun_radius.to_radians().sin();
        std::f32::consts::PI * self.sun_radiance * s * s * normal.dot(self.sun_direction()).max(0.0)
    }
}
