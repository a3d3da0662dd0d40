//! What a ground point near contact reads from an object's ground field: the cell its
//! lookup lands in, the corners' weights and sides of the object's footprint, and, leaf
//! by leaf over the light, the blend of the corners' cuts against the visibility traced
//! at the point itself (docs/BENCHMARKS.md §28).
//!
//! `cargo run --release --features embree -p viscut-scene --example field_probe -- SCENE X Z`
//! (X, Z: a world point on the ground; object 0 must have a ground field).
use glam::Vec3;
use viscut_core::cut::LeafLookup;
use viscut_core::field::{GroundLookup, refine};
use viscut_render::engine::{Engine, ObjectKind};
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_scene::scene::Scene;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let [path, x, z] = a.as_slice() else {
        eprintln!("usage: field_probe SCENE X Z");
        std::process::exit(2);
    };
    let (x, z): (f32, f32) = (x.parse().expect("X"), z.parse().expect("Z"));
    let folders =
        viscut_scene::folders::Folders::allowing_with_env(viscut_testkit::data_dir::shared_data())
            .expect("the data folder");
    let scene = Scene::load(std::path::Path::new(path), &folders).expect("a scene");
    let (e, _) = build_engine(&scene, &BuildOptions::default()).expect("an engine");
    let o = &e.objects()[0];
    let ObjectKind::Mesh {
        data,
        ground: Some(gf),
        ..
    } = &o.kind
    else {
        panic!("object 0 has no ground field");
    };
    let rel = o.pose().local(Vec3::new(x, 0.0, z));
    let l = gf.lookup(rel).expect("in range");
    let inside = |p: Vec3| gf.footprint().is_some_and(|f| f.contains(p.x, p.z));
    println!(
        "footprint: {}, point inside {}",
        if gf.footprint().is_some() {
            "yes"
        } else {
            "none"
        },
        inside(rel)
    );
    let cuts = data.ground_streams().expect("ground cuts");
    let mut corners = Vec::new();
    let mut corner_cuts = Vec::new();
    for i in 0..4 {
        let p = gf.point(l.points[i] as usize);
        corner_cuts.push(
            cuts.cut(l.points[i] as usize)
                .to_cut(e.tree().height())
                .expect("a cut"),
        );
        let mut c = LeafLookup::default();
        c.set(e.tree().height(), &cuts.cut(l.points[i] as usize));
        println!(
            "corner {i}: point {} at {p:.4} weight {:.3} inside {}",
            l.points[i],
            l.weights[i],
            inside(p)
        );
        corners.push((p, c));
    }
    let (p0, p1, p2) = (corners[0].0, corners[1].0, corners[2].0);
    println!("cell edges {:.5} {:.5}", p0.distance(p2), p0.distance(p1));
    // What the refinement's rules read at this cell (viscut_precompute::contact).
    let prefix = refine::upper_weights(e.tree().leaf_dirs().iter().copied());
    let cell: Vec<&viscut_core::cut::Cut> = (0..4).map(|i| &corner_cuts[i]).collect();
    let centre = corners.iter().map(|c| c.0).sum::<Vec3>() / 4.0;
    let near =
        viscut_mesh::distance::PlaneNeighbourhood::new(&o.mesh, gf.height(), 0.2 * gf.radius());
    let sky: Vec<String> = cell
        .iter()
        .map(|c| format!("{:.4}", refine::open_sky(c, &prefix)))
        .collect();
    println!(
        "refinement: r {:.4}, zone {:.4}, centre's distance to the surface {:?}, spread {:.2e} (threshold {}), open sky {}",
        gf.radius(),
        gf.params().contact * gf.radius(),
        near.distance(centre),
        refine::spread(&cell, &prefix),
        gf.params().contact_spread,
        sky.join(" ")
    );
    compare_leaves(&e, rel, &l, &corners);
}

/// The light-weighted visibility of the blend against the traced one, and the leaves
/// where they differ most.
fn compare_leaves(e: &Engine, x: Vec3, l: &GroundLookup, corners: &[(Vec3, LeafLookup)]) {
    let o = &e.objects()[0];
    let dirs = e.tree().leaf_dirs();
    let light = e.light().leaves();
    let lum = |k: usize| (light[k][0] + light[k][1] + light[k][2]) / 3.0 * dirs[k].y.max(0.0);
    let tracer = viscut_trace::build(
        viscut_trace::Backend::best(),
        &o.mesh.positions,
        &o.mesh.triangles,
    )
    .expect("a tracer");
    let up: Vec<usize> = (0..dirs.len()).filter(|&k| dirs[k].y > 0.0).collect();
    let up_dirs: Vec<Vec3> = up.iter().map(|&k| dirs[k]).collect();
    let visible_at = |at: Vec3, lift: f32| {
        let mut hit = vec![false; up.len()];
        tracer.occluded_from(at + Vec3::Y * lift, &up_dirs, lift.min(1e-5), &mut hit);
        hit.into_iter().map(|h| !h).collect::<Vec<bool>>()
    };
    let visible = |at: Vec3| visible_at(at, 1e-5);
    let at_x = visible(x);
    // How much the point's own visibility depends on how far its rays start off the
    // plane: beside a surface a hair above it, the lift decides what is seen.
    let weighed = |v: &[bool]| -> f32 {
        up.iter()
            .zip(v)
            .filter(|(_, s)| **s)
            .map(|(&k, _)| lum(k))
            .sum()
    };
    let lifts = [1e-6f32, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3];
    let by_lift: Vec<String> = lifts
        .iter()
        .map(|&h| format!("{h:.0e}: {:.4}", weighed(&visible_at(x, h))))
        .collect();
    println!("traced at lifts {}", by_lift.join(", "));
    let at_c: Vec<Vec<bool>> = corners.iter().map(|(p, _)| visible(*p)).collect();
    let total: f32 = up.iter().map(|&k| lum(k)).sum();
    let (mut blend, mut truth) = (0.0f32, 0.0f32);
    let mut rows = Vec::new();
    for (j, &k) in up.iter().enumerate() {
        let vals: Vec<f32> = corners.iter().map(|(_, c)| c.value(k as u32)).collect();
        let b: f32 = (0..4).map(|i| l.weights[i] * vals[i]).sum();
        let t = f32::from(u8::from(at_x[j]));
        blend += lum(k) * b;
        truth += lum(k) * t;
        if (b - t).abs() > 0.01 {
            rows.push((lum(k) * (b - t) / total, k, vals, t, j));
        }
    }
    println!("light-weighted visibility: blend {blend:.4} traced {truth:.4} (of {total:.4})");
    rows.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
    for (share, k, vals, t, j) in rows.iter().take(12) {
        let traced: Vec<u8> = at_c.iter().map(|c| u8::from(c[*j])).collect();
        println!(
            "  leaf {k} dir {:.3}: share {share:+.4}; corners {vals:.2?} (traced {traced:?}); at the point {t}",
            dirs[*k]
        );
    }
}
