//! The tables of a scene file (TOML) other than its objects: camera, image,
//! environment, and the file as a whole ([`SceneFile`]). Every table has defaults and
//! refuses unknown keys; the objects are in [`crate::object`].

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use viscut_core::light::SkyParams;
use viscut_render::image_io::Tonemap;
use viscut_render::raster::ImageSize;

use crate::object::{ObjectKeys, ObjectSpec};
use crate::overrides::PrecomputeOverrides;

/// The camera.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSpec {
    /// Eye position; `None` frames the objects.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<[f32; 3]>,
    /// Point looked at; `None` looks at the objects' centre.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<[f32; 3]>,
    /// Up direction.
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov: f32,
}

impl CameraSpec {
    /// Refuses a camera that cannot look anywhere: a non-finite position, target or up,
    /// a target at the eye, or an up of length zero. The error names the key. (An up
    /// along the line of sight is corrected, with a warning, when the camera is made.)
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let finite = |v: &[f32; 3]| v.iter().all(|c| c.is_finite() && c.abs() <= 1e8);
        for (key, v) in [
            ("camera.position", self.position),
            ("camera.target", self.target),
            ("camera.up", Some(self.up)),
        ] {
            if let Some(v) = v
                && !finite(&v)
            {
                return Err((key, format!("must be finite and within ±1e8, got {v:?}")));
            }
        }
        if let (Some(p), Some(t)) = (self.position, self.target)
            && p == t
        {
            return Err((
                "camera.target",
                format!("the target {t:?} is the camera's position"),
            ));
        }
        if self.up.iter().all(|c| *c == 0.0) {
            return Err(("camera.up", "up must not be [0, 0, 0]".into()));
        }
        Ok(())
    }
}

impl Default for CameraSpec {
    fn default() -> Self {
        Self {
            position: None,
            target: None,
            up: [0.0, 1.0, 0.0],
            fov: 40.0,
        }
    }
}

/// The output image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImageSpec {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Exposure in EV stops (×2^exposure before tone mapping).
    pub exposure: f32,
    /// Tone mapping for PNG.
    pub tonemap: Tonemap,
    /// Supersampling per axis (anti-aliasing).
    pub samples: u32,
}

impl ImageSpec {
    /// The size the rasteriser draws at: width, height and samples per axis.
    pub fn size(&self) -> ImageSize {
        ImageSize {
            width: self.width,
            height: self.height,
            samples: self.samples,
        }
    }
}

impl Default for ImageSpec {
    fn default() -> Self {
        Self {
            width: 960,
            height: 540,
            exposure: 0.0,
            tonemap: Tonemap::Aces,
            samples: 2,
        }
    }
}

/// The environment lighting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvSpec {
    /// An environment map file (.hdr or .exr), relative to the scene.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<PathBuf>,
    /// The built-in sky, used when there is no map.
    pub sky: SkyParams,
    /// Rotation about +Y, degrees, right-handed (counter-clockwise seen from above), as
    /// Mitsuba 3's `rotate([0, 1, 0], angle)`.
    pub rotation: f32,
    /// Radiance scale.
    pub intensity: f32,
    /// Draw the environment behind the objects.
    pub background: bool,
}

impl Default for EnvSpec {
    fn default() -> Self {
        Self {
            map: None,
            sky: SkyParams::default(),
            rotation: 0.0,
            intensity: 1.0,
            background: true,
        }
    }
}

/// A scene file: its objects checked ([`ObjectSpec`], the default) or as written
/// ([`SceneKeys`], what TOML is read into before the objects are checked).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneFile<O = ObjectSpec> {
    /// Camera.
    pub camera: CameraSpec,
    /// Image.
    pub image: ImageSpec,
    /// Environment.
    pub environment: EnvSpec,
    /// Precomputation.
    pub precompute: PrecomputeOverrides,
    /// Objects.
    #[serde(rename = "object")]
    pub objects: Vec<O>,
}

/// A scene file as read, its objects' keys not yet checked.
pub type SceneKeys = SceneFile<ObjectKeys>;

impl<O> Default for SceneFile<O> {
    fn default() -> Self {
        Self {
            camera: CameraSpec::default(),
            image: ImageSpec::default(),
            environment: EnvSpec::default(),
            precompute: PrecomputeOverrides::default(),
            objects: Vec::new(),
        }
    }
}
