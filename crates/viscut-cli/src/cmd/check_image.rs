//! `viscut check-image`: fails when an image is blank (one flat colour), for CI's
//! screenshot check.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

/// Arguments of `viscut check-image`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The image (PNG).
    pub image: PathBuf,
}

/// Runs `viscut check-image`.
pub fn run(a: Args) -> Result<()> {
    let img = image::open(&a.image)
        .with_context(|| format!("reading {}", a.image.display()))?
        .to_rgb8();
    let n = (img.width() * img.height()) as f64;
    if n == 0.0 {
        bail!("{} is empty", a.image.display());
    }
    let mut sum = [0.0f64; 3];
    let mut sq = [0.0f64; 3];
    let mut distinct = std::collections::HashSet::new();
    for p in img.pixels() {
        for k in 0..3 {
            sum[k] += p[k] as f64;
            sq[k] += (p[k] as f64).powi(2);
        }
        if distinct.len() < 1000 {
            distinct.insert(p.0);
        }
    }
    let std: f64 = (0..3)
        .map(|k| (sq[k] / n - (sum[k] / n).powi(2)).max(0.0).sqrt())
        .sum::<f64>()
        / 3.0;
    println!(
        "{}: {}×{}, mean ({:.1}, {:.1}, {:.1}), standard deviation {std:.1}, {}{} colours",
        a.image.display(),
        img.width(),
        img.height(),
        sum[0] / n,
        sum[1] / n,
        sum[2] / n,
        distinct.len(),
        if distinct.len() >= 1000 { "+" } else { "" }
    );
    if std < 2.0 || distinct.len() < 16 {
        bail!("{} looks blank", a.image.display());
    }
    Ok(())
}
