//! `viscut bench`: the paper's Table 1, Figs. 8 and 9, and plots, measured here.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use viscut_bench::{
    BenchOptions, SceneSelection, markdown, run as run_bench, write_figures, write_json,
    write_plots,
};
use viscut_core::atomic::write_atomic;
use viscut_trace::Backend;

use viscut_scene::folders::Folders;

use super::common::AllowArgs;

/// Arguments of `viscut bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// teapot, bunny, all or none.
    #[arg(long, default_value = "all")]
    pub scene: String,
    /// A further scene file whose ground near contact is reported against the
    /// reference (no timing); repeatable.
    #[arg(long)]
    pub contact_scene: Vec<PathBuf>,
    /// Runs per method (medians are reported; at least 5 for the record).
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    /// The small version (N = 2^10, fields of 4 × 6 × 4 × 4): a test of the bench itself.
    #[arg(long, visible_alias = "small")]
    pub quick: bool,
    /// Output folder: data cache, figures, plots, report.
    #[arg(short, long, default_value = "bench-out")]
    pub out: PathBuf,
    /// Folder of the scene files (default: the repository's scenes/, which may read
    /// from ../shared/data).
    #[arg(long)]
    pub scenes_dir: Option<PathBuf>,
    #[command(flatten)]
    pub allow: AllowArgs,
    /// Write the JSON report here (default <out>/report.json).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Render Figs. 8 and 9 with their references.
    #[arg(long)]
    pub figures: bool,
    /// Sweep SVC thresholds on the bunny (error against data size).
    #[arg(long)]
    pub sweep: bool,
    /// Instead of Table 1: how a move's cost grows with the scene (grounds of 65², 129²
    /// and 257² vertices; 2 to 32 objects), a table and a plot.
    #[arg(long)]
    pub scaling: bool,
    /// Ray tracing back end (default: the fastest compiled in).
    #[arg(long)]
    pub backend: Option<Backend>,
    /// No progress output.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Largest colour difference between methods, over the reference's RMS, that is
/// still rounding (f32 sums in different orders).
const METHOD_TOLERANCE: f64 = 1e-4;

/// The scaling study: its JSON, table and plot under the output folder.
fn scaling(opts: &BenchOptions) -> Result<()> {
    let r = viscut_bench::scaling::scaling(opts)?;
    let (json, md_path, plot) = viscut_bench::scaling::scaling_paths(&opts.out);
    let text = serde_json::to_string_pretty(&r)?;
    write_atomic(&json, text.as_bytes()).with_context(|| format!("writing {}", json.display()))?;
    let md = viscut_bench::scaling::scaling_markdown(&r);
    write_atomic(&md_path, md.as_bytes())
        .with_context(|| format!("writing {}", md_path.display()))?;
    viscut_bench::scaling::scaling_plot(&r, &plot)?;
    println!("{md}");
    println!(
        "{}\n{}\n{}",
        json.display(),
        md_path.display(),
        plot.display()
    );
    Ok(())
}

/// Runs `viscut bench`.
pub fn run(a: Args) -> Result<()> {
    let scenes = a
        .scene
        .parse::<SceneSelection>()
        .map_err(anyhow::Error::msg)?
        .scenes();
    if a.runs == 0 {
        bail!("--runs must be at least 1");
    }
    let mut allow = a.allow.dirs.clone();
    let scenes_dir = a.scenes_dir.clone().unwrap_or_else(|| {
        let here = PathBuf::from("scenes");
        let scenes = if here.join("teapot.toml").exists() {
            here
        } else {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
        };
        // The repository's own scenes read the shared data beside the repository.
        let data = scenes.join("../../shared/data");
        if data.is_dir() {
            allow.push(data);
        }
        scenes
    });
    let folders = Folders::allowing_with_env(&allow)?;
    let opts = BenchOptions {
        folders,
        scenes,
        runs: a.runs,
        quick: a.quick,
        out: a.out.clone(),
        scenes_dir,
        backend: a.backend.unwrap_or_else(Backend::best),
        figures: a.figures,
        sweep: a.sweep,
        progress: !a.quiet,
        contact_scenes: a.contact_scene.clone(),
    };
    if a.scaling {
        return scaling(&opts);
    }
    let report = run_bench(&opts)?;
    let json = a.json.clone().unwrap_or_else(|| a.out.join("report.json"));
    write_json(&json, &report)?;
    let plots = if report.scenes.is_empty() {
        Vec::new()
    } else {
        write_plots(&report, &a.out.join("plots"))?
    };
    let md = markdown(&report);
    let md_path = a.out.join("report.md");
    write_atomic(&md_path, md.as_bytes())
        .with_context(|| format!("writing {}", md_path.display()))?;
    println!("{md}");
    if a.figures {
        for f in write_figures(&opts)? {
            println!(
                "{}: {} (error against the reference: {:.3}%)",
                f.caption,
                f.ours.display(),
                100.0 * f.error.rel_rms
            );
        }
    }
    for p in plots {
        println!("plot: {}", p.display());
    }
    println!("report: {}", json.display());
    // The methods compute the same sums in different orders: anything beyond rounding
    // is a bug in one of them, and the bench says so with a failing exit.
    for sc in &report.scenes {
        if sc.max_method_difference > METHOD_TOLERANCE || sc.max_image_difference > 1 {
            bail!(
                "{}: the methods disagree (colours {:.2e} × reference RMS, images {} levels)",
                sc.scene.name(),
                sc.max_method_difference,
                sc.max_image_difference
            );
        }
    }
    Ok(())
}
