//! Ground pixels shaded per pixel where shadows change within a triangle (issue 13,
//! "Crisp shadow edges"). A ground is shaded per vertex (METHOD.md, "Rendering") on a
//! regular grid, and its triangles interpolate the vertex colours: a cast shadow's
//! outline, which crosses a triangle in a line, is blurred over the triangle. Here the
//! image is drawn as usual and then, wherever a ground triangle's vertex colours differ
//! by more than a contrast (the brightest vertex's luminance over the darkest's, above
//! `1 + contrast`), every supersample it covers — and those of the triangles around its
//! vertices — is coloured by [`Engine::ground_point_colors`]: merged from the fields at
//! that very point and shaded, as a ground vertex there would be. Even areas keep their
//! interpolated colours, so the extra work follows the outlines' length, not the
//! image's area.

use glam::Vec3;

use super::{HdrImage, ImageSize, SurfaceSamples, downsample, draw_colors};
use crate::RenderError;
use crate::camera::Camera;
use crate::engine::{Engine, GroundPoint, PointParallax};

/// Which ground pixels are shaded per pixel (choice; docs/DESIGN.md).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GroundDetail {
    /// None: every ground pixel interpolates its triangle's vertex colours.
    Off,
    /// Those of triangles whose vertex colours differ by more than `contrast` (and of
    /// the triangles around their vertices).
    Outlines {
        /// The luminance ratio, minus 1, above which a triangle is refined.
        contrast: f32,
    },
    /// Every ground pixel.
    All,
}

impl GroundDetail {
    /// The default contrast of [`GroundDetail::Outlines`]: 10%.
    pub const DEFAULT_CONTRAST: f32 = 0.1;
    /// The default: triangles whose vertices differ by more than 10%.
    pub const DEFAULT: GroundDetail = GroundDetail::Outlines {
        contrast: Self::DEFAULT_CONTRAST,
    };
}

impl Default for GroundDetail {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What a detailed drawing did.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct DetailReport {
    /// Supersamples coloured per point.
    pub points: usize,
    /// Supersamples of grounds in the image.
    pub ground_samples: usize,
    /// Seconds spent on the points.
    pub seconds: f64,
}

/// Relative luminance of linear RGB (Rec. 709).
fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// Per vertex of every object: 1 where a ground triangle around it is to be refined
/// (its shading, the colour over the albedo factor, differs by more than the contrast
/// across the triangle).
fn refine_flags(engine: &Engine, detail: GroundDetail) -> Vec<Vec<Vec3>> {
    let colors = engine.all_colors();
    engine
        .objects()
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let mut flags = vec![Vec3::ZERO; o.mesh.positions.len()];
            if !o.is_ground() {
                return flags;
            }
            let contrast = match detail {
                GroundDetail::Off => return flags,
                GroundDetail::All => return vec![Vec3::ONE; flags.len()],
                GroundDetail::Outlines { contrast } => contrast,
            };
            // Shading, not texture: a vertex's colour over its albedo factor.
            let shade = |v: u32| {
                let c = colors[i][v as usize];
                match o.albedo.as_deref() {
                    Some(a) => c / a[v as usize].max(Vec3::splat(1e-3)),
                    None => c,
                }
            };
            for t in &o.mesh.triangles {
                let l = t.map(|v| luminance(shade(v)));
                let (lo, hi) = (l[0].min(l[1]).min(l[2]), l[0].max(l[1]).max(l[2]));
                if hi > (1.0 + contrast) * lo {
                    for v in t {
                        flags[*v as usize] = Vec3::ONE;
                    }
                }
            }
            flags
        })
        .collect()
}

/// Draws the engine's scene as [`super::draw`] does, with the ground pixels `detail`
/// names coloured per point, their brightest directions corrected for parallax as
/// `parallax` says.
pub fn draw_detailed(
    engine: &mut Engine,
    camera: &Camera,
    size: ImageSize,
    detail: GroundDetail,
    parallax: PointParallax,
) -> Result<(HdrImage, DetailReport), RenderError> {
    let flags = refine_flags(engine, detail);
    if !flags.iter().flatten().any(|f| f.x > 0.0) {
        // No ground, or no outline on any: the drawing as it was.
        return Ok((super::draw(engine, camera, size), DetailReport::default()));
    }
    let s = size.samples.max(1);
    let fine = ImageSize {
        width: size.width * s,
        height: size.height * s,
        samples: 1,
    };
    let mut color = draw_colors(engine, camera, engine.all_colors(), fine);
    let surfaces = SurfaceSamples::of(engine, camera, size);
    let refine = super::draw::draw_with(
        engine,
        camera,
        &flags,
        fine,
        super::Background::Solid([0.0; 3]),
    );
    let t = std::time::Instant::now();
    let mut report = DetailReport::default();
    let eye = camera.position;
    let grounds: Vec<usize> = (0..engine.objects().len())
        .filter(|&g| engine.objects()[g].is_ground())
        .collect();
    for g in grounds {
        let mut at = Vec::new();
        let mut points = Vec::new();
        for (j, seen) in surfaces.objects.iter().enumerate() {
            if *seen == Some(g) {
                report.ground_samples += 1;
                if refine.pixels[j][0] > 0.0 {
                    at.push(j);
                    points.push(GroundPoint {
                        x: surfaces.positions[j],
                        albedo: surfaces.albedo[j],
                    });
                }
            }
        }
        let c = engine.ground_point_colors(g, &points, eye, parallax)?;
        for (j, c) in at.iter().zip(c) {
            color.pixels[*j] = c.to_array();
        }
        report.points += points.len();
    }
    report.seconds = t.elapsed().as_secs_f64();
    let (w, h) = (size.width, size.height);
    Ok((downsample(&color.pixels, w, h, s), report))
}
