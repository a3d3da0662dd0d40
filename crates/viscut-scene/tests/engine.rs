//! The engine against closed forms and against itself: a sun on an open plane, a
//! moving shadow, the cache against full recomputes, the three merge traversals.

use std::path::Path;

use glam::Vec3;
use viscut_core::brdf::{BlinnPhong, Brdf, Lambert};
use viscut_render::engine::{Engine, Fidelity, MergeMethod};
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_scene::folders::Folders;
use viscut_scene::object::{GroundOcclusion, GroundSpec, PrimitiveSpec};
use viscut_scene::scene::Scene;

fn scene(cache: &Path, extra: &str) -> Scene {
    let text = format!(
        r#"
[precompute]
log2_n = 12
spheres = 8
grid = 6
outer = 4.0
ground_rings = 24
ground_far_rings = 8
ground_sectors = 48
cache = "{}"

[environment]
sky = {{ sun_elevation = 50.0, sun_azimuth = 30.0, sun_radius = 8.0, sun_radiance = 100.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.0, 0.0, 0.0], horizon = [0.0, 0.0, 0.0], ground = [0.0, 0.0, 0.0], width = 512 }}

[[object]]
name = "ball"
primitive = "sphere"
size = 0.6
resolution = 3
translation = [0.0, 0.15, 0.0]
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 4.0
resolution = 41
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
{extra}
"#,
        cache.display()
    );
    // The cache is a temporary folder outside the scene's.
    let folders = Folders::allowing([cache]).unwrap();
    Scene::parse(
        &text,
        Path::new("engine-test.toml"),
        Path::new("."),
        &folders,
    )
    .unwrap()
}

fn engine(s: &Scene, method: MergeMethod) -> Engine {
    let (mut e, _) = build_engine(
        s,
        &BuildOptions {
            method,
            ..BuildOptions::default()
        },
    )
    .unwrap();
    e.update(Vec3::new(3.0, 3.0, 3.0));
    e
}

#[test]
fn a_sun_on_an_open_plane_gives_the_analytic_irradiance() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path(), "");
    let e = engine(&s, MergeMethod::Counter);
    let sky = &s.file.environment.sky;
    // Lambert: B = ρ/π · π L sin²δ cos θ.
    let want = 0.5 / std::f32::consts::PI * sky.sun_irradiance(Vec3::Y);
    let g = &e.objects()[1];
    let sun = sky.sun_direction();
    let mut checked = 0;
    for (v, p) in g.mesh.positions.iter().enumerate() {
        // Far from the ball's shadow: on the sun's side.
        if p.dot(Vec3::new(sun.x, 0.0, sun.z).normalize()) > 0.8 {
            let got = e.colors(1)[v].x;
            assert!(
                (got - want).abs() / want < 0.02,
                "vertex {v} at {p}: {got} vs {want}"
            );
            checked += 1;
        }
    }
    assert!(checked > 100);
}

fn shadow_centroid(e: &Engine, lit: f32) -> Vec3 {
    let g = &e.objects()[1];
    let (mut acc, mut w) = (Vec3::ZERO, 0.0);
    for (v, p) in g.mesh.positions.iter().enumerate() {
        let dark = (lit - e.colors(1)[v].x).max(0.0);
        acc += (*p + g.translation) * dark;
        w += dark;
    }
    assert!(w > 0.0, "there is a shadow");
    acc / w
}

#[test]
fn a_shadow_on_the_ground_moves_with_the_object() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path(), "");
    let mut e = engine(&s, MergeMethod::Counter);
    let lit = 0.5 / std::f32::consts::PI * s.file.environment.sky.sun_irradiance(Vec3::Y);
    let before = shadow_centroid(&e, lit);
    // The sun is up and to the +x+z side: the shadow lies to −x−z of the ball.
    let sun = s.file.environment.sky.sun_direction();
    assert!(before.dot(Vec3::new(sun.x, 0.0, sun.z)) < 0.0, "{before}");
    let shift = Vec3::new(0.5, 0.0, -0.3);
    e.move_object(0, Vec3::new(0.0, 0.15, 0.0) + shift);
    let t = e.update(Vec3::new(3.0, 3.0, 3.0));
    assert!(
        t.merged < e.vertex_count(),
        "only what the move touches is merged again"
    );
    let after = shadow_centroid(&e, lit);
    let moved = after - before;
    assert!(
        (moved - shift).length() < 0.06,
        "shadow moved by {moved}, the ball by {shift}"
    );
}

#[test]
fn the_cache_equals_a_full_recompute_after_moves_and_edits() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path(), "");
    let mut e = engine(&s, MergeMethod::Counter);
    let eye = Vec3::new(2.0, 2.5, 3.5);
    type Step = Box<dyn Fn(&mut Engine)>;
    let steps: Vec<Step> = vec![
        Box::new(|e| e.move_object(0, Vec3::new(0.4, 0.15, 0.1))),
        Box::new(|e| {
            e.set_brdf(
                0,
                Brdf::BlinnPhong(BlinnPhong {
                    exponent: 70.0,
                    ..Default::default()
                }),
            )
        }),
        Box::new(|e| e.move_object(1, Vec3::new(0.0, -0.1, 0.0))),
        Box::new(|e| e.set_rotation(1.1).unwrap()),
        Box::new(|e| e.move_object(0, Vec3::new(-1.2, 0.05, 0.7))),
        Box::new(|e| {
            e.set_brdf(
                1,
                Brdf::Lambert(Lambert {
                    albedo: [0.2, 0.4, 0.6],
                }),
            )
        }),
        Box::new(|e| e.set_intensity(2.5).unwrap()),
        Box::new(|e| e.move_object(0, Vec3::new(-1.1, 0.05, 0.65))),
    ];
    for step in &steps {
        step(&mut e);
        e.update(eye);
    }
    // A fresh engine in the final state.
    let mut fresh_scene = s.clone();
    fresh_scene.file.objects[0].translation = [-1.1, 0.05, 0.65];
    fresh_scene.file.objects[1].translation = [0.0, -0.1, 0.0];
    fresh_scene.file.objects[0].material = Brdf::BlinnPhong(BlinnPhong {
        exponent: 70.0,
        ..Default::default()
    });
    fresh_scene.file.objects[1].material = Brdf::Lambert(Lambert {
        albedo: [0.2, 0.4, 0.6],
    });
    fresh_scene.file.environment.rotation = 1.1f32.to_degrees();
    fresh_scene.file.environment.intensity = 2.5;
    let (mut f, _) = build_engine(&fresh_scene, &BuildOptions::default()).unwrap();
    f.set_rotation(1.1).unwrap();
    f.update(eye);
    for i in 0..2 {
        for v in 0..e.objects()[i].mesh.positions.len() {
            assert_eq!(
                e.merged_cut(i, v),
                f.merged_cut(i, v),
                "object {i} vertex {v}"
            );
            assert_eq!(e.colors(i)[v], f.colors(i)[v], "object {i} vertex {v}");
        }
    }
}

#[test]
fn the_three_merges_shade_alike() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path(), "");
    let a = engine(&s, MergeMethod::Counter);
    let b = engine(&s, MergeMethod::CounterLiteral);
    let c = engine(&s, MergeMethod::Overlap);
    for i in 0..2 {
        for v in 0..a.objects()[i].mesh.positions.len() {
            let (x, y, z) = (a.colors(i)[v], b.colors(i)[v], c.colors(i)[v]);
            assert!(
                (x - y).abs().max_element() <= 1e-5 * (1.0 + x.max_element()),
                "{x} vs {y}"
            );
            assert_eq!(y, z, "the literal and the overlap merge give the same bits");
            assert_eq!(b.merged_cut(i, v), c.merged_cut(i, v));
        }
    }
}

/// The brute-force reference's colours of an engine's scene, per object.
fn reference(e: &Engine) -> Vec<Vec<Vec3>> {
    let eye = Vec3::new(3.0, 3.0, 3.0);
    viscut_scene::reference::reference_colors(
        e,
        eye,
        &viscut_scene::reference::ReferenceOptions {
            backend: viscut_trace::Backend::best(),
            ray_offset: 1e-4,
            progress: false,
        },
    )
    .unwrap()
    .0
}

/// Mean absolute error against the reference `r` of the ground's vertices within
/// `delta` of the object.
fn ground_contact_error(e: &Engine, r: &[Vec<Vec3>], delta: f32) -> f64 {
    use viscut_render::contact::{contact_distances, near_contact_by_object};
    let dist = contact_distances(e.objects(), delta);
    let (n, mean) = near_contact_by_object(&dist, e.all_colors(), r, delta)[1];
    assert!(n >= 8, "{n} ground vertices near contact");
    mean
}

#[test]
fn a_ground_field_keeps_the_ground_beside_an_object_accurate() {
    let d = tempfile::tempdir().unwrap();
    let on_ground = |field: bool| {
        let mut s = scene(d.path(), "");
        // The ball stands on the ground, where its shadow meets it.
        s.file.objects[0].translation = [0.0, 0.0, 0.0];
        s.file.precompute.ground_field = Some(field);
        s
    };
    let with = engine(&on_ground(true), MergeMethod::Counter);
    let without = engine(&on_ground(false), MergeMethod::Counter);
    let ball = match &with.objects()[0].kind {
        viscut_render::engine::ObjectKind::Mesh { ground, .. } => ground.clone(),
        _ => unreachable!(),
    };
    assert!(ball.is_some_and(|g| g.height() == 0.0));
    let (r_with, r_without) = (reference(&with), reference(&without));
    let near_with = ground_contact_error(&with, &r_with, 0.05);
    let near_without = ground_contact_error(&without, &r_without, 0.05);
    // Measured: 20× lower (0.0099 against 0.20).
    assert!(
        near_with < 0.2 * near_without,
        "near contact: {near_with} with a ground field, {near_without} without"
    );
    // The issue's claim over every vertex near contact (the ball's own, exact against
    // the analytic ground, and the ground's beside it): within twice the mean error.
    let ours = with.all_colors();
    for c in viscut_render::contact::contact_errors(with.objects(), ours, &r_with, &[0.03, 0.05]) {
        assert!(c.ratio <= 2.0, "{c:?}");
    }
    // Lifted off the ground, the ball's shadow comes from its spheres again, and the
    // cache still equals a full recompute.
    let mut e = with;
    e.move_object(0, Vec3::new(0.2, 0.3, 0.0));
    e.update(Vec3::new(3.0, 3.0, 3.0));
    let moved = e.all_colors().to_vec();
    e.invalidate_all();
    e.update(Vec3::new(3.0, 3.0, 3.0));
    for (i, c) in moved.iter().enumerate() {
        assert_eq!(c.as_slice(), e.colors(i));
    }
}

/// 32 small balls close together on a ground, ball `moved.0` at `moved.1` if given.
fn crowd(cache: &Path, moved: Option<(usize, [f32; 3])>) -> Scene {
    let mut objects = String::new();
    for k in 0..32 {
        let mut t = [
            (k % 8) as f32 * 0.25 - 0.875,
            0.1,
            (k / 8) as f32 * 0.25 - 0.375,
        ];
        if let Some((i, to)) = moved
            && i == k
        {
            t = to;
        }
        objects += &format!(
            "[[object]]\nname = \"ball{k}\"\nprimitive = \"sphere\"\nsize = 0.2\nresolution = 1\ntranslation = [{}, {}, {}]\nmaterial = {{ model = \"lambert\", albedo = [0.8, 0.7, 0.6] }}\n\n",
            t[0], t[1], t[2]
        );
    }
    let text = format!(
        r#"
[precompute]
log2_n = 10
spheres = 6
grid = 4
ground_rings = 8
ground_far_rings = 4
ground_sectors = 16
cache = "{}"

[environment]
sky = {{ sun_elevation = 50.0, sun_azimuth = 30.0, sun_radius = 8.0, sun_radiance = 100.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.1, 0.1, 0.1], horizon = [0.1, 0.1, 0.1], ground = [0.0, 0.0, 0.0], width = 256 }}

{objects}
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
    Scene::parse(
        &text,
        Path::new("crowd-test.toml"),
        Path::new("."),
        &folders,
    )
    .unwrap()
}

#[test]
fn a_crowd_of_32_objects_renders_and_moves_as_a_full_recompute() {
    let d = tempfile::tempdir().unwrap();
    let eye = Vec3::new(2.0, 2.5, 3.5);
    let mut e = engine(&crowd(d.path(), None), MergeMethod::Counter);
    // The balls are 0.25 apart and their fields reach 10 bounding radii: most vertices
    // are inside more than eight other fields, more inputs than one traversal takes.
    let (i, to) = (10, [0.3, 0.1, 0.6]);
    e.move_object(i, Vec3::from(to));
    e.update(eye);
    let mut fresh = engine(&crowd(d.path(), Some((i, to))), MergeMethod::Counter);
    fresh.update(eye);
    let scale = fresh
        .all_colors()
        .iter()
        .flat_map(|c| c.iter().map(|v| v.max_element()))
        .fold(0.0f32, f32::max);
    assert!(scale > 0.0, "the crowd is lit");
    for (a, b) in e.all_colors().iter().zip(fresh.all_colors()) {
        for (x, y) in a.iter().zip(b.iter()) {
            assert!(
                (*x - *y).abs().max_element() <= 1e-5 * scale,
                "{x} against {y}"
            );
        }
    }
}

/// Two balls close enough to shadow each other, on a ground.
fn pair(cache: &Path) -> Scene {
    let mut s = scene(
        cache,
        r#"
[[object]]
name = "ball2"
primitive = "sphere"
size = 0.5
resolution = 3
translation = [0.75, 0.25, 0.1]
material = { model = "blinn-phong", diffuse = [0.5, 0.3, 0.2], specular = [0.3, 0.3, 0.3], exponent = 40 }
"#,
    );
    s.file.precompute.log2_n = Some(10);
    s
}

#[test]
fn random_moves_and_edits_leave_the_cache_equal_to_a_full_recompute() {
    let d = tempfile::tempdir().unwrap();
    for method in [
        MergeMethod::Counter,
        MergeMethod::CounterLiteral,
        MergeMethod::Overlap,
    ] {
        random_edits(&mut engine(&pair(d.path()), method));
    }
    // A ground that occludes as its whole plane: a ball alone keeps its cuts as it
    // moves over it; with a second ball, the random edits again.
    let plane = |s: &mut Scene| {
        s.file.objects[1].primitive = Some(PrimitiveSpec::Ground(GroundSpec {
            size: Some(4.0),
            resolution: Some(41),
            occludes: Some(GroundOcclusion::Plane),
        }))
    };
    let mut alone = scene(d.path(), "");
    plane(&mut alone);
    let mut e = engine(&alone, MergeMethod::Counter);
    e.move_object(0, Vec3::new(0.2, 0.25, -0.1));
    let u = e.update(Vec3::new(3.0, 3.0, 3.0));
    let ground = e.objects()[1].mesh.positions.len();
    assert!(
        u.merged <= ground,
        "only ground vertices merged ({})",
        u.merged
    );
    assert_eq!(u.shaded, u.merged + e.objects()[0].mesh.positions.len());
    let mut s = pair(d.path());
    plane(&mut s);
    let mut e = engine(&s, MergeMethod::Counter);
    random_edits(&mut e);
}

/// 40 random moves (drags of one object mostly, some of them previews, lifts, the ground
/// too), BRDF edits, lighting rotations and views; every 8 steps, back to exact, the
/// cached colours are compared with a full recompute.
fn random_edits(e: &mut Engine) {
    let mut rnd = viscut_testkit::synth::uniform(0x9e37_79b9_7f4a_7c15);
    let mut eye = Vec3::new(2.0, 2.5, 3.5);
    let mut last = 0;
    for step in 0..40 {
        let r = rnd();
        if r < 0.6 {
            // Mostly drags: the same object several times in a row.
            let i = if rnd() < 0.7 {
                last
            } else {
                (rnd() * 3.0) as usize % 3
            };
            let t = e.objects()[i].translation;
            let lift = if rnd() < 0.2 { rnd() * 0.1 - 0.05 } else { 0.0 };
            let to = t + Vec3::new(rnd() * 0.3 - 0.15, lift, rnd() * 0.3 - 0.15);
            // Some drags are previews, refined at the next checkpoint.
            if rnd() < 0.3 {
                e.set_fidelity(Fidelity::Preview);
            }
            e.move_object(
                i,
                if i == 1 {
                    Vec3::new(to.x, 0.0, to.z)
                } else {
                    to
                },
            );
            last = i;
        } else if r < 0.75 {
            let exponent = 5.0 + rnd() * 100.0;
            let b = BlinnPhong {
                exponent,
                ..Default::default()
            };
            e.set_brdf((rnd() * 3.0) as usize % 3, Brdf::BlinnPhong(b));
        } else if r < 0.9 {
            e.set_rotation(rnd() * 6.0).unwrap();
        } else {
            eye = Vec3::new(rnd() * 4.0 - 2.0, 1.0 + rnd() * 2.0, 3.0);
        }
        e.update(eye);
        if step % 8 == 7 {
            e.set_fidelity(Fidelity::Exact);
            e.update(eye);
            assert!(e.is_exact());
            let cached = e.all_colors().to_vec();
            e.invalidate_all();
            e.update(eye);
            let scale = e
                .all_colors()
                .iter()
                .flatten()
                .map(|c| c.max_element())
                .fold(0.0f32, f32::max);
            assert!(scale > 0.0, "the scene is lit");
            for (i, (a, b)) in cached.iter().zip(e.all_colors()).enumerate() {
                for (v, (x, y)) in a.iter().zip(b).enumerate() {
                    assert!(
                        (*x - *y).abs().max_element() <= 1e-5 * scale,
                        "step {step}, object {i}, vertex {v}: {x} cached, {y} recomputed"
                    );
                }
            }
        }
    }
}

/// Relative RMS difference of colours `a` to `b`.
fn rel_rms(a: &[Vec<Vec3>], b: &[Vec<Vec3>]) -> f64 {
    let flat = |c: &[Vec<Vec3>]| c.iter().flatten().copied().collect::<Vec<_>>();
    viscut_render::compare::error_stats(&flat(a), &flat(b)).rel_rms
}

#[test]
fn a_drag_preview_stays_within_its_bound_and_the_release_is_exact() {
    let d = tempfile::tempdir().unwrap();
    let mut e = engine(&pair(d.path()), MergeMethod::Counter);
    let eye = Vec3::new(3.0, 3.0, 3.0);
    e.set_fidelity(Fidelity::Preview);
    for k in 1..=6 {
        let k = k as f32;
        e.move_object(2, Vec3::new(0.75 - 0.04 * k, 0.25, 0.1 + 0.03 * k));
        e.update(eye);
    }
    assert!(!e.is_exact(), "a preview is marked approximate");
    let preview = e.all_colors().to_vec();
    let r = reference(&e);
    e.set_fidelity(Fidelity::Exact);
    e.update(eye);
    assert!(e.is_exact(), "the release merges every preview cut exactly");
    let exact = e.all_colors().to_vec();
    let (p, x) = (rel_rms(&preview, &r), rel_rms(&exact, &r));
    // The bound the preview is held to: 2% relative RMS against the reference.
    assert!(p <= 0.02, "preview {p} against the reference (exact: {x})");
    assert!(
        rel_rms(&preview, &exact) > 0.0,
        "the preview differs from exact"
    );
    e.invalidate_all();
    e.update(eye);
    assert!(
        rel_rms(&exact, e.all_colors()) <= 1e-5,
        "released = full recompute"
    );
}
