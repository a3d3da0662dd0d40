//! The report as Markdown: a table laid out like the paper's Table 1 with the paper's
//! figures beside ours (`../shared/design/METHOD.md`, "The paper's results"), then the
//! breakdown per method, the ratios, the error near contact and the threshold sweep.

use crate::{BenchReport, MethodResult, SceneResult};

/// Bytes as MB.
fn mb(b: u64) -> f64 {
    b as f64 / 1e6
}

/// The report as Markdown: a table laid out like the paper's Table 1 with the paper's
/// figures beside ours, then the breakdown and the ratios (where Table 1's scenes ran),
/// and the further scenes' error near contact.
pub fn markdown(r: &BenchReport) -> String {
    let mut s = header(r);
    if !r.scenes.is_empty() {
        s += &table_1(r);
        s += &breakdown(r);
        s += &ratios(r);
        s += &contact(r);
        s += &preview(r);
    }
    s += &contact_scenes(r);
    if !r.sweep.is_empty() {
        s += &sweep(r);
    }
    s
}

/// The machine, the back end and the runs.
fn header(r: &BenchReport) -> String {
    format!(
        "Machine: {}; ray tracing back end: {}; {} runs per method, medians{}.\n\n",
        r.machine,
        r.backend,
        r.runs,
        if r.quick {
            " (quick version: N = 2^10, small fields)"
        } else {
            ""
        }
    )
}

/// Table 1: the paper's row and ours for every scene.
fn table_1(r: &BenchReport) -> String {
    let mut s = String::new();
    s += "| scene | vertices | objects | data [2]+[6] | time [2]+[6] | data, paper's method | time, paper's method | data, ours | time, ours |\n";
    s += "|---|---|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        s += &paper_row(sc);
        s += &our_row(sc);
    }
    s
}

/// The paper's figures for a scene.
fn paper_row(sc: &SceneResult) -> String {
    let p = sc.paper;
    format!(
        "| {} (paper) | {} | {} | {:.0} MB | {:.2} / {:.2} s | {:.0} MB | {:.2} / {:.2} s | — | — |\n",
        sc.scene.name(),
        p.vertices,
        p.objects,
        p.base_mb,
        p.base_edit,
        p.base_move,
        p.paper_mb,
        p.paper_edit,
        p.paper_move
    )
}

/// The figures measured here for a scene.
fn our_row(sc: &SceneResult) -> String {
    let (b, pm, o) = (&sc.methods.baseline, &sc.methods.paper, &sc.methods.ours);
    format!(
        "| {} (here) | {} | {} | {:.1} MB | {:.3} / {:.3} s | {:.1} MB | {:.3} / {:.3} s | {:.1} MB | {:.3} / {:.3} s |\n",
        sc.scene.name(),
        sc.vertices,
        sc.objects,
        mb(b.data_bytes),
        b.brdf_edit,
        b.object_move,
        mb(pm.data_bytes),
        pm.brdf_edit,
        pm.object_move,
        mb(o.data_bytes),
        o.brdf_edit,
        o.object_move
    )
}

/// Every figure of every method.
fn breakdown(r: &BenchReport) -> String {
    let mut s = String::new();
    s += "\nTime = BRDF edit / object move, as in the paper. \"Paper's method\" here is height-coded data and the counter merge as METHOD.md writes it; \"ours\" the same data with our counter merge (runs). *Merge proper* is the merge traversal alone (the three algorithms); the *merge stage* adds what every method does alike before it: the field lookups and the ground's exact cuts (see docs/DESIGN.md, \"The ground\").\n\n";
    s += "| scene | method | encoding | SVC MB | VCF MB | BRDF edit s | view s | lighting s | move s | turn s | merge stage s | merge proper s | vertices merged / move | full merge s | mean cut | rel. RMS error | max error |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        for m in sc.methods.values() {
            s += &method_row(sc, m);
        }
    }
    s
}

/// A method's row of the breakdown.
fn method_row(sc: &SceneResult, m: &MethodResult) -> String {
    format!(
        "| {} | {} | {} | {:.2} | {:.2} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.0} | {:.3} | {:.0} | {:.3}% | {:.3} |\n",
        sc.scene.name(),
        crate::method_name(m.method),
        m.encoding,
        mb(m.svc_bytes),
        mb(m.vcf_bytes),
        m.brdf_edit,
        m.view_change,
        m.light_change,
        m.object_move,
        m.object_turn,
        m.merge,
        m.traversal,
        m.merged_vertices,
        m.full_merge,
        m.mean_cut,
        100.0 * m.error.rel_rms,
        m.error.max_rel
    )
}

/// Ours over the baseline, and how far the methods are apart.
fn ratios(r: &BenchReport) -> String {
    let mut s = String::new();
    s += "\n| scene | data ours / [2]+[6] (paper: teapot 0.36, bunny 0.47; target ≤ 0.30) | move ours / [2]+[6] (paper: 0.88, 0.99) | merge proper ours / [2]+[6] (target ≤ 0.67) | merge proper paper's / [2]+[6] | merge stage ours / [2]+[6] | largest colour difference between methods | largest image difference (8-bit levels) |\n";
    s += "|---|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        let q = sc.ratios();
        s += &format!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2e} × reference RMS | {} |\n",
            sc.scene.name(),
            q.data,
            q.object_move,
            q.traversal,
            q.paper_traversal,
            q.merge,
            sc.max_method_difference,
            sc.max_image_difference
        );
    }
    s
}

/// The error near contact against the error of all vertices.
fn contact(r: &BenchReport) -> String {
    let mut s = String::new();
    s += "\nError near contact (ours, starting state): vertices closer than δ to another object's surface, their mean absolute error over all vertices' (the claim: ≤ 2).\n\n| scene | δ | vertices | mean abs. error near contact | mean abs. error, all | ratio | rel. RMS near contact |\n|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        for c in &sc.contact {
            s += &format!(
                "| {} | {:.3} | {} | {:.4} | {:.4} | {:.2} | {:.3}% |\n",
                sc.scene.name(),
                c.delta,
                c.vertices,
                c.mean_abs,
                c.mean_abs_all,
                c.ratio,
                100.0 * c.rel_rms
            );
        }
    }
    s += "\nNear contact object by object (ours, starting state, δ = 2% of the smallest object's extent): relative RMS error of each object's vertices within δ of another object.\n\n| scene | object | δ | vertices | rel. RMS near contact |\n|---|---|---|---|---|\n";
    for sc in &r.scenes {
        for c in sc.contact_objects.iter().filter(|c| c.vertices > 0) {
            s += &format!(
                "| {} | {} | {:.3} | {} | {:.3}% |\n",
                sc.scene.name(),
                c.object,
                c.delta,
                c.vertices,
                100.0 * c.rel_rms
            );
        }
    }
    s
}

/// The error near contact of the further scenes, object by object.
fn contact_scenes(r: &BenchReport) -> String {
    if r.contact_scenes.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "\nNear contact on further scenes (ours at the scene's own settings, δ = 2% of the smallest object's extent): relative RMS error of each object's vertices within δ of another object.\n\n| scene | object | δ | vertices | rel. RMS near contact | data | precomputation |\n|---|---|---|---|---|---|---|\n",
    );
    for sc in &r.contact_scenes {
        let name = sc.path.file_stem().map_or_else(
            || sc.path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let made = sc
            .precompute_seconds
            .map_or_else(|| "cached".to_string(), |t| format!("{t:.1} s"));
        for c in sc.objects.iter().filter(|c| c.vertices > 0) {
            s += &format!(
                "| {name} | {} | {:.3} | {} | {:.3}% | {:.2} MB | {made} |\n",
                c.object,
                c.delta,
                c.vertices,
                100.0 * c.rel_rms,
                mb(sc.data_bytes)
            );
        }
    }
    s
}

/// A drag's preview on ours, where measured: its move time and error, the release.
fn preview(r: &BenchReport) -> String {
    let rows: Vec<String> = r
        .scenes
        .iter()
        .filter_map(|sc| {
            let p = sc.preview.as_ref()?;
            let ours = &sc.methods.ours;
            Some(format!(
                "| {} | {:.4} s | {:.0} | {:.3}% | {:.4} s ({} merged) | {:.3}% | {:.4} s |\n",
                sc.scene.name(),
                p.move_seconds,
                p.merged_vertices,
                100.0 * p.error.rel_rms,
                p.release_seconds,
                p.release_merged,
                100.0 * p.exact_error.rel_rms,
                ours.object_move
            ))
        })
        .collect();
    if rows.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "\nA drag's preview (ours; each field lookup's nearest sample point alone), the bench's 10 moves again: its move time and error against the reference at the last position, the release to the exact result, and the exact result's error there.\n\n| scene | preview move | merged / move | preview rel. RMS | release to exact | exact rel. RMS | exact move |\n|---|---|---|---|---|---|---|\n",
    );
    for row in rows {
        s += &row;
    }
    s
}

/// The threshold sweep: data and error as the SVC thresholds vary.
fn sweep(r: &BenchReport) -> String {
    let mut s = String::new();
    s += "\n| SVC | error threshold | solid-angle threshold (sr) | data (height-coded) MB | data [2]+[6] MB | rel. RMS error |\n|---|---|---|---|---|---|\n";
    for p in &r.sweep {
        s += &format!(
            "| {} | {} | {} | {:.1} | {:.1} | {:.3}% |\n",
            p.function.name(),
            p.svc_error,
            p.svc_solid_angle,
            mb(p.data_bytes),
            mb(p.baseline_bytes),
            100.0 * p.error.rel_rms
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture::{full_report, quick_report};

    #[test]
    fn the_markdown_is_what_the_bench_always_wrote() {
        // UPDATE_SNAPSHOTS=1 writes them again (after a change the report should show).
        if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
            let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/testdata");
            std::fs::write(format!("{dir}/full.md"), markdown(&full_report())).unwrap();
            std::fs::write(format!("{dir}/quick.md"), markdown(&quick_report())).unwrap();
            return;
        }
        assert_eq!(markdown(&full_report()), include_str!("testdata/full.md"));
        assert_eq!(markdown(&quick_report()), include_str!("testdata/quick.md"));
    }

    #[test]
    fn the_tables_hold_every_scene_and_method() {
        let r = quick_report();
        let md = markdown(&r);
        assert!(
            md.contains("(quick version: N = 2^10, small fields)"),
            "{md}"
        );
        for name in ["teapot", "bunny"] {
            assert!(md.contains(&format!("| {name} (paper) |")), "{md}");
            assert!(md.contains(&format!("| {name} (here) |")), "{md}");
            for m in [crate::BASELINE, crate::PAPER, crate::OURS] {
                assert!(md.contains(&format!("| {name} | {m} |")), "{md}");
            }
        }
        // No sweep, no sweep table.
        assert!(!md.contains("| SVC |"), "{md}");
        assert!(markdown(&full_report()).contains("| visibility-cosine | 0.04 |"));
    }

    #[test]
    fn the_ratio_row_is_ours_over_the_baseline() {
        let r = full_report();
        let q = r.scenes[0].ratios();
        let row = ratios(&r).lines().nth(3).unwrap().to_string();
        assert_eq!(
            row,
            format!(
                "| teapot | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | 3.25e-6 × reference RMS | 1 |",
                q.data, q.object_move, q.traversal, q.paper_traversal, q.merge
            )
        );
    }
}
