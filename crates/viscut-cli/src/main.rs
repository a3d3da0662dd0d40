//! `viscut`: the command-line program. It parses options into plain data and calls the
//! libraries; every subcommand lives in `cmd/`.

// The doc comments of the argument structs are the `--help` texts, written for the
// terminal ("the baseline [2]", "default <out>/report.json"), not rustdoc Markdown.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

mod cmd;

use clap::{Parser, Subcommand};

/// Interactive lighting and material design with visibility cuts.
#[derive(Parser, Debug)]
#[command(name = "viscut", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Precompute SVCs and VCF cuts of one mesh (.obj, .ply, .gltf, .glb) into a data
    /// file; `render` and `view` precompute a scene's objects themselves.
    Precompute(cmd::precompute::Args),
    /// Show a data file's parameters, cut sizes and bytes in both encodings.
    Inspect(cmd::inspect::Args),
    /// Re-encode a data file losslessly (height ↔ index coding, wider values).
    Convert(cmd::convert::Args),
    /// Render a scene (precomputing what is missing or stale).
    Render(cmd::render::Args),
    /// Write a glTF scene (.gltf, .glb) as an editable scene file (TOML) that reads its
    /// geometry from the glTF file.
    Import(cmd::import::Args),
    /// Render a scene by brute force: every direction traced from every vertex.
    Reference(cmd::reference::Args),
    /// Error figures of a result against a reference, and a heat map.
    Compare(cmd::compare::Args),
    /// The embedded default scene: precompute, render, edit, compare, with timings.
    Demo(cmd::demo::Args),
    /// Reproduce the paper's Table 1 and figures: baseline and method side by side.
    Bench(cmd::bench::Args),
    /// The interactive viewer (the demo scene when no file is given).
    #[cfg(feature = "viewer")]
    View(cmd::view::Args),
    /// Fail when an image is blank (for CI's screenshot check).
    CheckImage(cmd::check_image::Args),
}

/// Lets a closed standard output end the program quietly, as it ends `cat` or `ls`:
/// Rust ignores SIGPIPE, so `println!` into a pipe whose reader is gone (`viscut … |
/// head -1`) would panic instead.
fn default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists; restoring a
    // signal's default disposition has no other effect on the process.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() {
    default_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Precompute(a) => cmd::precompute::run(a),
        Command::Inspect(a) => cmd::inspect::run(a),
        Command::Convert(a) => cmd::convert::run(a),
        Command::Render(a) => cmd::render::run(a),
        Command::Import(a) => cmd::import::run(a),
        Command::Reference(a) => cmd::reference::run(a),
        Command::Compare(a) => cmd::compare::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Bench(a) => cmd::bench::run(a),
        #[cfg(feature = "viewer")]
        Command::View(a) => cmd::view::run(a),
        Command::CheckImage(a) => cmd::check_image::run(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        for cause in e.chain().skip(1) {
            eprintln!("  caused by: {cause}");
        }
        std::process::exit(1);
    }
}
