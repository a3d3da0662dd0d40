//! Scene edits from the command line: move and turn objects, set material parameters,
//! turn the lighting. Materials, lighting and image settings are applied to the scene
//! before it is built; moves and turns are applied to the built engine, as the viewer moves objects, so that
//! a move in any direction reuses the data the scene's own placement made (a ground
//! field stays the one of the file's ground plane; off that plane the ground's vertices
//! use the spheres, docs/DESIGN.md "Ground fields") and never starts a precomputation.

use anyhow::{Context, Result, anyhow, bail};
use glam::{Quat, Vec3};
use viscut_core::brdf::ParamValue;
use viscut_scene::rotation::RotationSpec;
use viscut_scene::scene::Scene;

/// Edits of a scene.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Edits {
    /// Move an object: NAME=X,Y,Z (its translation; NAME or its index).
    #[arg(long = "move", value_name = "NAME=X,Y,Z")]
    pub moves: Vec<String>,
    /// Turn an object: NAME=DEGREES (about +Y, right-handed: counter-clockwise seen
    /// from above) or NAME=X,Y,Z:DEGREES (about that axis); replaces its rotation, and
    /// like a move is applied to the built engine (no precomputation).
    #[arg(long = "turn", value_name = "NAME=DEGREES", allow_hyphen_values = true)]
    pub turns: Vec<String>,
    /// Set a material parameter: NAME.PARAM=VALUE (VALUE a number or R,G,B;
    /// NAME.model=blinn-phong switches the model).
    #[arg(long = "set", value_name = "NAME.PARAM=VALUE")]
    pub sets: Vec<String>,
    /// Rotate the environment about the vertical axis, degrees, right-handed about +Y
    /// (counter-clockwise seen from above, as Mitsuba 3); replaces the scene's.
    #[arg(long, value_name = "DEGREES", allow_negative_numbers = true)]
    pub rotate: Option<f32>,
    /// Scale the environment's radiance (replaces the scene's).
    #[arg(long, allow_negative_numbers = true)]
    pub intensity: Option<f32>,
    /// Image width (replaces the scene's).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height (replaces the scene's).
    #[arg(long)]
    pub height: Option<u32>,
    /// Supersamples per side of a pixel, 1..=8 (replaces the scene's).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Exposure in EV stops (replaces the scene's).
    #[arg(long, allow_negative_numbers = true)]
    pub exposure: Option<f32>,
}

fn floats(s: &str) -> Result<Vec<f32>> {
    s.split(',')
        .map(|x| {
            x.trim()
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| anyhow!("{x:?} is not a finite number"))
        })
        .collect()
}

fn one_float(s: &str) -> Result<f32> {
    match floats(s)?[..] {
        [x] => Ok(x),
        _ => bail!("{s:?} is not one number"),
    }
}

/// The index of the object called `name` (or numbered so).
pub fn find_object(scene: &Scene, name: &str) -> Result<usize> {
    if let Some(i) = (0..scene.file.objects.len()).find(|&i| scene.object_name(i) == name) {
        return Ok(i);
    }
    if let Ok(i) = name.parse::<usize>()
        && i < scene.file.objects.len()
    {
        return Ok(i);
    }
    let names: Vec<String> = (0..scene.file.objects.len())
        .map(|i| scene.object_name(i))
        .collect();
    Err(anyhow!(
        "no object {name:?} in the scene (it has {})",
        names.join(", ")
    ))
}

impl Edits {
    /// The moves, checked against the scene: (object index, its new translation), in the
    /// order given (a later move of the same object wins).
    pub fn moves(&self, scene: &Scene) -> Result<Vec<(usize, Vec3)>> {
        self.moves
            .iter()
            .map(|m| {
                let (name, xyz) = m
                    .split_once('=')
                    .ok_or_else(|| anyhow!("--move {m:?}: expected NAME=X,Y,Z"))?;
                let v = floats(xyz).with_context(|| format!("--move {m:?}"))?;
                if v.len() != 3 || v.iter().any(|c| !c.is_finite()) {
                    bail!("--move {m:?}: expected three finite numbers");
                }
                Ok((find_object(scene, name)?, Vec3::new(v[0], v[1], v[2])))
            })
            .collect()
    }

    /// The turns, checked against the scene: (object index, its new rotation), in the
    /// order given.
    pub fn turns(&self, scene: &Scene) -> Result<Vec<(usize, Quat)>> {
        self.turns
            .iter()
            .map(|m| {
                let (name, spec) = m.split_once('=').ok_or_else(|| {
                    anyhow!("--turn {m:?}: expected NAME=DEGREES or NAME=X,Y,Z:DEGREES")
                })?;
                let rotation = match spec.split_once(':') {
                    None => {
                        RotationSpec::yaw(one_float(spec).with_context(|| format!("--turn {m:?}"))?)
                    }
                    Some((axis, deg)) => {
                        let a = floats(axis).with_context(|| format!("--turn {m:?}"))?;
                        let [x, y, z] = a[..] else {
                            bail!("--turn {m:?}: an axis is three numbers X,Y,Z");
                        };
                        RotationSpec::Axis {
                            axis: [x, y, z],
                            degrees: one_float(deg).with_context(|| format!("--turn {m:?}"))?,
                        }
                    }
                };
                rotation
                    .validate()
                    .map_err(|e| anyhow!("--turn {m:?}: {e}"))?;
                let i = find_object(scene, name)?;
                if scene.file.objects[i].is_ground() && !rotation.is_upright() {
                    bail!("--turn {m:?}: a ground turns about +Y only");
                }
                Ok((i, rotation.to_quat()))
            })
            .collect()
    }

    /// Applies the edits other than moves and turns to the scene, and checks the moves
    /// and turns (which [`Edits::moves`] and [`Edits::turns`] give, for the built
    /// engine).
    pub fn apply(&self, scene: &mut Scene) -> Result<()> {
        self.moves(scene)?;
        self.turns(scene)?;
        for s in &self.sets {
            let (lhs, value) = s
                .split_once('=')
                .ok_or_else(|| anyhow!("--set {s:?}: expected NAME.PARAM=VALUE"))?;
            let (name, param) = lhs
                .rsplit_once('.')
                .ok_or_else(|| anyhow!("--set {s:?}: expected NAME.PARAM=VALUE"))?;
            let i = find_object(scene, name)?;
            let material = &mut scene.file.objects[i].material;
            if param == "model" {
                *material = material.with_model(value.trim())?;
                continue;
            }
            let v = floats(value).with_context(|| format!("--set {s:?}"))?;
            let pv = match v.as_slice() {
                [x] => ParamValue::Scalar(*x),
                [r, g, b] => ParamValue::Color([*r, *g, *b]),
                _ => bail!("--set {s:?}: a value is one number or R,G,B"),
            };
            material
                .set(param, pv)
                .with_context(|| format!("--set {s:?}"))?;
        }
        let env = &mut scene.file.environment;
        if let Some(r) = self.rotate {
            if !r.is_finite() {
                bail!("--rotate must be a finite angle in degrees, got {r}");
            }
            env.rotation = r;
        }
        if let Some(k) = self.intensity {
            if !(0.0..=1e9).contains(&k) {
                bail!("--intensity must be within 0..=1e9, got {k}");
            }
            env.intensity = k;
        }
        let im = &mut scene.file.image;
        if let Some(w) = self.width {
            im.width = w;
        }
        if let Some(h) = self.height {
            im.height = h;
        }
        if let Some(s) = self.samples {
            im.samples = s;
        }
        if let Some(e) = self.exposure {
            viscut_scene::scene::check_exposure(e).map_err(|m| anyhow!("--exposure: {m}"))?;
            im.exposure = e;
        }
        im.size()
            .check()
            .map_err(|m| anyhow!("--width/--height/--samples: {m}"))?;
        Ok(())
    }
}
