//! `viscut convert`: lossless re-encoding of a data file (height ↔ index coding, wider
//! values), as the benchmark uses to build the baseline's data from ours.

use std::path::PathBuf;

use anyhow::{Result, bail};
use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::format::DataFile;

/// Arguments of `viscut convert`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The data file to read.
    pub input: PathBuf,
    /// The data file to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Cut coding of the output: height or index.
    #[arg(long)]
    pub coding: CutCoding,
    /// SVC value coding of the output (default: as the input).
    #[arg(long)]
    pub svc_values: Option<ValueCoding>,
    /// VCF value coding of the output (default: as the input).
    #[arg(long)]
    pub vcf_values: Option<ValueCoding>,
}

fn widens(from: ValueCoding, to: ValueCoding) -> bool {
    use ValueCoding::*;
    matches!(
        (from, to),
        (F32, F32) | (U8, U8 | F32) | (Bit, Bit | U8 | F32)
    )
}

/// Runs `viscut convert`.
pub fn run(a: Args) -> Result<()> {
    let f = DataFile::open(&a.input, None)?;
    let p = f.params().clone();
    let sv = a.svc_values.unwrap_or(p.svc_values);
    let vv = a.vcf_values.unwrap_or(p.vcf_values);
    if !widens(p.svc_values, sv) || !widens(p.vcf_values, vv) {
        bail!(
            "{} → {} / {} → {} would lose precision; convert only to equal or wider values",
            p.svc_values.name(),
            sv.name(),
            p.vcf_values.name(),
            vv.name()
        );
    }
    f.reencode(a.coding, sv, vv)?.write(&a.output)?;
    Ok(())
}
