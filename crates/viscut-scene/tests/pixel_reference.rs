//! The per-pixel reference (issue 13, "Crisp shadow edges"): it traces the surface seen
//! at every supersample, its shortcut (directions into no bounding sphere are not
//! traced) changes nothing, and its cast shadow is where geometry puts it, sharp to the
//! pixel.

use std::path::Path;

use glam::Vec3;
use viscut_render::blocks::block_errors;
use viscut_render::engine::{Engine, GroundPoint, PointParallax};
use viscut_render::raster::{GroundDetail, ImageSize, draw_detailed};
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::folders::Folders;
use viscut_scene::reference::{Culling, ReferenceOptions, reference_image};
use viscut_scene::scene::Scene;

/// A ball of radius 0.3 standing 0.5 above a ground, and a teapot beside it,
/// under a sun alone (elevation 50°, radius 2°), seen from above at an angle.
fn scene(cache: &Path) -> Scene {
    let text = format!(
        r#"
[precompute]
log2_n = 14
spheres = 2
grid = 2
ground_rings = 4
ground_far_rings = 2
ground_sectors = 8
cache = "{}"

[camera]
position = [0.0, 2.2, 2.6]
target = [0.0, 0.0, -0.3]
fov = 50

[environment]
sky = {{ sun_elevation = 50.0, sun_azimuth = 30.0, sun_radius = 2.0, sun_radiance = 200.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.0, 0.0, 0.0], horizon = [0.0, 0.0, 0.0], ground = [0.0, 0.0, 0.0], width = 512 }}

[[object]]
name = "ball"
primitive = "sphere"
size = 0.6
resolution = 4
translation = [0.0, 0.5, 0.0]
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "pot"
primitive = "teapot"
resolution = 3
fit = 0.5
translation = [-0.9, 0.0, 0.3]
material = {{ model = "blinn-phong", diffuse = [0.5, 0.3, 0.2], specular = [0.3, 0.3, 0.3], exponent = 40 }}

[[object]]
name = "ground"
primitive = "ground"
size = 4.0
resolution = 9
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        cache.display()
    );
    let folders = Folders::allowing([cache]).unwrap();
    Scene::parse(
        &text,
        Path::new("pixels-test.toml"),
        Path::new("."),
        &folders,
    )
    .unwrap()
}

fn options() -> ReferenceOptions {
    ReferenceOptions {
        backend: viscut_trace::Backend::best(),
        ray_offset: 1e-4,
        progress: false,
    }
}

fn ground_index(e: &Engine) -> usize {
    e.objects().iter().position(|o| o.is_ground()).unwrap()
}

#[test]
fn culling_changes_nothing() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path());
    let (e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let cam = scene_camera(&s, &e);
    let size = ImageSize {
        width: 48,
        height: 32,
        samples: 2,
    };
    let dirs = (&**e.tree(), e.light());
    let a = reference_image(&e, (&cam, size), &options(), dirs, Culling::Spheres).unwrap();
    let b = reference_image(&e, (&cam, size), &options(), dirs, Culling::Off).unwrap();
    assert!(
        a.report.rays < b.report.rays / 2,
        "{} {}",
        a.report.rays,
        b.report.rays
    );
    assert_eq!((a.image.width, a.image.height), (48, 32));
    let objects = |r: &viscut_scene::reference::PixelReference| {
        let mut seen = [0usize; 4];
        for o in &r.surfaces.objects {
            seen[o.map_or(3, |i| i)] += 1;
        }
        seen
    };
    let seen = objects(&a);
    assert!(
        seen.iter().all(|&k| k > 0),
        "every object and the background: {seen:?}"
    );
    for (p, q) in a.image.pixels.iter().zip(&b.image.pixels) {
        assert_eq!(p.map(f32::to_bits), q.map(f32::to_bits), "{p:?} {q:?}");
    }
}

/// The sun's direction in the world (elevation 50°, azimuth 30°) as the sky model
/// places it: the leaf direction of the brightest leaf, which is within a leaf of it.
fn sun(e: &Engine) -> Vec3 {
    let light = e.light();
    let first = e.tree().leaf_count() - 1;
    let leaves = &light.nodes()[first..];
    let k = (0..leaves.len())
        .max_by(|&a, &b| leaves[a][0].total_cmp(&leaves[b][0]))
        .unwrap();
    e.tree().leaf_dirs()[k]
}

#[test]
fn the_balls_shadow_is_where_geometry_puts_it_and_sharp() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path());
    let (e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let cam = scene_camera(&s, &e);
    let size = ImageSize {
        width: 160,
        height: 120,
        samples: 1,
    };
    let dirs = (&**e.tree(), e.light());
    let r = reference_image(&e, (&cam, size), &options(), dirs, Culling::Spheres).unwrap();
    let g = ground_index(&e);
    let sun = sun(&e);
    // The ball (a sphere stands on its translation: its centre is 0.3 higher); its
    // polygons lie between its inscribed sphere (over 0.96 of its radius) and its
    // bounding sphere.
    let ball = &e.objects()[0];
    let (c, radius) = ball.mesh.bounding_sphere();
    let centre = ball.to_world(c);
    assert!(
        (centre - Vec3::new(0.0, 0.8, 0.0)).length() < 1e-3,
        "{centre}"
    );
    // The sun's light spreads over the leaves within its radius plus a leaf spacing
    // (2^14 leaves: 1.6°) of its brightest leaf.
    let spread = (2.0f32 + 2.0 * 1.6).to_radians();
    let (mut lit, mut dark, mut lit_n, mut dark_n, mut edge_n) = (f32::MAX, 0f32, 0, 0, 0);
    for (j, o) in r.surfaces.objects.iter().enumerate() {
        if *o != Some(g) {
            continue;
        }
        let x = r.surfaces.positions[j];
        // The distance from the ball's centre to the ray from x towards the sun, and
        // how far the sun's disc and the leaves widen it there.
        let t = (centre - x).dot(sun);
        let miss = (centre - x - sun * t).length();
        let widen = t.max(0.0) * spread.tan();
        let c = r.image.pixels[j][0];
        if t > 0.0 && miss < 0.96 * radius - widen {
            dark = dark.max(c);
            dark_n += 1;
        } else if t <= 0.0 || miss > radius + widen {
            // Out of the ball's shadow; the teapot's is elsewhere but may reach here.
            if (x - Vec3::new(-0.9, 0.0, 0.3)).length() > 1.2 {
                lit = lit.min(c);
                lit_n += 1;
            }
        } else {
            edge_n += 1;
        }
    }
    assert!(lit_n > 1000 && dark_n > 50, "lit {lit_n}, dark {dark_n}");
    assert!(edge_n > 0);
    // Dark to the pixel inside an umbra 0.39 across, on a ground whose cells are 0.5
    // wide: shaded per pixel, not interpolated from the ground's vertices.
    assert!(dark < 1e-3 * lit, "in the umbra {dark}, lit at least {lit}");
    // The lit ground: albedo / π × the sun's power × cos(40° from the normal)… all the
    // lit pixels see the same sun, so they agree to rounding.
    let most = r
        .surfaces
        .objects
        .iter()
        .zip(&r.image.pixels)
        .filter(|(o, _)| **o == Some(g))
        .map(|(_, p)| p[0])
        .fold(0f32, f32::max);
    assert!(lit > 0.999 * most, "lit pixels from {lit} to {most}");
}

/// A ball resting on a fine ground under a sun alone, with ground fields fine enough
/// to resolve its shadow (N = 2^12).
fn fine_scene(cache: &Path) -> Scene {
    let text = format!(
        r#"
[precompute]
log2_n = 12
spheres = 4
grid = 4
ground_rings = 24
ground_far_rings = 8
ground_sectors = 96
cache = "{}"

[camera]
position = [0.0, 2.0, 2.4]
target = [0.0, 0.0, -0.4]
fov = 45

[environment]
sky = {{ sun_elevation = 35.0, sun_azimuth = 30.0, sun_radius = 3.0, sun_radiance = 100.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.1, 0.15, 0.2], horizon = [0.2, 0.2, 0.2], ground = [0.0, 0.0, 0.0], width = 512 }}

[[object]]
name = "ball"
primitive = "sphere"
size = 0.6
resolution = 3
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 3.0
resolution = 17
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        cache.display()
    );
    let folders = Folders::allowing([cache]).unwrap();
    Scene::parse(&text, Path::new("fine-test.toml"), Path::new("."), &folders).unwrap()
}

#[test]
fn a_ground_point_at_a_vertex_takes_the_vertex_colour() {
    let d = tempfile::tempdir().unwrap();
    let s = fine_scene(d.path());
    let (mut e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let eye = scene_camera(&s, &e).position;
    e.update(eye);
    let g = ground_index(&e);
    let world = e.objects()[g].world_positions();
    let points: Vec<GroundPoint> = world
        .iter()
        .map(|&x| GroundPoint {
            x,
            albedo: Vec3::ONE,
        })
        .collect();
    let c = e
        .ground_point_colors(g, &points, eye, PointParallax::Off)
        .unwrap();
    let want = e.colors(g);
    for (v, (a, b)) in c.iter().zip(want).enumerate() {
        assert!(
            (*a - *b).length() <= 1e-6 * b.length().max(1e-3),
            "vertex {v}: {a} against {b}"
        );
    }
    assert!(
        e.ground_point_colors(0, &points, eye, PointParallax::Off)
            .is_err()
    );
}

#[test]
fn ground_points_shaded_per_pixel_sharpen_the_outline() {
    let d = tempfile::tempdir().unwrap();
    let s = fine_scene(d.path());
    let (mut e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let cam = scene_camera(&s, &e);
    e.update(cam.position);
    let size = ImageSize {
        width: 160,
        height: 120,
        samples: 1,
    };
    let dirs = (&**e.tree(), e.light());
    let r = reference_image(&e, (&cam, size), &options(), dirs, Culling::Spheres).unwrap();
    let g = ground_index(&e);
    let mask = r.surfaces.pixel_mask(|i| i == g);
    let p99 = |detail: GroundDetail, parallax: PointParallax, e: &mut Engine| {
        let (img, rep) = draw_detailed(e, &cam, size, detail, parallax).unwrap();
        let b = block_errors(&img, &r.image, &mask, 8).unwrap();
        (b.all.p99, rep.points)
    };
    let (off, n_off) = p99(GroundDetail::Off, PointParallax::Off, &mut e);
    let (all, n_all) = p99(GroundDetail::All, PointParallax::Off, &mut e);
    let (outl, n_outl) = p99(GroundDetail::DEFAULT, PointParallax::Off, &mut e);
    let (par, _) = p99(GroundDetail::DEFAULT, PointParallax::default(), &mut e);
    let (signed, _) = p99(GroundDetail::DEFAULT, PointParallax::outline(), &mut e);
    assert_eq!(n_off, 0);
    assert!(n_outl > 0 && n_outl < n_all / 2, "{n_outl} of {n_all}");
    // Interpolated over ground cells 0.19 wide, the outline errs; per pixel less (these
    // fields are coarse: 96 sectors, 24 rings; 21% → 13% when this was written), and the
    // outlines alone get what every pixel does.
    assert!(all < 0.75 * off, "99th percentile: all {all}, off {off}");
    assert!(outl < 1.1 * all, "outlines {outl}, all {all}");
    assert!(par < 1.1 * outl, "with parallax {par}, without {outl}");
    assert!(
        signed < 1.1 * outl,
        "with the outline's signed distances {signed}, without {outl}"
    );
}

#[test]
fn without_an_outline_the_detailed_drawing_is_the_drawing() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path());
    let (mut e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let cam = scene_camera(&s, &e);
    e.update(cam.position);
    let size = ImageSize {
        width: 64,
        height: 48,
        samples: 2,
    };
    let plain = viscut_render::raster::draw(&e, &cam, size);
    // Off, and a contrast no triangle reaches: the same pixels, nothing shaded per point.
    for detail in [GroundDetail::Off, GroundDetail::Outlines { contrast: 1e9 }] {
        let (img, rep) =
            draw_detailed(&mut e, &cam, size, detail, PointParallax::default()).unwrap();
        assert_eq!(rep.points, 0);
        assert_eq!(img, plain);
    }
    // With outlines, the pixels that differ lie on the ground.
    let (img, rep) = draw_detailed(
        &mut e,
        &cam,
        size,
        GroundDetail::DEFAULT,
        PointParallax::default(),
    )
    .unwrap();
    assert!(rep.points > 0);
    let samples = viscut_render::raster::SurfaceSamples::of(&e, &cam, size);
    let g = ground_index(&e);
    let mut changed = 0;
    for (i, (a, b)) in img.pixels.iter().zip(&plain.pixels).enumerate() {
        if a != b {
            changed += 1;
            let (x, y) = (i as u32 % 64, i as u32 / 64);
            let any_ground = (0..4).any(|k| {
                let j = ((y * 2 + k / 2) * samples.width + x * 2 + k % 2) as usize;
                samples.objects[j] == Some(g)
            });
            assert!(any_ground, "pixel {i} changed and shows no ground");
        }
    }
    assert!(changed > 0);
}
