//! The viewer driven headless (egui_kittest on wgpu; lavapipe where there is no GPU): a
//! BRDF slider, a drag of an object, a lighting rotation, the state after each, and
//! snapshots against stored images.

use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use glam::Vec3;
use viscut_core::brdf::Brdf;
use viscut_scene::build::BuildOptions;
use viscut_scene::scene::Scene;
use viscut_trace::Backend;
use viscut_view::{ViewOptions, ViewerApp};

fn scene(cache: &Path) -> Scene {
    let text = format!(
        r#"
[camera]
position = [1.6, 1.1, 2.0]
target = [0.0, 0.25, 0.0]
fov = 40
[image]
exposure = -0.5
[environment]
sky = {{ sun_elevation = 40.0, sun_azimuth = 40.0, width = 256 }}
[precompute]
log2_n = 10
spheres = 4
grid = 4
ground_rings = 16
ground_far_rings = 8
ground_sectors = 32
cache = "{}"
[[object]]
name = "ball"
primitive = "sphere"
size = 0.5
resolution = 3
translation = [0.0, 0.05, 0.0]
material = {{ model = "blinn-phong", diffuse = [0.6, 0.2, 0.1], specular = [0.3, 0.3, 0.3], exponent = 15.0 }}
[[object]]
name = "ground"
primitive = "ground"
size = 3.0
resolution = 17
material = {{ model = "lambert", albedo = [0.6, 0.6, 0.6] }}
"#,
        cache.display()
    );
    // The cache is a temporary folder outside the scene's.
    let folders = viscut_scene::folders::Folders::allowing([cache]).unwrap();
    Scene::parse(
        &text,
        Path::new("viewer-test.toml"),
        Path::new("."),
        &folders,
    )
    .unwrap()
}

/// Whether wgpu finds an adapter here (a GPU or lavapipe).
fn have_adapter() -> bool {
    let instance = eframe::egui_wgpu::wgpu::Instance::default();
    let ok = pollster_block(instance.request_adapter(&Default::default())).is_ok();
    if !ok {
        eprintln!("skipped: no wgpu adapter (install mesa-vulkan-drivers for lavapipe)");
    }
    ok
}

fn pollster_block<F: std::future::Future>(f: F) -> F::Output {
    // A minimal executor: wgpu's request_adapter completes without a real reactor.
    let waker = std::task::Waker::noop();
    let mut cx = std::task::Context::from_waker(waker);
    let mut f = std::pin::pin!(f);
    loop {
        if let std::task::Poll::Ready(v) = f.as_mut().poll(&mut cx) {
            return v;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
}

fn wait_for(h: &mut Harness<'_, ViewerApp>, what: &str, mut done: impl FnMut(&ViewerApp) -> bool) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "timed out waiting for {what}; messages: {:?}",
            h.state().messages().collect::<Vec<_>>()
        );
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run_steps(3);
}

/// The viewer on the test scene (data cached in `cache`), 900 × 560, after its first
/// result.
fn start_viewer(cache: &Path) -> Harness<'static, ViewerApp> {
    start(scene(cache), None)
}

/// The viewer on `scene` (read from `path`), 900 × 560, after its first result.
fn start(scene: Scene, path: Option<std::path::PathBuf>) -> Harness<'static, ViewerApp> {
    let opts = ViewOptions {
        scene,
        scene_path: path,
        build: BuildOptions {
            backend: Backend::Bvh,
            ..Default::default()
        },
        screenshot: None,
        size: [900.0, 560.0],
        measure: None,
    };
    let outcome = Arc::new(Mutex::new(None));
    let mut h = Harness::builder()
        .with_size(egui::vec2(900.0, 560.0))
        .wgpu()
        .build_eframe(|cc| ViewerApp::new(cc, opts, outcome));
    wait_for(&mut h, "the first result", |a| a.ready());
    h
}

fn exponent(b: &Brdf) -> f32 {
    match b {
        Brdf::BlinnPhong(m) => m.exponent,
        _ => panic!("the ball is Blinn-Phong"),
    }
}

#[test]
fn slider_drag_and_rotation_update_the_view() {
    if !have_adapter() {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let mut h = start_viewer(d.path());
    // Stored beside this file, whatever the working directory of the run.
    let snap = SnapshotOptions::new()
        .threshold(2.0)
        .max_failed_pixels(400)
        .output_path(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots"));
    // The status line carries timings, which differ from run to run: masked in both
    // snapshots.
    let status = egui::Rect::from_min_max(egui::pos2(0.0, 530.0), egui::pos2(900.0, 560.0));
    h.mask(status);
    h.snapshot_options("viewer-initial", &snap);

    drag_the_exponent_slider(&mut h);
    drag_the_ball(&mut h);
    rotate_the_lighting(&mut h);
    h.remove_cursor();
    h.run_steps(2);
    h.mask(status);
    h.snapshot_options("viewer-edited", &snap);
}

/// 1. Drag the exponent slider to the right.
fn drag_the_exponent_slider(h: &mut Harness<'_, ViewerApp>) {
    let before = exponent(&h.state().brdfs()[0]);
    let colours0 = h.state().shaded().unwrap().colors[0].clone();
    let results = h.state().results;
    let r = h.get_by_role_and_label(Role::Slider, "exponent").rect();
    h.drag_at(egui::pos2(r.left() + 0.3 * r.width(), r.center().y));
    h.step();
    h.hover_at(egui::pos2(r.left() + 0.8 * r.width(), r.center().y));
    h.step();
    h.drop_at(egui::pos2(r.left() + 0.8 * r.width(), r.center().y));
    h.run_steps(2);
    let after = exponent(&h.state().brdfs()[0]);
    assert!(after > before, "exponent {before} → {after}");
    wait_for(h, "re-shading after the slider", |a| a.results > results);
    assert_ne!(
        h.state().shaded().unwrap().colors[0],
        colours0,
        "the ball re-shaded"
    );
}

/// 2. Drag the ball along the ground.
fn drag_the_ball(h: &mut Harness<'_, ViewerApp>) {
    let t0 = h.state().translations()[0];
    let centre = h
        .state()
        .project(t0 + Vec3::new(0.0, 0.25, 0.0))
        .expect("the ball is in view");
    let results = h.state().results;
    h.drag_at(centre);
    h.step();
    for k in 1..=6 {
        h.hover_at(centre + egui::vec2(12.0 * k as f32, 4.0 * k as f32));
        h.step();
    }
    h.drop_at(centre + egui::vec2(72.0, 24.0));
    h.run_steps(2);
    let t1 = h.state().translations()[0];
    assert!(
        (t1 - t0).length() > 0.05 && (t1.y - t0.y).abs() < 1e-6,
        "ball moved along the ground: {t0} → {t1}"
    );
    // The drag's frames are previews; the release's result is exact.
    wait_for(h, "the move's exact result", |a| {
        let s = a.shaded().unwrap();
        a.results > results && s.translations[0] == t1 && s.exact
    });
}

/// 3. Rotate the lighting.
fn rotate_the_lighting(h: &mut Harness<'_, ViewerApp>) {
    let rot0 = h.state().rotation();
    let colours1 = h.state().shaded().unwrap().colors[1].clone();
    let results = h.state().results;
    let r = h.get_by_role_and_label(Role::Slider, "rotation").rect();
    h.drag_at(egui::pos2(r.center().x, r.center().y));
    h.step();
    h.hover_at(egui::pos2(r.left() + 0.85 * r.width(), r.center().y));
    h.step();
    h.drop_at(egui::pos2(r.left() + 0.85 * r.width(), r.center().y));
    h.run_steps(2);
    assert!(
        h.state().rotation() > rot0 + 10.0,
        "rotation {rot0} → {}",
        h.state().rotation()
    );
    wait_for(h, "re-lighting", |a| a.results > results);
    assert_ne!(
        h.state().shaded().unwrap().colors[1],
        colours1,
        "the ground's shading follows the sun"
    );
}

#[test]
fn a_bad_map_is_a_message_not_a_crash() {
    if !have_adapter() {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("broken.hdr");
    std::fs::write(&bad, b"not a map").unwrap();
    let mut h = start_viewer(d.path());
    // Put the broken path in the map field and press Load.
    h.state_mut().set_map_path(&bad.display().to_string());
    h.get_by_label("Load").click();
    wait_for(&mut h, "the error message", |a| {
        a.messages().any(|m| m.contains("broken.hdr"))
    });
    assert!(h.state().ready(), "the viewer still has its last result");
}

/// Asks the window to close, as the window manager's close button does.
fn ask_to_close(h: &mut Harness<'_, ViewerApp>) {
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.step();
    h.step();
}

#[test]
fn quitting_with_unsaved_changes_offers_to_save() {
    if !have_adapter() {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let mut h = start_viewer(d.path());
    let saved = d.path().join("kept.toml");
    h.state_mut().set_save_path(&saved.display().to_string());
    assert!(!h.state().has_unsaved_changes(), "nothing edited yet");
    ask_to_close(&mut h);
    assert!(!h.state().quit_prompt_open(), "no prompt without edits");
    rotate_the_lighting(&mut h);
    assert!(h.state().has_unsaved_changes());
    ask_to_close(&mut h);
    assert!(h.state().quit_prompt_open(), "the close is held back");
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(!h.state().quit_prompt_open());
    ask_to_close(&mut h);
    h.get_by_label("Save and quit").click();
    h.run_steps(2);
    let text = std::fs::read_to_string(&saved).expect("the scene was saved");
    assert!(text.contains("rotation"), "{text}");
    assert!(!h.state().has_unsaved_changes());
}

#[test]
fn a_gltf_scene_opens_part_by_part_and_saves_as_gltf_parts() {
    if !have_adapter() {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let glb = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/gltf/blender_parts.glb");
    let folders = viscut_scene::folders::Folders::allowing([d.path()]).unwrap();
    let (mut scene, _) = viscut_scene::gltf_import::scene_from_gltf(
        &glb,
        viscut_scene::gltf_import::GroundChoice::Auto,
        &folders,
    )
    .unwrap();
    let p = &mut scene.file.precompute;
    (p.log2_n, p.spheres, p.grid) = (Some(10), Some(4), Some(4));
    (p.ground_rings, p.ground_far_rings, p.ground_sectors) = (Some(8), Some(4), Some(16));
    p.data_dir = Some(d.path().to_path_buf());
    let mut h = start(scene, Some(glb.clone()));
    // Every part is an object of its own, with its glTF material's factors to edit.
    for part in ["Pedestal", "Ball", "Vase", "Knob", "Knob.001"] {
        let _ = h.get_by_label(part);
    }
    h.get_by_label("Ball").click();
    h.run_steps(3);
    for factor in ["base_color", "metallic", "roughness"] {
        assert!(
            h.query_all_by_label(factor).next().is_some(),
            "the panel shows {factor}"
        );
    }
    let saved = d.path().join("parts.toml");
    h.state_mut().set_save_path(&saved.display().to_string());
    h.get_by_label("Save scene").click();
    h.run_steps(2);
    let text = std::fs::read_to_string(&saved).expect("the scene was saved");
    assert!(
        text.contains("blender_parts.glb")
            && text.contains("node = 2")
            && text.contains("metallic-roughness"),
        "{text}"
    );
}

#[test]
fn shift_drag_turns_the_ball_and_saving_keeps_the_turn() {
    if !have_adapter() {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let mut h = start_viewer(d.path());
    let t0 = h.state().translations()[0];
    let centre = h
        .state()
        .project(t0 + Vec3::new(0.0, 0.25, 0.0))
        .expect("the ball is in view");
    let results = h.state().results;
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::SHIFT));
    h.drag_at(centre);
    h.step();
    for k in 1..=6 {
        h.hover_at(centre + egui::vec2(10.0 * k as f32, 0.0));
        h.step();
    }
    h.drop_at(centre + egui::vec2(60.0, 0.0));
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.run_steps(2);
    // Turned about +Y, not moved.
    let q = h.state().rotation_of(0);
    let angle = viscut_core::rotate::yaw_of(q).expect("about +Y");
    assert!(
        angle.to_degrees().abs() > 10.0,
        "turned by {}°",
        angle.to_degrees()
    );
    assert_eq!(h.state().translations()[0], t0, "not moved");
    wait_for(&mut h, "the turn's exact result", |a| {
        let s = a.shaded().unwrap();
        a.results > results && s.rotations[0].abs_diff_eq(q, 1e-6) && s.exact
    });
    let saved = d.path().join("turned.toml");
    h.state_mut().set_save_path(&saved.display().to_string());
    h.get_by_label("Save scene").click();
    h.run_steps(2);
    let text = std::fs::read_to_string(&saved).expect("the scene was saved");
    let back: toml::Value = toml::from_str(&text).unwrap();
    let r = back["object"][0]["rotation"]
        .as_float()
        .expect("a yaw in degrees") as f32;
    assert!(
        (r - angle.to_degrees()).abs() < 1e-3,
        "{r} saved for {}",
        angle.to_degrees()
    );
}
