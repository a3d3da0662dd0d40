//! Turned objects (issue 15): against the brute-force reference of the turned scene, a
//! whole turn, the whole scene turned together, and the cache against full recomputes
//! after random turns and moves.

use std::f32::consts::{PI, TAU};
use std::path::Path;

use glam::{Quat, Vec3};
use viscut_core::brdf::{BlinnPhong, Brdf};
use viscut_render::engine::{Engine, Fidelity, MergeMethod, TurnedFrames};
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_scene::folders::Folders;
use viscut_scene::scene::Scene;

/// A teapot (asymmetric: spout and handle) beside a ball on a ground, under a sun.
fn scene(cache: &Path) -> Scene {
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
sky = {{ sun_elevation = 40.0, sun_azimuth = 30.0, sun_radius = 8.0, sun_radiance = 100.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.3, 0.4, 0.6], horizon = [0.5, 0.5, 0.5], ground = [0.0, 0.0, 0.0], width = 512 }}

[[object]]
name = "teapot"
primitive = "teapot"
resolution = 4
fit = 0.8
translation = [0.0, 0.0, 0.0]
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 4.0
resolution = 41
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}

[[object]]
name = "ball"
primitive = "sphere"
size = 0.4
resolution = 3
translation = [0.7, 0.2, 0.3]
material = {{ model = "blinn-phong", diffuse = [0.5, 0.3, 0.2], specular = [0.3, 0.3, 0.3], exponent = 40 }}
"#,
        cache.display()
    );
    let folders = Folders::allowing([cache]).unwrap();
    Scene::parse(
        &text,
        Path::new("rotation-test.toml"),
        Path::new("."),
        &folders,
    )
    .unwrap()
}

const EYE: Vec3 = Vec3::new(2.0, 2.5, 3.0);

fn engine(s: &Scene) -> Engine {
    let opts = BuildOptions {
        method: MergeMethod::Counter,
        ..BuildOptions::default()
    };
    let (mut e, _) = build_engine(s, &opts).unwrap();
    e.update(EYE);
    e
}

fn reference(e: &Engine) -> Vec<Vec<Vec3>> {
    let opts = viscut_scene::reference::ReferenceOptions {
        backend: viscut_trace::Backend::best(),
        ray_offset: 1e-4,
        progress: false,
    };
    viscut_scene::reference::reference_colors(e, EYE, &opts)
        .unwrap()
        .0
}

/// Relative RMS difference of colours `a` to `b`.
fn rel_rms(a: &[Vec<Vec3>], b: &[Vec<Vec3>]) -> f64 {
    let flat = |c: &[Vec<Vec3>]| c.iter().flatten().copied().collect::<Vec<_>>();
    viscut_render::compare::error_stats(&flat(a), &flat(b)).rel_rms
}

#[test]
fn a_turned_teapot_matches_the_reference_of_the_turned_scene() {
    let d = tempfile::tempdir().unwrap();
    let mut e = engine(&scene(d.path()));
    let base = rel_rms(e.all_colors(), &reference(&e));
    assert!(base < 0.05, "unturned error {base}");
    let poses = [
        Quat::from_rotation_y(30f32.to_radians()),
        Quat::from_rotation_y(137f32.to_radians()),
        // Tipped on its side (90° about X), lifted so that it rests on the ground.
        Quat::from_rotation_x(PI / 2.0),
    ];
    for q in poses {
        e.turn_object(0, q).unwrap();
        if viscut_core::rotate::yaw_of(q).is_none() {
            e.move_object(0, Vec3::new(0.0, 0.25, 0.0));
        }
        e.update(EYE);
        let r = reference(&e);
        let err = rel_rms(e.all_colors(), &r);
        // Turned about +Y: within 1.5 times the unturned error (issue 15's bound);
        // tipped (the spheres serve the ground then): within 3 times.
        let bound = if viscut_core::rotate::yaw_of(q).is_some() {
            1.5
        } else {
            3.0
        };
        assert!(
            err <= bound * base + 2e-3,
            "{q:?}: error {err} against {base} unturned"
        );
        // The shadow really turned: the unturned colours are further from the reference.
        let mut still = engine(&scene(d.path()));
        still.move_object(0, e.objects()[0].translation);
        still.update(EYE);
        let stale = rel_rms(still.all_colors(), &r);
        eprintln!("{q:?}: error {err} (unturned {base}), the unturned colours {stale}");
        assert!(stale > 1.5 * err, "{q:?}: unturned {stale}, turned {err}");
    }
}

#[test]
fn a_whole_turn_gives_the_colours_back() {
    let d = tempfile::tempdir().unwrap();
    let mut e = engine(&scene(d.path()));
    let before = e.all_colors().to_vec();
    e.turn_object(0, Quat::from_rotation_y(1.0)).unwrap();
    e.update(EYE);
    e.turn_object(0, Quat::from_rotation_y(TAU)).unwrap();
    e.update(EYE);
    let err = rel_rms(e.all_colors(), &before);
    eprintln!("after 360°: {err}");
    assert!(err < 1e-4, "after 360°: {err}");
}

#[test]
fn turning_the_whole_scene_together_changes_nothing() {
    // Lighting, camera and every object (the ground included) turned by φ about +Y:
    // every object is then native to one frame, whose light tree is the map at the
    // lighting's rotation minus φ — the unturned one — so the cuts are the same and the
    // colours agree to float rounding (positions R p + R t against p + t) and the
    // projector's rounding of the rotation to sub-texel columns.
    let d = tempfile::tempdir().unwrap();
    let e = engine(&scene(d.path()));
    for deg in [7.0f32, 90.0, 137.0] {
        let phi = deg.to_radians();
        let q = Quat::from_rotation_y(phi);
        let mut t = engine(&scene(d.path()));
        for i in 0..3 {
            let at = t.objects()[i].translation;
            t.move_object(i, q * at);
            t.turn_object(i, q).unwrap();
        }
        let rot = t.environment().rotation;
        t.set_rotation(rot + phi).unwrap();
        t.update(q * EYE);
        let err = rel_rms(t.all_colors(), e.all_colors());
        eprintln!("scene turned by {deg}°: {err} from the unturned colours");
        assert!(err < 2e-3, "{deg}°: {err}");
    }
}

#[test]
fn a_ground_turns_about_the_vertical_only() {
    let d = tempfile::tempdir().unwrap();
    let mut e = engine(&scene(d.path()));
    let err = e.turn_object(1, Quat::from_rotation_x(0.2)).unwrap_err();
    assert!(err.to_string().contains("+Y only"), "{err}");
    e.turn_object(1, Quat::from_rotation_y(0.2)).unwrap();
}

#[test]
fn random_turns_and_moves_leave_the_cache_equal_to_a_full_recompute() {
    let d = tempfile::tempdir().unwrap();
    let mut s = scene(d.path());
    s.file.precompute.log2_n = Some(10);
    for method in [MergeMethod::Counter, MergeMethod::Overlap] {
        let opts = BuildOptions {
            method,
            ..BuildOptions::default()
        };
        let (mut e, _) = build_engine(&s, &opts).unwrap();
        random_edits(&mut e);
    }
    // The other choice of frames, and a scene without a ground whose objects share one
    // turn (every vertex then in that frame under both choices).
    let (mut e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    e.set_turned_frames(TurnedFrames::World);
    random_edits(&mut e);
    let mut alone = s.clone();
    alone.file.objects.remove(1);
    for o in &mut alone.file.objects {
        o.rotation = Some(viscut_scene::rotation::RotationSpec::yaw(30.0));
    }
    let (mut e, _) = build_engine(&alone, &BuildOptions::default()).unwrap();
    e.set_turned_frames(TurnedFrames::World);
    e.update(EYE);
    let before = e.all_colors().to_vec();
    e.invalidate_all();
    e.update(EYE);
    assert_eq!(e.all_colors(), &before[..]);
}

/// 40 random turns (about +Y mostly, some tipped, the ground's about +Y), moves, drags
/// under the preview, BRDF edits and lighting rotations; every 8 steps, back to exact,
/// the cached colours are compared with a full recompute.
fn random_edits(e: &mut Engine) {
    let mut rnd = viscut_testkit::synth::uniform(0x51ed_2701_99ab_c3f1);
    for step in 0..40 {
        let r = rnd();
        let i = if rnd() < 0.5 {
            0
        } else {
            2 - (rnd() < 0.3) as usize
        };
        if rnd() < 0.3 {
            e.set_fidelity(Fidelity::Preview);
        }
        if r < 0.45 {
            let q = if i != 1 && rnd() < 0.25 {
                Quat::from_axis_angle(
                    Vec3::new(rnd(), rnd(), rnd()).normalize_or(Vec3::X),
                    rnd() * 3.0,
                )
            } else {
                Quat::from_rotation_y(rnd() * 7.0 - 3.5)
            };
            e.turn_object(i, q).unwrap();
        } else if r < 0.75 {
            let t = e.objects()[i].translation;
            let dy = if i == 1 { 0.0 } else { rnd() * 0.05 };
            e.move_object(i, t + Vec3::new(rnd() * 0.3 - 0.15, dy, rnd() * 0.3 - 0.15));
        } else if r < 0.85 {
            let b = BlinnPhong {
                exponent: 5.0 + rnd() * 100.0,
                ..Default::default()
            };
            e.set_brdf(i, Brdf::BlinnPhong(b));
        } else {
            e.set_rotation(rnd() * 6.0).unwrap();
        }
        e.update(EYE);
        if step % 8 == 7 {
            e.set_fidelity(Fidelity::Exact);
            e.update(EYE);
            assert!(e.is_exact());
            let cached = e.all_colors().to_vec();
            e.invalidate_all();
            e.update(EYE);
            let scale = e
                .all_colors()
                .iter()
                .flatten()
                .map(|c| c.max_element())
                .fold(0.0f32, f32::max);
            assert!(scale > 0.0, "the scene is lit");
            for (k, (a, b)) in cached.iter().zip(e.all_colors()).enumerate() {
                for (v, (x, y)) in a.iter().zip(b).enumerate() {
                    assert!(
                        (*x - *y).abs().max_element() <= 1e-5 * scale,
                        "step {step}, object {k}, vertex {v}: {x} cached, {y} recomputed"
                    );
                }
            }
        }
    }
}

/// The sense of a turn matches the environment's rotation: turning every object about
/// +Y by φ (about the world's origin) and the lighting by +φ, the brute-force reference
/// changes only by its own quadrature (the geometry meets other directions of the fixed
/// set), while the opposite sense would light the scene from elsewhere; and the engine
/// stays as close to that reference as unturned.
#[test]
fn a_turn_and_the_lighting_turn_the_same_way() {
    let d = tempfile::tempdir().unwrap();
    let e = engine(&scene(d.path()));
    let r0 = reference(&e);
    let base = rel_rms(e.all_colors(), &r0);
    let phi = 30f32.to_radians();
    let q = Quat::from_rotation_y(phi);
    let mut changes = Vec::new();
    for sign in [1.0f32, -1.0] {
        let mut t = engine(&scene(d.path()));
        for i in 0..3 {
            let at = t.objects()[i].translation;
            t.move_object(i, q * at);
            t.turn_object(i, q).unwrap();
        }
        let rot = t.environment().rotation;
        t.set_rotation(rot + sign * phi).unwrap();
        t.update(q * EYE);
        let opts = viscut_scene::reference::ReferenceOptions {
            backend: viscut_trace::Backend::best(),
            ray_offset: 1e-4,
            progress: false,
        };
        let r = viscut_scene::reference::reference_colors(&t, q * EYE, &opts)
            .unwrap()
            .0;
        let ours = rel_rms(t.all_colors(), &r);
        eprintln!(
            "lighting turned by {sign} × 30°: the reference moved {}, ours against it {ours}",
            rel_rms(&r, &r0)
        );
        changes.push(rel_rms(&r, &r0));
        if sign > 0.0 {
            assert!(ours <= 1.5 * base, "{ours} against {base} unturned");
        }
    }
    assert!(
        changes[0] < 0.02 && changes[1] > 10.0 * changes[0],
        "reference changes {changes:?}"
    );
}
