//! glTF scenes (issue 16): a scene written by Blender's own exporter
//! (`tests/data/gltf/blender_parts.glb`, made by `make_blender_scene.py` there) opens
//! as one object per part with its materials and camera; its textured and
//! vertex-coloured parts match the brute-force reference; a baked scene validates and
//! opens again with its colours.

use std::path::{Path, PathBuf};

use glam::Vec3;
use viscut_core::brdf::Brdf;
use viscut_render::compare::error_stats;
use viscut_render::image_io::Tonemap;
use viscut_scene::bake::bake_glb;
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::folders::Folders;
use viscut_scene::gltf_import::{GroundChoice, scene_from_gltf};
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;
use viscut_trace::Backend;

fn blender() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/gltf/blender_parts.glb")
}

/// The glTF scene at `path` with a light precomputation into `cache`.
fn open(path: &Path, cache: &Path, ground: GroundChoice) -> Scene {
    let folders = Folders::allowing([cache]).unwrap();
    let (mut s, warnings) = scene_from_gltf(path, ground, &folders).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let p = &mut s.file.precompute;
    p.log2_n = Some(12);
    p.spheres = Some(6);
    p.grid = Some(6);
    p.ground_rings = Some(16);
    p.ground_far_rings = Some(4);
    p.ground_sectors = Some(32);
    p.data_dir = Some(cache.to_path_buf());
    s.file.image.width = 320;
    s.file.image.height = 180;
    s
}

#[test]
fn a_blender_scene_opens_as_one_object_per_part() {
    let d = tempfile::tempdir().unwrap();
    let s = open(&blender(), d.path(), GroundChoice::Auto);
    let names: Vec<String> = (0..s.file.objects.len())
        .map(|i| s.object_name(i))
        .collect();
    assert_eq!(
        names,
        ["Floor", "Pedestal", "Ball", "Vase", "Knob", "Knob.001"]
    );
    let floor = &s.file.objects[0];
    assert!(floor.is_ground(), "the floor-like part is the ground");
    assert_eq!(floor.translation, [0.0, 0.0, 0.0]);
    let ped = &s.file.objects[1];
    assert_eq!(ped.node, Some(1));
    assert_eq!(ped.translation, [0.0, 0.25, 0.0]);
    let Brdf::MetallicRoughness(m) = &ped.material else {
        panic!("{:?}", ped.material)
    };
    assert_eq!((m.metallic, m.roughness), (1.0, 0.35));
    assert_eq!(s.file.camera.position, Some([3.2, 2.4, 3.6]));
    // Without a ground, the floor is an object like the others.
    let none = open(&blender(), d.path(), GroundChoice::None);
    assert!(none.file.objects.iter().all(|o| !o.is_ground()));
    // The scene as TOML reads back as the same scene.
    let text = s.to_toml();
    let folders = Folders::allowing([d.path()]).unwrap();
    let back = Scene::parse(&text, Path::new("imported.toml"), &s.base, &folders).unwrap();
    assert_eq!(back.file, s.file, "{text}");
}

/// The Blender scene's textured ball on a ground and its vertex-coloured vase, each
/// with its glTF material (`albedo = false`: without the file's albedo).
fn albedo_scene(cache: &Path, albedo: bool) -> Scene {
    let text = format!(
        r#"
[precompute]
log2_n = 12
spheres = 12
grid = 12
spacing = "geometric"
ground_rings = 16
ground_far_rings = 4
ground_sectors = 32
cache = "{cache}"

[[object]]
name = "Ball"
mesh = "blender_parts.glb"
node = 2
normals = "file"
file_albedo = {albedo}
translation = [0.0, 0.3, 0.0]
material = {{ model = "metallic-roughness", base_color = [1.0, 1.0, 1.0], metallic = 0.0, roughness = 0.4 }}

[[object]]
name = "Vase"
mesh = "blender_parts.glb"
node = 3
normals = "file"
file_albedo = {albedo}
translation = [-1.5, 0.4, 1.5]
material = {{ model = "metallic-roughness", base_color = [1.0, 1.0, 1.0], metallic = 0.0, roughness = 0.3 }}

[[object]]
name = "ground"
primitive = "ground"
size = 4.0
resolution = 33
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        cache = cache.display()
    );
    let base = blender().parent().unwrap().to_path_buf();
    let folders = Folders::allowing([cache]).unwrap();
    Scene::parse(&text, Path::new("albedo.toml"), &base, &folders).unwrap()
}

/// Relative RMS error of each object against the brute-force reference.
fn errors(s: &Scene) -> (Vec<f64>, viscut_render::engine::Engine) {
    let (mut e, _) = build_engine(s, &BuildOptions::default()).unwrap();
    let camera = scene_camera(s, &e);
    e.update(camera.position);
    let opts = ReferenceOptions {
        backend: Backend::best(),
        ray_offset: s.precompute_params().ray_offset,
        progress: false,
    };
    let (reference, _) = reference_colors(&e, camera.position, &opts).unwrap();
    let errs = (0..e.objects().len())
        .map(|i| error_stats(e.colors(i), &reference[i]).rel_rms)
        .collect();
    (errs, e)
}

#[test]
fn textured_and_vertex_coloured_parts_match_the_reference() {
    let d = tempfile::tempdir().unwrap();
    let (with, e) = errors(&albedo_scene(d.path(), true));
    let (without, _) = errors(&albedo_scene(d.path(), false));
    eprintln!("relative RMS with the file's albedo {with:?}, without {without:?}");
    for (i, name) in [(0, "Ball"), (1, "Vase")] {
        assert!(e.objects()[i].albedo.is_some(), "{name} has an albedo");
        // The albedo costs no accuracy: the error stays the scene's own (relative to
        // colours it darkens unevenly, so within a factor, not equal).
        assert!(
            with[i] <= 2.5 * without[i] + 2e-3,
            "{name}: {:.4} with the albedo, {:.4} without",
            with[i],
            without[i]
        );
    }
    assert!(with[0] <= 0.01, "the textured ball: {:.4}", with[0]);
    // The albedo is really applied: the checker's blue and orange squares differ.
    let ball = e.colors(0);
    let blue = ball.iter().filter(|c| c.z > 1.5 * c.x).count();
    let orange = ball.iter().filter(|c| c.x > 1.5 * c.z).count();
    assert!(blue > 50 && orange > 50, "{blue} blue, {orange} orange");
}

#[test]
fn material_edits_over_an_albedo_equal_a_fresh_build() {
    let d = tempfile::tempdir().unwrap();
    let mut s = albedo_scene(d.path(), true);
    s.file.precompute.log2_n = Some(10);
    let (mut e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let camera = scene_camera(&s, &e);
    e.update(camera.position);
    // Edits in turn, then the last one built from nothing.
    let edits = [
        Brdf::MetallicRoughness(viscut_core::brdf::MetallicRoughness {
            base_color: [0.3, 0.9, 0.5],
            metallic: 0.7,
            roughness: 0.25,
        }),
        Brdf::Lambert(viscut_core::brdf::Lambert {
            albedo: [0.6, 0.2, 0.9],
        }),
        Brdf::Unlit(viscut_core::brdf::Unlit {
            color: [0.5, 0.5, 1.0],
        }),
        Brdf::MetallicRoughness(viscut_core::brdf::MetallicRoughness {
            base_color: [0.9, 0.8, 0.1],
            metallic: 0.2,
            roughness: 0.6,
        }),
    ];
    for b in &edits {
        e.set_brdf(0, b.clone());
        e.update(camera.position);
    }
    s.file.objects[0].material = edits[3].clone();
    let (mut fresh, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    fresh.update(camera.position);
    for i in 0..e.objects().len() {
        assert_eq!(e.colors(i), fresh.colors(i), "{}", e.objects()[i].name);
    }
    // Unlit with an albedo shows colour × albedo, whatever the light.
    e.set_brdf(0, edits[2].clone());
    e.update(camera.position);
    let a = e.objects()[0].albedo.clone().unwrap();
    for (c, a) in e.colors(0).iter().zip(a.iter()) {
        assert!((*c - Vec3::new(0.5, 0.5, 1.0) * *a).abs().max_element() < 1e-6);
    }
}

#[test]
fn instances_of_one_mesh_share_their_data() {
    let d = tempfile::tempdir().unwrap();
    let mut s = open(&blender(), d.path(), GroundChoice::Auto);
    s.file.precompute.log2_n = Some(10);
    let (_, report) = build_engine(&s, &BuildOptions::default()).unwrap();
    // Five mesh parts, four meshes: the two knobs share one data file.
    let files: std::collections::BTreeSet<_> = report.data_files.iter().map(|f| &f.0).collect();
    assert_eq!(files.len(), 4, "{files:?}");
}

#[test]
fn a_baked_scene_opens_again_with_its_colours() {
    let d = tempfile::tempdir().unwrap();
    let mut s = open(&blender(), d.path(), GroundChoice::Auto);
    s.file.precompute.log2_n = Some(10);
    let (mut e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let camera = scene_camera(&s, &e);
    e.update(camera.position);
    let glb = bake_glb(&e, &camera, 16.0 / 9.0, (0.5, Tonemap::Aces)).unwrap();
    validate(&glb);
    let baked = d.path().join("baked.glb");
    std::fs::write(&baked, &glb).unwrap();
    let again = open(&baked, d.path(), GroundChoice::Auto);
    assert_eq!(
        again.file.image.tonemap,
        Tonemap::Clamp,
        "shown as they are"
    );
    assert!(
        again.file.objects[0].is_ground(),
        "the baked floor is the ground"
    );
    let (mut e2, _) = build_engine(&again, &BuildOptions::default()).unwrap();
    let cam2 = scene_camera(&again, &e2);
    assert!(
        (cam2.position - camera.position).length() < 1e-4,
        "the camera is kept"
    );
    e2.update(cam2.position);
    let k = 0.5f32.exp2();
    for i in 0..e.objects().len() {
        let want: Vec<Vec3> = e
            .colors(i)
            .iter()
            .map(|c| {
                Vec3::from(
                    c.to_array()
                        .map(|x| viscut_render::image_io::tonemap(x * k, Tonemap::Aces)),
                )
            })
            .collect();
        let got = e2.colors(i);
        assert_eq!(got.len(), want.len(), "{}", e.objects()[i].name);
        let worst = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (*a - *b).abs().max_element())
            .fold(0.0f32, f32::max);
        assert!(worst < 1e-5, "{}: {worst}", e.objects()[i].name);
    }
}

/// Runs the Khronos glTF validator (npm `gltf-validator`) on `glb` and fails on any
/// error it reports; skips with a message where node or the validator is absent,
/// unless `VISCUT_REQUIRE_GLTF_VALIDATOR` is set (as `.ci/run` sets it).
fn validate(glb: &[u8]) {
    let required = std::env::var_os("VISCUT_REQUIRE_GLTF_VALIDATOR").is_some();
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("out.glb");
    std::fs::write(&file, glb).unwrap();
    let script = r#"
let v;
try { v = require('gltf-validator'); } catch (e) { console.log('ABSENT'); process.exit(0); }
const bytes = new Uint8Array(require('fs').readFileSync(process.argv[1]));
v.validateBytes(bytes).then((r) => {
  console.log(JSON.stringify(r.issues));
  process.exit(r.issues.numErrors > 0 ? 1 : 0);
}, (e) => { console.log(String(e)); process.exit(2); });
"#;
    let out = match std::process::Command::new("node")
        .arg("-e")
        .arg(script)
        .arg(&file)
        .output()
    {
        Ok(o) => o,
        Err(_) => {
            assert!(
                !required,
                "node is not installed, and the validator is required"
            );
            eprintln!("skipped: node is not installed (the Khronos glTF validator runs on it)");
            return;
        }
    };
    let text = String::from_utf8_lossy(&out.stdout);
    if text.trim() == "ABSENT" {
        assert!(
            !required,
            "gltf-validator is absent (NODE_PATH), and it is required"
        );
        eprintln!(
            "skipped: the npm package gltf-validator is absent (set NODE_PATH to where it is)"
        );
        return;
    }
    assert!(out.status.success(), "the validator reports: {text}");
    assert!(
        text.contains("\"numErrors\":0") && text.contains("\"numWarnings\":0"),
        "{text}"
    );
}
