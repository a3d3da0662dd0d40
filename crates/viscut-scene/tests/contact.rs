//! The ground next to thin contacts (issue 13): a table on legs 0.02 wide under a sun,
//! its ground vertices near the legs against the brute-force reference, with the
//! ground field refined near contact and without, and with its lookups kept to one
//! side of the legs' footprints and without.

use std::path::Path;

use glam::Vec3;
use viscut_render::contact::{contact_by_object, contact_distances};
use viscut_render::engine::{ContactShading, Engine};
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_scene::folders::Folders;
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

/// A table top on four legs 0.02 thick (docs/scripts/thin_shapes.py), as OBJ text.
fn table_obj() -> String {
    let mut parts = vec![(Vec3::new(-0.5, 0.48, -0.3), Vec3::new(0.5, 0.5, 0.3))];
    for x in [-0.45, 0.43] {
        for z in [-0.25, 0.23] {
            parts.push((Vec3::new(x, 0.0, z), Vec3::new(x + 0.02, 0.48, z + 0.02)));
        }
    }
    viscut_testkit::boxes::boxes_obj(&parts)
}

/// The table on a ground of 161² vertices over 1.6 under a low sun, moved by `shift`;
/// the refinement near contact as `contact` (bounding radii; 0: none); N = 2^10.
fn scene(dir: &Path, contact: f32, shift: [f32; 2]) -> Scene {
    scene_n(dir, contact, shift, 10)
}

/// [`scene`] with N = 2^`log2_n` directions.
fn scene_n(dir: &Path, contact: f32, shift: [f32; 2], log2_n: u32) -> Scene {
    std::fs::write(dir.join("table.obj"), table_obj()).unwrap();
    let text = format!(
        r#"
[precompute]
log2_n = {log2_n}
spheres = 8
grid = 8
ground_contact = {contact}
cache = "{}"

[environment]
sky = {{ sun_elevation = 35.0, sun_azimuth = 40.0, sun_radius = 4.0, sun_radiance = 300.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.3, 0.4, 0.6], horizon = [0.6, 0.6, 0.6], ground = [0.0, 0.0, 0.0], width = 512 }}

[[object]]
name = "table"
mesh = "table.obj"
translation = [{}, 0.0, {}]
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 1.6
resolution = 161
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        dir.join("cache").display(),
        shift[0],
        shift[1]
    );
    let folders = Folders::allowing([dir]).unwrap();
    Scene::parse(&text, &dir.join("contact.toml"), dir, &folders).unwrap()
}

/// Relative RMS error against the reference of the ground vertices within 0.02 (2% of
/// the table's size) of the table, and how many there are.
fn near_contact_error(e: &Engine) -> (f64, usize) {
    let eye = Vec3::new(2.0, 2.0, 2.0);
    let (r, _) = reference_colors(
        e,
        eye,
        &ReferenceOptions {
            backend: viscut_trace::Backend::best(),
            ray_offset: 1e-4,
            progress: false,
        },
    )
    .unwrap();
    let dist = contact_distances(e.objects(), 0.02);
    let ground = &contact_by_object(e.objects(), &dist, e.all_colors(), &r, 0.02)[1];
    (ground.rel_rms, ground.vertices)
}

#[test]
fn the_ground_beside_thin_legs_is_accurate_with_the_refinement() {
    let d = tempfile::tempdir().unwrap();
    let run = |contact: f32, footprints: bool, shift: [f32; 2]| {
        let opts = BuildOptions {
            footprints,
            ..BuildOptions::default()
        };
        let (mut e, _) = build_engine(&scene(d.path(), contact, shift), &opts).unwrap();
        e.update(Vec3::new(2.0, 2.0, 2.0));
        e
    };
    // Off the ground's grid, so that no ground vertex lies on a leg's face.
    let off = [0.00317, 0.00213];
    let (with, n) = near_contact_error(&run(0.03, true, off));
    let (without, _) = near_contact_error(&run(0.0, true, off));
    assert!(n >= 100, "{n} ground vertices near the legs");
    assert!(
        with < 0.02 && with < 0.4 * without,
        "near contact: {with} refined, {without} not"
    );
}

#[test]
fn ground_vertices_just_under_and_beside_a_leg_keep_to_their_side_of_it() {
    let d = tempfile::tempdir().unwrap();
    // The legs' faces 2·10⁻⁴ from rows and columns of ground vertices, some under the
    // legs and some beside them: cells there have corners on both sides.
    let shift = [0.0098, 0.0002];
    let run = |footprints: bool| {
        let opts = BuildOptions {
            footprints,
            ..BuildOptions::default()
        };
        let (mut e, _) = build_engine(&scene(d.path(), 0.03, shift), &opts).unwrap();
        e.update(Vec3::new(2.0, 2.0, 2.0));
        near_contact_error(&e).0
    };
    let (kept, blended) = (run(true), run(false));
    eprintln!("near contact: {kept} with footprints, {blended} without");
    assert!(
        kept < 0.8 * blended,
        "near contact: {kept} with footprints, {blended} without"
    );
}

#[test]
fn ground_vertices_in_refined_cells_read_the_sun_through_the_outline() {
    let d = tempfile::tempdir().unwrap();
    let off = [0.00317, 0.00213];
    // The signed distances need leaves finer than the sun's disc.
    let n = 12;
    let (mut outline, _) =
        build_engine(&scene_n(d.path(), 0.03, off, n), &BuildOptions::default()).unwrap();
    let mut blend = build_engine(&scene_n(d.path(), 0.03, off, n), &BuildOptions::default())
        .unwrap()
        .0;
    blend.set_contact_shading(ContactShading::Blend);
    let eye = Vec3::new(2.0, 2.0, 2.0);
    outline.update(eye);
    blend.update(eye);
    let (with, _) = near_contact_error(&outline);
    let (without, _) = near_contact_error(&blend);
    eprintln!("near contact: {with} through the outline, {without} blending");
    // Measured: 0.55% against 1.53%.
    assert!(
        with < 0.8 * without,
        "near contact: {with} through the outline, {without} blending"
    );
    // Only vertices whose lookups land in refined cells change: all of them within the
    // refinement's zone (0.03 of the table's bounding radius, 0.6) and a base cell of
    // the surface.
    let dist = contact_distances(outline.objects(), 0.1);
    let mut changed = 0;
    for (v, (a, b)) in outline.colors(1).iter().zip(blend.colors(1)).enumerate() {
        if a != b {
            changed += 1;
            assert!(dist[1][v] < 0.05, "vertex {v} at {} changed", dist[1][v]);
        }
    }
    assert!(changed >= 10, "{changed} vertices changed");
    // The correction follows a move, then a lighting edit, as a full recompute makes it.
    let to = Vec3::new(0.0317, 0.0, -0.0481);
    let fresh = |rotation: Option<f32>| {
        let s = scene_n(d.path(), 0.03, [to.x, to.z], n);
        let (mut f, _) = build_engine(&s, &BuildOptions::default()).unwrap();
        if let Some(r) = rotation {
            f.set_rotation(r).unwrap();
        }
        f.update(eye);
        f
    };
    let same = |e: &Engine, f: &Engine, after: &str| {
        for i in 0..2 {
            for (v, (a, b)) in e.colors(i).iter().zip(f.colors(i)).enumerate() {
                assert!(
                    (*a - *b).abs().max_element() <= 1e-6 * b.max_element().max(1e-3),
                    "object {i} vertex {v} after {after}: {a}, afresh {b}"
                );
            }
        }
    };
    outline.move_object(0, to);
    outline.update(eye);
    same(&outline, &fresh(None), "the move");
    outline.set_rotation(0.9).unwrap();
    outline.update(eye);
    same(&outline, &fresh(Some(0.9)), "the lighting edit");
}
