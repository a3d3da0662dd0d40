//! Plots of a bench report (SVG, plotters): data size and times per scene and method,
//! and error against data size as the SVC thresholds vary.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use viscut_core::svc::SvcFunction;
use viscut_render::engine::MergeMethod;

use crate::{BenchError, BenchReport, METHODS, MethodResult, method_name};

const COLORS: [RGBColor; 3] = [
    RGBColor(120, 120, 120),
    RGBColor(60, 110, 200),
    RGBColor(220, 90, 40),
];

fn err(p: &Path) -> impl Fn(String) -> BenchError + '_ {
    move |m| BenchError::Plot(p.to_path_buf(), m)
}

/// A grouped bar chart: one group per scene, one bar per method.
fn bars(
    path: &Path,
    title: &str,
    unit: &str,
    r: &BenchReport,
    value: impl Fn(&MethodResult) -> f64,
) -> Result<(), BenchError> {
    let e = err(path);
    let root = SVGBackend::new(path, (720, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let groups = r.scenes.len().max(1);
    let max = r
        .scenes
        .iter()
        .flat_map(|s| s.methods.values().map(&value))
        .fold(0.0f64, f64::max)
        * 1.15;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..groups as f64, 0.0..max.max(1e-9))
        .map_err(|x| e(x.to_string()))?;
    let names: Vec<&str> = r.scenes.iter().map(|s| s.scene.name()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(groups * 2 + 1)
        .x_label_formatter(&|x| {
            let g = x.floor() as usize;
            if (x - g as f64 - 0.5).abs() < 0.26 {
                names.get(g).map(|s| s.to_string()).unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc(unit)
        .draw()
        .map_err(|x| e(x.to_string()))?;
    // No scene, no bars (and no legend).
    let methods: &[MergeMethod] = if r.scenes.is_empty() { &[] } else { &METHODS };
    for (k, &m) in methods.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        chart
            .draw_series(r.scenes.iter().enumerate().map(|(g, s)| {
                let v = value(s.methods.get(m));
                let x0 = g as f64 + 0.15 + 0.23 * k as f64;
                Rectangle::new([(x0, 0.0), (x0 + 0.2, v)], c.filled())
            }))
            .map_err(|x| e(x.to_string()))?
            .label(method_name(m))
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()
        .map_err(|x| e(x.to_string()))?;
    root.present().map_err(|x| e(x.to_string()))?;
    Ok(())
}

/// The sweep's error against data size: one line per kind of SVC.
fn error_vs_size(r: &BenchReport, p: &Path) -> Result<(), BenchError> {
    let e = err(p);
    let root = SVGBackend::new(p, (720, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let xmax = r
        .sweep
        .iter()
        .map(|s| s.data_bytes as f64 / 1e6)
        .fold(0.0, f64::max)
        * 1.1;
    let ymax = r
        .sweep
        .iter()
        .map(|s| 100.0 * s.error.rel_rms)
        .fold(0.0, f64::max)
        * 1.15;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Bunny: error against data size as SVC thresholds vary",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..xmax.max(1.0), 0.0..ymax.max(0.1))
        .map_err(|x| e(x.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("data, height-coded (MB)")
        .y_desc("relative RMS error (%)")
        .draw()
        .map_err(|x| e(x.to_string()))?;
    for (k, f) in [SvcFunction::Visibility, SvcFunction::VisibilityCosine]
        .into_iter()
        .enumerate()
    {
        let pts: Vec<(f64, f64)> = r
            .sweep
            .iter()
            .filter(|s| s.function == f)
            .map(|s| (s.data_bytes as f64 / 1e6, 100.0 * s.error.rel_rms))
            .collect();
        let c = COLORS[(k + 1) % COLORS.len()];
        let label = if k == 0 {
            "visibility SVCs (ours)"
        } else {
            "V·cos SVCs (paper)"
        };
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
            .map_err(|x| e(x.to_string()))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, 4, c.filled())))
            .map_err(|x| e(x.to_string()))?;
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()
        .map_err(|x| e(x.to_string()))?;
    root.present().map_err(|x| e(x.to_string()))?;
    drop(chart);
    drop(root);
    Ok(())
}

/// Writes data.svg, brdf-edit.svg, move.svg and (with a sweep) error-vs-size.svg into
/// `dir`; returns their paths.
pub fn write_plots(r: &BenchReport, dir: &Path) -> Result<Vec<PathBuf>, BenchError> {
    std::fs::create_dir_all(dir).map_err(|x| BenchError::Io(dir.to_path_buf(), x))?;
    let mut out = Vec::new();
    let p = dir.join("data.svg");
    bars(&p, "Data (SVC + VCF)", "MB", r, |m| {
        m.data_bytes as f64 / 1e6
    })?;
    out.push(p);
    let p = dir.join("brdf-edit.svg");
    bars(
        &p,
        "BRDF edit: re-shade from the cache",
        "seconds",
        r,
        |m| m.brdf_edit,
    )?;
    out.push(p);
    let p = dir.join("move.svg");
    bars(
        &p,
        "Object move: merge and shade what changed",
        "seconds",
        r,
        |m| m.object_move,
    )?;
    out.push(p);
    let p = dir.join("merge.svg");
    bars(&p, "Merge time of a move", "seconds", r, |m| m.merge)?;
    out.push(p);
    if !r.sweep.is_empty() {
        let p = dir.join("error-vs-size.svg");
        error_vs_size(r, &p)?;
        out.push(p.clone());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plots_are_what_the_bench_always_drew() {
        let dir = std::env::temp_dir().join(format!("viscut-bench-plots-{}", std::process::id()));
        let paths = write_plots(&crate::fixture::full_report(), &dir).unwrap();
        let want = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/testdata/plots-full");
        let names: Vec<_> = paths
            .iter()
            .map(|p| p.file_name().unwrap().to_owned())
            .collect();
        assert_eq!(
            names,
            [
                "data.svg",
                "brdf-edit.svg",
                "move.svg",
                "merge.svg",
                "error-vs-size.svg"
            ]
        );
        for p in &paths {
            let got = std::fs::read(p).unwrap();
            let expected = std::fs::read(want.join(p.file_name().unwrap())).unwrap();
            assert!(
                got == expected,
                "{} differs from the recorded plot",
                p.display()
            );
        }
        // Without a sweep, no error-against-size plot.
        let paths = write_plots(&crate::fixture::quick_report(), &dir).unwrap();
        assert_eq!(paths.len(), 4);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
