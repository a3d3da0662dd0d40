//! `viscut render --move` in any direction reuses the data the scene's own placement
//! made: a vertical move starts no precomputation, and off the ground field's plane the
//! ground's vertices use the spheres, exactly as a scene without ground fields does.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

use viscut_render::compare::VertexColors;

fn viscut() -> Command {
    Command::new(env!("CARGO_BIN_EXE_viscut"))
}

/// A ball at height `y` over a ground, small settings, data in `data`.
fn write_scene(dir: &Path, name: &str, y: f32, ground_field: bool) -> PathBuf {
    let data = dir.join(format!("{name}-data"));
    let text = format!(
        r#"
[precompute]
log2_n = 10
spheres = 6
grid = 4
outer = 4.0
ground_rings = 16
ground_far_rings = 4
ground_sectors = 32
ground_field = {ground_field}
cache = "{}"

[camera]
position = [2.0, 1.5, 2.0]
target = [0.0, 0.2, 0.0]

[image]
width = 64
height = 48

[environment]
sky = {{ sun_elevation = 50.0, sun_azimuth = 30.0, sun_radius = 8.0, sun_radiance = 100.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.1, 0.1, 0.1], horizon = [0.1, 0.1, 0.1], ground = [0.0, 0.0, 0.0], width = 256 }}

[[object]]
name = "ball"
primitive = "sphere"
size = 0.6
resolution = 2
translation = [0.0, {y}, 0.0]
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 3.0
resolution = 25
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        data.display()
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// Renders `scene` with `extra` arguments; returns its vertex colours.
fn render(scene: &Path, out: &Path, extra: &[&str]) -> VertexColors {
    let vcol = out.with_extension("vcol");
    let st = viscut()
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(out)
        .arg("--vertex-colors")
        .arg(&vcol)
        .args(["--backend", "bvh", "--quiet"])
        .args(extra)
        .status()
        .unwrap();
    assert!(st.success(), "render {} {extra:?}", scene.display());
    VertexColors::read(&vcol).unwrap()
}

/// The data folder's files with their sizes and modification times.
fn listing(dir: &Path) -> Vec<(String, u64, SystemTime)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| {
            let m = e.metadata().unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                m.len(),
                m.modified().unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn largest_difference(a: &VertexColors, b: &VertexColors) -> f32 {
    a.objects
        .iter()
        .zip(&b.objects)
        .flat_map(|(x, y)| {
            x.1.iter()
                .zip(&y.1)
                .map(|(p, q)| (*p - *q).abs().max_element())
        })
        .fold(0.0, f32::max)
}

#[test]
fn a_vertical_move_reuses_the_data_and_falls_back_to_the_spheres() {
    let d = tempfile::tempdir().unwrap();
    let resting = write_scene(d.path(), "resting", 0.3, true);
    let at_rest = render(&resting, &d.path().join("a.exr"), &[]);
    let data = d.path().join("resting-data");
    let before = listing(&data);
    assert_eq!(before.len(), 1, "one data file, the ball's: {before:?}");

    let lifted = render(
        &resting,
        &d.path().join("b.exr"),
        &["--move", "ball=0,0.55,0"],
    );
    assert_eq!(listing(&data), before, "a vertical move wrote no data file");
    assert!(
        largest_difference(&at_rest, &lifted) > 1e-3,
        "the move changed the shading"
    );

    // The same placement written in a scene without ground fields: the ball's SVCs and
    // VCF are the same, and off the plane the ground's vertices used the spheres.
    let written = write_scene(d.path(), "written", 0.55, false);
    let reference = render(&written, &d.path().join("c.exr"), &[]);
    let scale = reference
        .objects
        .iter()
        .flat_map(|o| o.1.iter().map(|c| c.max_element()))
        .fold(0.0, f32::max);
    assert!(
        largest_difference(&lifted, &reference) <= 1e-6 * scale,
        "moved colours equal those of the scene written at the new height"
    );
}
