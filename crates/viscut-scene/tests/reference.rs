//! The brute-force reference where rays start next to another surface (issue 13, item
//! 4): a vertex just above the ground, facing it, is in the ground's shadow; a ground
//! vertex just inside a box standing on it is in the dark, and one under a box raised a
//! hair above the ground sees the sky through the gap.

use std::path::Path;

use glam::Vec3;
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_scene::folders::Folders;
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

/// The small precomputation of these scenes with N = 2^`log2_n`, but for the data
/// folder.
fn small(log2_n: u32) -> String {
    format!(
        "[precompute]
log2_n = {log2_n}
spheres = 4
grid = 4
ground_rings = 8
ground_far_rings = 4
ground_sectors = 16
"
    )
}

/// A ball whose lowest point is `gap` above a ground, under a sky whose lower
/// hemisphere is bright (0.5) and upper one dark but for the sun.
fn scene(cache: &Path, gap: f32, x: f32) -> Scene {
    let text = format!(
        r#"
{small}cache = "{}"

[environment]
sky = {{ sun_elevation = 50.0, sun_azimuth = 30.0, sun_radius = 8.0, sun_radiance = 100.0, sun_color = [1.0, 1.0, 1.0], zenith = [0.0, 0.0, 0.0], horizon = [0.0, 0.0, 0.0], ground = [0.5, 0.5, 0.5], width = 256 }}

[[object]]
name = "ball"
primitive = "sphere"
size = 0.6
resolution = 3
translation = [{x}, {gap}, {z}]
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 4.0
resolution = 9
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        cache.display(),
        small = small(10),
        z = 0.6 * x
    );
    let folders = Folders::allowing([cache]).unwrap();
    Scene::parse(
        &text,
        Path::new("reference-test.toml"),
        Path::new("."),
        &folders,
    )
    .unwrap()
}

#[test]
fn a_vertex_just_above_the_ground_facing_it_is_in_its_shadow() {
    let d = tempfile::tempdir().unwrap();
    // Right over a vertex of the ground's grid (where rays meet shared edges), and
    // over the inside of a triangle; at 10⁻⁵, at the ray offset (3·10⁻⁵ here) and above.
    for (gap, x) in [
        (1e-5f32, 0.0f32),
        (3e-5, 0.0),
        (1e-3, 0.0),
        (1e-5, 0.123),
        (3e-5, 0.123),
    ] {
        let s = scene(d.path(), gap, x);
        let (e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
        let ball = &e.objects()[0];
        let world = ball.world_positions();
        let (v, low) = world
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.y.total_cmp(&b.1.y))
            .unwrap();
        assert!(
            (low.y - gap).abs() < 0.1 * gap,
            "lowest vertex at {}",
            low.y
        );
        assert!(ball.mesh.normals[v].y < -0.99, "{}", ball.mesh.normals[v]);
        let opts = ReferenceOptions {
            backend: viscut_trace::Backend::best(),
            ray_offset: 1e-4,
            progress: false,
        };
        let (r, _) = reference_colors(&e, Vec3::new(2.0, 1.0, 2.0), &opts).unwrap();
        // Unshadowed, the ground's half of the sky would give albedo × 0.5 = 0.4; the
        // ground (2 units on every side) leaves only directions within 10⁻³ rad of the
        // horizon, at cosines under 0.01.
        let c = r[0][v];
        assert!(
            c.max_element() < 4e-3,
            "gap {gap}: {c} at the lowest vertex (0.4 unshadowed)"
        );
    }
}

/// A closed box whose bottom face lies `gap` above a ground (0: on it) and whose +x face
/// lies `inset` beyond the ground's grid vertex at the origin (short of it where `inset`
/// is negative), under a uniform sky, N = 2^`log2_n`.
fn box_scene(dir: &Path, (gap, inset): (f32, f32), log2_n: u32) -> Scene {
    let obj = viscut_testkit::boxes::boxes_obj(&[(
        Vec3::new(-0.2, gap, -0.1),
        Vec3::new(inset, 0.3, 0.1),
    )]);
    let mesh = dir.join(format!("box{gap}-{inset}.obj"));
    std::fs::write(&mesh, obj).unwrap();
    let text = format!(
        r#"
{small}cache = "{}"

[environment]
sky = {{ sun_elevation = 50.0, sun_azimuth = 30.0, sun_radius = 2.0, sun_radiance = 0.01, sun_color = [1.0, 1.0, 1.0], zenith = [1.0, 1.0, 1.0], horizon = [1.0, 1.0, 1.0], ground = [0.0, 0.0, 0.0], width = 256 }}

[[object]]
name = "box"
mesh = "{}"
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 4.0
resolution = 9
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        dir.display(),
        mesh.display(),
        small = small(log2_n)
    );
    let folders = Folders::allowing([dir]).unwrap();
    Scene::parse(&text, Path::new("box-test.toml"), Path::new("."), &folders).unwrap()
}

/// The reference's colour (red) at the ground's vertex at the origin.
fn reference_at_the_origin(s: &Scene) -> f32 {
    let (e, _) = build_engine(s, &BuildOptions::default()).unwrap();
    let ground = &e.objects()[1];
    let v = ground
        .world_positions()
        .iter()
        .position(|p| p.length() < 1e-6)
        .expect("a ground vertex at the origin");
    let opts = ReferenceOptions {
        backend: viscut_trace::Backend::best(),
        ray_offset: 1e-4,
        progress: false,
    };
    let (r, _) = reference_colors(&e, Vec3::new(2.0, 1.0, 2.0), &opts).unwrap();
    r[1][v].x
}

#[test]
fn a_ground_vertex_just_inside_a_standing_box_is_dark_and_one_just_outside_is_not() {
    let d = tempfile::tempdir().unwrap();
    // 5·10⁻⁵ from the face, under the ray offset of the ground's vertices (10⁻⁴ of its
    // radius 2.83): rays from inside leave through the face within t_near unless a
    // ground's t_near stays at rounding.
    let seen: Vec<f32> = [5e-5f32, -5e-5]
        .iter()
        .map(|&inset| reference_at_the_origin(&box_scene(d.path(), (0.0, inset), 10)))
        .collect();
    // Unshadowed, the uniform sky gives albedo × 1 = 0.5; beside the box's face half
    // the sky is left, less what the box's top hides.
    assert!(
        seen[0] < 2e-3,
        "inside the box: {} (0.5 unshadowed)",
        seen[0]
    );
    assert!(
        seen[1] > 0.15 && seen[1] < 0.3,
        "beside the box: {} (0.5 unshadowed)",
        seen[1]
    );
}

#[test]
fn a_ground_vertex_under_a_rim_a_hair_above_the_ground_sees_the_sky_through_the_gap() {
    // The box's bottom 10⁻⁴ above the plane, under the ray offset of the ground's
    // vertices (2.8·10⁻⁴), its +x face 10⁻⁴ beyond the vertex: the vertex sees the sky
    // through the gap up to an elevation β with tan β = (gap / inset) cos φ at azimuth φ
    // from +x, and nothing else (the other faces are 0.1 and more away). Over a uniform
    // sky of radiance 1 the cosine-weighted fraction of the hemisphere so seen is
    // (1/2π) ∫ k² cos²φ / (1 + k² cos²φ) dφ over |φ| < π/2 = (1 − 1/√(1 + k²)) / 2,
    // k = gap / inset. Rays started a whole offset up (halved to clear the box: 3.5·10⁻⁵)
    // would see k shrink to 0.65 and the fraction halve.
    let d = tempfile::tempdir().unwrap();
    let (gap, inset) = (1e-4f32, 1e-4f32);
    let got = f64::from(reference_at_the_origin(&box_scene(
        d.path(),
        (gap, inset),
        12,
    )));
    let k = f64::from(gap / inset);
    let exact = 0.5 * 0.5 * (1.0 - 1.0 / (1.0 + k * k).sqrt());
    // The 2^12 directions sample the slit (a quarter of the upper hemisphere) within a few
    // percent; the lifted origin's value would be 0.55 times the exact one.
    assert!(
        (got - exact).abs() < 0.12 * exact,
        "under the rim: {got}, exact {exact} (0.5 unshadowed)"
    );
}

/// A ball resting on a ground under a sun and a graded sky, N = 2^14.
fn sky_scene(cache: &Path) -> Scene {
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

[environment]
sky = {{ sun_elevation = 40.0, sun_azimuth = 30.0, sun_radius = 6.0, sun_radiance = 60.0, sun_color = [1.0, 0.9, 0.8], zenith = [0.1, 0.2, 0.4], horizon = [0.4, 0.4, 0.4], ground = [0.1, 0.1, 0.1], width = 256 }}

[[object]]
name = "ball"
primitive = "sphere"
size = 0.6
resolution = 2
material = {{ model = "lambert", albedo = [0.8, 0.8, 0.8] }}

[[object]]
name = "ground"
primitive = "ground"
size = 3.0
resolution = 13
material = {{ model = "lambert", albedo = [0.5, 0.5, 0.5] }}
"#,
        cache.display()
    );
    let folders = Folders::allowing([cache]).unwrap();
    Scene::parse(&text, Path::new("sky-test.toml"), Path::new("."), &folders).unwrap()
}

/// Monte Carlo estimate of a Lambert vertex's colour (red channel), independent of the
/// direction tree and the light tree: `samples` directions drawn over the map's texels in
/// proportion to their power, uniformly in solid angle inside a texel, each traced
/// against `occ`. Returns the mean and its standard error.
fn monte_carlo(
    map: &viscut_core::light::EnvMap,
    occ: &dyn viscut_trace::Occluder,
    (x, n, albedo): (Vec3, Vec3, f32),
    samples: usize,
    rnd: &mut impl FnMut() -> f32,
) -> (f64, f64) {
    let (w, h) = (map.width(), map.height());
    let weight = |r: usize, c: usize| f64::from(map.texel(r, c)[0]) * map.texel_solid_angle(r);
    let mut cdf = Vec::with_capacity(w * h);
    let mut total = 0.0;
    for r in 0..h {
        for c in 0..w {
            total += weight(r, c);
            cdf.push(total);
        }
    }
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    for _ in 0..samples {
        let u = f64::from(rnd()) * total;
        let i = cdf.partition_point(|&v| v <= u).min(w * h - 1);
        let (r, c) = (i / w, i % w);
        // Uniform in solid angle inside the texel: φ uniform, cos θ uniform.
        let (t0, t1) = (
            std::f64::consts::PI * r as f64 / h as f64,
            std::f64::consts::PI * (r + 1) as f64 / h as f64,
        );
        let ct = t0.cos() + (t1.cos() - t0.cos()) * f64::from(rnd());
        let phi = std::f64::consts::TAU * (c as f64 + f64::from(rnd())) / w as f64;
        let st = (1.0 - ct * ct).max(0.0).sqrt();
        let d = Vec3::new((phi.sin() * st) as f32, ct as f32, (-phi.cos() * st) as f32);
        let cos = n.dot(d);
        let mut value = 0.0;
        if cos > 0.0 {
            let mut hit = [false];
            occ.occluded_from(x + n * 1e-4, &[d], 1e-4, &mut hit);
            if !hit[0] {
                // L · cos · ρ/π over the pdf P_t / Ω_t, with P_t = weight / total.
                let pdf = weight(r, c) / total / map.texel_solid_angle(r);
                value = f64::from(map.texel(r, c)[0]) * f64::from(cos) * f64::from(albedo)
                    / std::f64::consts::PI
                    / pdf;
            }
        }
        sum += value;
        sum2 += value * value;
    }
    let m = sum / samples as f64;
    let var = (sum2 / samples as f64 - m * m).max(0.0);
    (m, (var / samples as f64).sqrt())
}

/// Issue 13, item 4: the reference agrees with an independent integration — Monte Carlo
/// over the map's texels — on vertices of a ball and of the ground around it, within the
/// Monte Carlo noise and the direction set's discretisation (1% at N = 2^14).
#[test]
fn the_reference_agrees_with_monte_carlo_over_the_map() {
    let d = tempfile::tempdir().unwrap();
    let s = sky_scene(d.path());
    let (e, _) = build_engine(&s, &BuildOptions::default()).unwrap();
    let opts = ReferenceOptions {
        backend: viscut_trace::Backend::best(),
        ray_offset: 1e-4,
        progress: false,
    };
    let (r, _) = reference_colors(&e, Vec3::new(2.0, 1.0, 2.0), &opts).unwrap();
    let map = s.file.environment.sky.render().unwrap();
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for o in e.objects() {
        let base = positions.len() as u32;
        positions.extend(o.world_positions());
        triangles.extend(o.mesh.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    let occ = viscut_trace::build(viscut_trace::Backend::best(), &positions, &triangles).unwrap();
    let mut rnd = viscut_testkit::synth::uniform(7);
    let mut checked = 0;
    for (i, o) in e.objects().iter().enumerate() {
        let ground = i == 1;
        let world = o.world_positions();
        for v in (0..world.len()).step_by(if ground { 7 } else { 17 }) {
            let x = world[v];
            // Ground vertices near the ball (its shadow and the contact), ball vertices
            // off the contact.
            if (ground && x.length() > 1.0) || (!ground && x.y < 0.05) {
                continue;
            }
            let n = if ground { Vec3::Y } else { o.mesh.normals[v] };
            let albedo = if ground { 0.5 } else { 0.8 };
            let (mc, se) = monte_carlo(&map, occ.as_ref(), (x, n, albedo), 40_000, &mut rnd);
            let ours = f64::from(r[i][v].x);
            assert!(
                (ours - mc).abs() <= 4.0 * se + 0.01 * mc,
                "{} vertex {v} at {x}: reference {ours}, Monte Carlo {mc} ± {se}",
                if ground { "ground" } else { "ball" }
            );
            checked += 1;
        }
    }
    assert!(checked >= 12, "{checked} vertices checked");
}
