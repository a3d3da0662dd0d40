//! `viscut import`: a glTF scene as an editable TOML scene file that refers to the
//! glTF file for its geometry (docs/DESIGN.md, "glTF scenes").

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

use super::common::{AllowArgs, InputArgs};

/// Arguments of `viscut import`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The glTF scene (.gltf or .glb).
    pub gltf: PathBuf,
    /// The scene file to write (TOML).
    #[arg(short, long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub allow: AllowArgs,
    #[command(flatten)]
    pub input: InputArgs,
}

/// Runs `viscut import`.
pub fn run(a: Args) -> Result<()> {
    if viscut_mesh::MeshFormat::of_path(&a.gltf) != Some(viscut_mesh::MeshFormat::Gltf) {
        bail!("{}: not a glTF file (.gltf or .glb)", a.gltf.display());
    }
    let mut scene = a.input.load(&a.gltf, &a.allow.folders()?)?;
    // A bare file name's folder is the working directory.
    let folder = |p: &Path| {
        if p.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            p.to_path_buf()
        }
    };
    let out_dir = std::path::absolute(folder(a.output.parent().unwrap_or(Path::new(""))))?;
    let gltf_dir = std::path::absolute(folder(&scene.base))?;
    // The file is named relative to the scene when it lies in the scene's folder, else
    // by its absolute path (then the scene is opened with --allow that folder).
    let name = |p: &Path| -> Result<PathBuf> {
        let full = gltf_dir.join(p);
        Ok(match full.strip_prefix(&out_dir) {
            Ok(rel) => rel.to_path_buf(),
            Err(_) => std::path::absolute(&full)?,
        })
    };
    let mut outside = false;
    for o in &mut scene.file.objects {
        if let Some(m) = &o.mesh {
            let n = name(m)?;
            outside |= n.is_absolute();
            o.mesh = Some(n);
        }
        if let Some(src) = &mut o.albedo_from {
            src.mesh = name(&src.mesh)?;
        }
    }
    let text = format!(
        "# Imported from {} by `viscut import`: the objects' geometry, textures and\n# vertex colours are read from it; materials, placement, camera and lighting are\n# this file's.\n{}",
        a.gltf.display(),
        scene.to_toml()
    );
    viscut_core::atomic::write_atomic(&a.output, text.as_bytes())
        .with_context(|| format!("writing {}", a.output.display()))?;
    println!(
        "{}: {} objects from {}",
        a.output.display(),
        scene.file.objects.len(),
        a.gltf.display()
    );
    if outside {
        println!(
            "note: {} lies outside the scene's folder; open the scene with --allow {}",
            a.gltf.display(),
            gltf_dir.display()
        );
    }
    Ok(())
}
