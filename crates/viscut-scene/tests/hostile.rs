//! Issue 14: scene values that are out of range, contradictory or absurd. Each is
//! refused before anything is allocated, with a message naming the file, the key and
//! the limit, or corrected with a warning.

use std::path::Path;

use viscut_scene::folders::Folders;
use viscut_scene::scene::Scene;

fn parse(text: &str) -> Result<Scene, String> {
    Scene::parse(
        text,
        Path::new("hostile.toml"),
        Path::new("."),
        &Folders::none(),
    )
    .map_err(|e| e.to_string())
}

/// Asserts that `text` is refused with a message holding the file and every word.
fn refused(text: &str, words: &[&str]) {
    let e = match parse(text) {
        Err(e) => e,
        Ok(_) => panic!("accepted:\n{text}"),
    };
    assert!(e.contains("hostile.toml"), "{e}");
    for w in words {
        assert!(e.contains(w), "{e:?} lacks {w:?}\n{text}");
    }
}

const SPHERE: &str = "[[object]]\nprimitive = \"sphere\"\n";

#[test]
fn resolutions_are_refused_before_they_allocate() {
    for (shape, r, limit) in [
        ("ground", 70_000, "2..=2049"),
        ("ground", 1_000_000, "2..=2049"),
        ("sphere", 20, "0..=8"),
        ("teapot", 100_000, "1..=64"),
    ] {
        let text = format!("[[object]]\nprimitive = \"{shape}\"\nresolution = {r}\n");
        refused(&text, &["object[0]", "resolution", limit, &r.to_string()]);
    }
    refused(
        "[[object]]\nmesh = \"x.obj\"\nresolution = 3\n",
        &["only a primitive"],
    );
    refused(
        "[[object]]\nprimitive = \"sphere\"\nweld = 2.0\n",
        &["weld", "0..1"],
    );
    refused(
        "[[object]]\nprimitive = \"sphere\"\ntranslation = [1e20, 0.0, 0.0]\n",
        &["translation", "1e8"],
    );
}

#[test]
fn image_sizes_that_aborted_or_overflowed() {
    refused(
        &format!("[image]\nwidth = 4096\nheight = 4096\nsamples = 8\n{SPHERE}"),
        &["image", "1073741824 samples", "limit"],
    );
    refused(
        &format!("[image]\nwidth = 16384\nheight = 16384\nsamples = 8\n{SPHERE}"),
        &["image", "limit"],
    );
    refused(&format!("[image]\nwidth = 0\n{SPHERE}"), &["image sizes"]);
    refused(
        &format!("[image]\nsamples = 9\n{SPHERE}"),
        &["samples must be within 1..=8"],
    );
    assert!(
        parse(&format!(
            "[image]\nwidth = 4096\nheight = 4096\nsamples = 2\n{SPHERE}"
        ))
        .is_ok()
    );
}

#[test]
fn exposures_that_rendered_black() {
    for e in ["nan", "inf", "-inf", "1000.0"] {
        refused(
            &format!("[image]\nexposure = {e}\n{SPHERE}"),
            &["image.exposure", "±64 stops"],
        );
    }
    assert!(parse(&format!("[image]\nexposure = -3.0\n{SPHERE}")).is_ok());
}

#[test]
fn cameras_that_rendered_one_flat_colour() {
    refused(
        &format!("[camera]\nposition = [1.0, 2.0, 3.0]\ntarget = [1.0, 2.0, 3.0]\n{SPHERE}"),
        &["camera.target", "is the camera's position"],
    );
    refused(
        &format!("[camera]\nup = [0.0, 0.0, 0.0]\n{SPHERE}"),
        &["camera.up", "[0, 0, 0]"],
    );
    refused(
        &format!("[camera]\nposition = [nan, 0.0, 0.0]\n{SPHERE}"),
        &["camera.position", "finite"],
    );
    refused(
        &format!("[camera]\ntarget = [inf, 0.0, 0.0]\n{SPHERE}"),
        &["camera.target", "finite"],
    );
    // Straight down with the default up: accepted, and corrected when the camera is
    // made (viscut_render::camera::Camera::upright).
    let down = parse(&format!(
        "[camera]\nposition = [0.0, 5.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\n{SPHERE}"
    ));
    assert!(down.is_ok());
    let c = viscut_render::camera::Camera {
        position: glam::Vec3::new(0.0, 5.0, 0.0),
        target: glam::Vec3::ZERO,
        up: glam::Vec3::Y,
        fov_y: 0.7,
    };
    let (fixed, warning) = c.upright();
    let w = warning.expect("a warning");
    assert!(
        w.contains("camera.up") && w.contains("line of sight"),
        "{w}"
    );
    assert!(fixed.up.dot(glam::Vec3::Y).abs() < 1e-6);
    assert!(fixed.view().is_finite());
    let (same, none) = viscut_render::camera::Camera {
        up: glam::Vec3::X,
        ..c
    }
    .upright();
    assert!(none.is_none() && same.up == glam::Vec3::X);
}

#[test]
fn sky_and_environment_values_out_of_range() {
    for v in ["nan", "200.0", "-91.0"] {
        refused(
            &format!("[environment]\nsky = {{ sun_elevation = {v} }}\n{SPHERE}"),
            &["environment.sky", "sun_elevation"],
        );
    }
    refused(
        &format!("[environment]\nsky = {{ sun_radiance = -1.0 }}\n{SPHERE}"),
        &["sun_radiance"],
    );
    refused(
        &format!("[environment]\nintensity = inf\n{SPHERE}"),
        &["environment.intensity"],
    );
    refused(
        &format!("[environment]\nrotation = nan\n{SPHERE}"),
        &["environment.rotation"],
    );
    assert!(
        parse(&format!(
            "[environment]\nsky = {{ sun_elevation = -10.0 }}\n{SPHERE}"
        ))
        .is_ok()
    );
}

/// Issue 14, item 6: a scene's paths lead only into its folder, or into one the user
/// allows; the refusal names the key and the path.
#[test]
fn scene_paths_stay_inside_the_scene_folder_unless_allowed() {
    let root = tempfile::tempdir().unwrap();
    let scene_dir = root.path().join("scene");
    let other = root.path().join("other");
    std::fs::create_dir_all(scene_dir.join("models")).unwrap();
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(scene_dir.join("models/a.obj"), "v 0 0 0\n").unwrap();
    std::fs::write(other.join("b.obj"), "v 0 0 0\n").unwrap();
    std::fs::write(other.join("sky.hdr"), "").unwrap();
    let file = scene_dir.join("s.toml");
    let load = |text: &str, folders: &Folders| {
        std::fs::write(&file, text).unwrap();
        Scene::load(&file, folders).map_err(|e| e.to_string())
    };
    let mesh = |m: &str| format!("[[object]]\nmesh = \"{m}\"\n");
    load(&mesh("models/a.obj"), &Folders::none()).unwrap();
    let outside = [
        (mesh("../other/b.obj"), "object[0].mesh", "../other/b.obj"),
        (mesh("/etc/passwd"), "object[0].mesh", "/etc/passwd"),
        (
            format!("[environment]\nmap = \"../other/sky.hdr\"\n{SPHERE}"),
            "environment.map",
            "../other/sky.hdr",
        ),
        (
            format!("[precompute]\ncache = \"../other/cache\"\n{SPHERE}"),
            "precompute.cache",
            "../other/cache",
        ),
        (
            format!("[precompute]\ncache = \"/tmp/../etc\"\n{SPHERE}"),
            "precompute.cache",
            "/tmp/../etc",
        ),
    ];
    for (text, key, path) in &outside {
        let e = load(text, &Folders::none()).expect_err(text);
        for w in ["s.toml", key, path, "leads outside", "--allow"] {
            assert!(e.contains(w), "{w:?} missing from: {e}");
        }
    }
    // Allowing the other folder lets its files be read, and nothing else.
    let allowed = Folders::allowing([&other]).unwrap();
    for (text, _, path) in &outside[..4] {
        let r = load(text, &allowed);
        assert!(
            *path == "/etc/passwd" || r.is_ok(),
            "{path}: {}",
            r.unwrap_err()
        );
    }
    assert!(load(&outside[1].0, &allowed).is_err());
}
