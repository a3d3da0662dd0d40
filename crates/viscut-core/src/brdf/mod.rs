//! BRDF models, evaluated at render time (METHOD.md, "Shading": f_r is evaluated at
//! render time, so the BRDF can be changed freely).
//!
//! Like pbrt-v4's closed set of BxDFs dispatched without virtual calls, [`Brdf`] is an
//! enum over the models, one file each:
//!
//! | model | file | parameters |
//! |---|---|---|
//! | Lambert | `lambert.rs` | `albedo` |
//! | Blinn-Phong, normalised | `blinn_phong.rs` | `diffuse`, `specular`, `exponent` α |
//! | Phong, normalised | `phong.rs` | `diffuse`, `specular`, `exponent` α |
//! | Ward, isotropic | `ward.rs` | `diffuse`, `specular`, `roughness` α |
//! | GGX microfacet | `ggx.rs` | `diffuse`, `f0`, `roughness` |
//! | glTF metallic-roughness | `metallic_roughness.rs` | `base_color`, `metallic`, `roughness` |
//! | unlit (glTF `KHR_materials_unlit`) | `unlit.rs` | `color` |
//!
//! Every model is affine in its base colour (the first colour in the table), so a
//! per-vertex albedo a multiplies it exactly: f_r(c ⊙ a) = f_r(0) + (c ⊙ a) ⊙
//! (f_r(1) − f_r(0)) per channel ([`Brdf::with_base`], used by the engine's shading).
//!
//! Every model exposes its editable parameters through one visitor
//! ([`ParamVisitor`], the pattern of Mitsuba 3's `traverse`), which is how the viewer
//! builds its material panel and how the command line sets parameters by name.
//!
//! Conventions: all vectors are unit and in world space; n is the shading normal, ω_i
//! points towards the light and ω_o towards the viewer; f_r excludes the cosine, which
//! the visibility cuts carry (Ṽ = V · max(0, n·ω)). A viewer below the surface is
//! treated as grazing (cos θ_o is clamped to 10⁻⁴), so back-facing vertices stay finite.

mod blinn_phong;
mod ggx;
mod lambert;
mod metallic_roughness;
mod phong;
mod unlit;
mod ward;

pub use blinn_phong::{
    BlinnPhong, Normalisation as BlinnPhongNormalisation,
    normalisation as blinn_phong_normalisation,
};
pub use ggx::{Ggx, ggx_d};
pub use lambert::Lambert;
pub use metallic_roughness::{MIN_ROUGHNESS, MetallicRoughness};
pub use phong::Phong;
pub use unlit::Unlit;
pub use ward::Ward;

use glam::Vec3;

use crate::error::CoreError;
use crate::lanes::{LANES, Lanes};

/// The smallest cos θ_o a model works with.
pub(crate) const MIN_COS: f32 = 1e-4;

/// A BRDF model with its parameters.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Brdf {
    /// Lambertian diffuse.
    Lambert(Lambert),
    /// Normalised Blinn-Phong.
    BlinnPhong(BlinnPhong),
    /// Normalised (modified) Phong.
    Phong(Phong),
    /// Isotropic Ward, in its bounded-albedo form.
    Ward(Ward),
    /// GGX microfacet.
    Ggx(Ggx),
    /// glTF 2.0's metallic-roughness model.
    MetallicRoughness(MetallicRoughness),
    /// Unlit: its colour, whatever the light.
    Unlit(Unlit),
}

impl Default for Brdf {
    fn default() -> Self {
        Brdf::Lambert(Lambert::default())
    }
}

/// What a model does: evaluate, and show its parameters.
pub trait BrdfModel: Clone {
    /// The same model with the viewer's and normal's terms computed once, for
    /// evaluating many light directions at one vertex.
    type Prepared: PreparedBrdf;

    /// f_r(ω_i, ω_o) at a point with normal n (no cosine).
    fn eval(&self, n: Vec3, wi: Vec3, wo: Vec3) -> Vec3 {
        self.prepare(n, wo).eval(wi)
    }

    /// Precomputes what depends only on n and ω_o.
    fn prepare(&self, n: Vec3, wo: Vec3) -> Self::Prepared;

    /// Offers every editable parameter to `v`.
    fn visit(&mut self, v: &mut dyn ParamVisitor);
}

/// f_r for a fixed n and ω_o.
pub trait PreparedBrdf {
    /// f_r(ω_i, ω_o).
    fn eval(&self, wi: Vec3) -> Vec3;
    /// `Some(f)` when f_r is the same for every ω_i (Lambert), so shading can sum the
    /// lighting first and multiply once.
    fn constant(&self) -> Option<Vec3> {
        None
    }
    /// f_r at [`LANES`] directions at once: `w` holds their x, y and z lanes, `f`
    /// receives the red, green and blue lanes. The models write this as loops over the
    /// lanes without branches (vectorised by the compiler) with the same formula as
    /// [`PreparedBrdf::eval`], powers and exponentials through [`crate::lanes`]; this
    /// default evaluates lane by lane.
    #[inline(always)]
    fn eval_lanes(&self, w: &[Lanes; 3], f: &mut [Lanes; 3]) {
        for j in 0..LANES {
            let r = self.eval(Vec3::new(w[0][j], w[1][j], w[2][j]));
            f[0][j] = r.x;
            f[1][j] = r.y;
            f[2][j] = r.z;
        }
    }
}

/// `f[c][j] = base[c] + scale[c] · s[j]`: a diffuse term plus a coloured lobe of
/// per-lane strength s.
#[inline(always)]
pub(crate) fn lanes_diffuse_plus(base: Vec3, scale: Vec3, s: &Lanes, f: &mut [Lanes; 3]) {
    for (c, fc) in f.iter_mut().enumerate() {
        let (b, k) = (base[c], scale[c]);
        for j in 0..LANES {
            fc[j] = b + k * s[j];
        }
    }
}

/// `1 / |h|` per lane for h's squared length `len2`, or 0 where it is not finite: the
/// lane form of `normalize_or_zero`.
#[inline(always)]
pub(crate) fn lanes_inv_length(len2: f32) -> f32 {
    let inv = 1.0 / len2.sqrt();
    if inv < f32::INFINITY { inv } else { 0.0 }
}

/// A scalar parameter offered to a visitor.
#[derive(Debug)]
pub struct ScalarParam<'a> {
    /// Parameter name.
    pub name: &'static str,
    /// The value, to read or edit.
    pub value: &'a mut f32,
    /// Smallest allowed value.
    pub min: f32,
    /// Largest allowed value.
    pub max: f32,
    /// Whether a slider should move logarithmically.
    pub logarithmic: bool,
}

/// Receives a model's parameters (Mitsuba 3's `traverse` pattern).
pub trait ParamVisitor {
    /// A scalar parameter.
    fn scalar(&mut self, p: ScalarParam<'_>);
    /// An RGB colour parameter in [0, 1]³.
    fn color(&mut self, name: &'static str, value: &mut [f32; 3]);
}

/// The value of a parameter, for setting by name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// A scalar.
    Scalar(f32),
    /// A colour.
    Color([f32; 3]),
}

#[derive(Default)]
struct RangeCheck {
    result: Option<CoreError>,
}

impl ParamVisitor for RangeCheck {
    fn scalar(&mut self, p: ScalarParam<'_>) {
        if self.result.is_none() && !(p.value.is_finite() && *p.value >= p.min && *p.value <= p.max)
        {
            self.result = Some(CoreError::InvalidParameter(format!(
                "BRDF parameter {} = {} is outside [{}, {}]",
                p.name, p.value, p.min, p.max
            )));
        }
    }
    fn color(&mut self, name: &'static str, value: &mut [f32; 3]) {
        if self.result.is_none()
            && value
                .iter()
                .any(|c| !(c.is_finite() && (0.0..=1.0).contains(c)))
        {
            self.result = Some(CoreError::InvalidParameter(format!(
                "BRDF colour {name} = {value:?} is outside [0, 1]"
            )));
        }
    }
}

struct Setter<'a> {
    name: &'a str,
    value: ParamValue,
    found: Option<Result<(), CoreError>>,
}

impl ParamVisitor for Setter<'_> {
    fn scalar(&mut self, p: ScalarParam<'_>) {
        if p.name != self.name {
            return;
        }
        self.found = Some(match self.value {
            ParamValue::Scalar(v) if v.is_finite() && v >= p.min && v <= p.max => {
                *p.value = v;
                Ok(())
            }
            ParamValue::Scalar(v) => Err(CoreError::InvalidParameter(format!(
                "{} = {v} is outside [{}, {}]",
                p.name, p.min, p.max
            ))),
            ParamValue::Color(_) => Err(CoreError::InvalidParameter(format!(
                "{} is a number, not a colour",
                p.name
            ))),
        });
    }
    fn color(&mut self, name: &'static str, value: &mut [f32; 3]) {
        if name != self.name {
            return;
        }
        self.found = Some(match self.value {
            ParamValue::Color(c) if c.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x)) => {
                *value = c;
                Ok(())
            }
            ParamValue::Color(c) => Err(CoreError::InvalidParameter(format!(
                "{name} = {c:?} is outside [0, 1]"
            ))),
            ParamValue::Scalar(v) => {
                if (0.0..=1.0).contains(&v) {
                    *value = [v; 3];
                    Ok(())
                } else {
                    Err(CoreError::InvalidParameter(format!(
                        "{name} = {v} is outside [0, 1]"
                    )))
                }
            }
        });
    }
}

struct Names(Vec<&'static str>);

impl ParamVisitor for Names {
    fn scalar(&mut self, p: ScalarParam<'_>) {
        self.0.push(p.name);
    }
    fn color(&mut self, name: &'static str, _: &mut [f32; 3]) {
        self.0.push(name);
    }
}

macro_rules! each_model {
    ($self:expr, $m:ident => $body:expr) => {
        match $self {
            Brdf::Lambert($m) => $body,
            Brdf::BlinnPhong($m) => $body,
            Brdf::Phong($m) => $body,
            Brdf::Ward($m) => $body,
            Brdf::Ggx($m) => $body,
            Brdf::MetallicRoughness($m) => $body,
            Brdf::Unlit($m) => $body,
        }
    };
}
pub(crate) use each_model;

impl Brdf {
    /// Names of the models, as the scene file and command line spell them.
    pub const MODELS: [&'static str; 7] = [
        "lambert",
        "blinn-phong",
        "phong",
        "ward",
        "ggx",
        "metallic-roughness",
        "unlit",
    ];

    /// The model's name.
    pub fn name(&self) -> &'static str {
        match self {
            Brdf::Lambert(_) => "lambert",
            Brdf::BlinnPhong(_) => "blinn-phong",
            Brdf::Phong(_) => "phong",
            Brdf::Ward(_) => "ward",
            Brdf::Ggx(_) => "ggx",
            Brdf::MetallicRoughness(_) => "metallic-roughness",
            Brdf::Unlit(_) => "unlit",
        }
    }

    /// A model with its default parameters, by name.
    pub fn by_name(name: &str) -> Result<Self, CoreError> {
        Ok(match name {
            "lambert" => Brdf::Lambert(Lambert::default()),
            "blinn-phong" => Brdf::BlinnPhong(BlinnPhong::default()),
            "phong" => Brdf::Phong(Phong::default()),
            "ward" => Brdf::Ward(Ward::default()),
            "ggx" => Brdf::Ggx(Ggx::default()),
            "metallic-roughness" => Brdf::MetallicRoughness(MetallicRoughness::default()),
            "unlit" => Brdf::Unlit(Unlit::default()),
            _ => {
                return Err(CoreError::InvalidParameter(format!(
                    "unknown BRDF model {name:?} (expected one of {})",
                    Self::MODELS.join(", ")
                )));
            }
        })
    }

    /// Switches to another model, keeping the base colour.
    pub fn with_model(&self, name: &str) -> Result<Self, CoreError> {
        Ok(Self::by_name(name)?.with_base(self.diffuse()))
    }

    /// The base colour: the albedo for Lambert, the diffuse colour of the other
    /// reflection models, `base_color` for metallic-roughness, `color` for unlit.
    pub fn diffuse(&self) -> [f32; 3] {
        *self.clone().base_mut()
    }

    /// The same model with the base colour `c` (see [`Brdf::diffuse`]). Every model is
    /// affine in it, which is how a per-vertex albedo is applied exactly.
    pub fn with_base(&self, c: [f32; 3]) -> Self {
        let mut b = self.clone();
        *b.base_mut() = c;
        b
    }

    fn base_mut(&mut self) -> &mut [f32; 3] {
        match self {
            Brdf::Lambert(m) => &mut m.albedo,
            Brdf::BlinnPhong(m) => &mut m.diffuse,
            Brdf::Phong(m) => &mut m.diffuse,
            Brdf::Ward(m) => &mut m.diffuse,
            Brdf::Ggx(m) => &mut m.diffuse,
            Brdf::MetallicRoughness(m) => &mut m.base_color,
            Brdf::Unlit(m) => &mut m.color,
        }
    }

    /// The radiance the surface shows by itself: the colour of an unlit material,
    /// zero for every reflection model.
    pub fn emitted(&self) -> Vec3 {
        match self {
            Brdf::Unlit(u) => Vec3::from(u.color),
            _ => Vec3::ZERO,
        }
    }

    /// f_r(ω_i, ω_o) at normal n.
    pub fn eval(&self, n: Vec3, wi: Vec3, wo: Vec3) -> Vec3 {
        each_model!(self, m => m.eval(n, wi, wo))
    }

    /// Offers every editable parameter to `v`.
    pub fn visit(&mut self, v: &mut dyn ParamVisitor) {
        each_model!(self, m => m.visit(v))
    }

    /// Names of the model's parameters.
    pub fn param_names(&self) -> Vec<&'static str> {
        let mut n = Names(Vec::new());
        self.clone().visit(&mut n);
        n.0
    }

    /// Sets a parameter by name, checking its range.
    pub fn set(&mut self, name: &str, value: ParamValue) -> Result<(), CoreError> {
        let mut s = Setter {
            name,
            value,
            found: None,
        };
        self.visit(&mut s);
        s.found.unwrap_or_else(|| {
            Err(CoreError::InvalidParameter(format!(
                "{} has no parameter {name:?} (it has {})",
                self.name(),
                self.param_names().join(", ")
            )))
        })
    }

    /// Checks every parameter is within its range.
    pub fn validate(&self) -> Result<(), CoreError> {
        let mut c = RangeCheck::default();
        self.clone().visit(&mut c);
        c.result.map_or(Ok(()), Err)
    }
}

/// Reflection of `v` about `n`: 2 (n·v) n − v.
#[inline(always)]
pub(crate) fn reflect(v: Vec3, n: Vec3) -> Vec3 {
    2.0 * n.dot(v) * n - v
}

#[cfg(test)]
mod tests;
