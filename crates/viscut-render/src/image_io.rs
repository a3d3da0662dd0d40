//! Writing and reading images: PNG (exposure, tone mapping, sRGB) and OpenEXR (linear
//! f32), each written to a temporary file beside the destination and renamed over it.

use std::path::{Path, PathBuf};

use crate::raster::HdrImage;

/// Tone mapping of PNG output (choice).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Tonemap {
    /// Narkowicz's fit of the ACES filmic curve: highlights roll off, as film does.
    #[default]
    Aces,
    /// x / (1 + x).
    Reinhard,
    /// Clamp to [0, 1].
    Clamp,
}

viscut_choice::choices! {
    Tonemap, "tone mapping", String, |m| m;
    Aces => "aces",
    Reinhard => "reinhard",
    Clamp => "clamp",
}

/// An image I/O error with the file.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct ImageError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

fn err(path: &Path, m: impl std::fmt::Display) -> ImageError {
    ImageError {
        path: path.to_path_buf(),
        message: m.to_string(),
    }
}

/// Tone-maps a linear value (after exposure) to [0, 1].
pub fn tonemap(x: f32, op: Tonemap) -> f32 {
    let x = x.max(0.0);
    match op {
        // Narkowicz 2015, "ACES Filmic Tone Mapping Curve".
        Tonemap::Aces => ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0),
        Tonemap::Reinhard => x / (1.0 + x),
        Tonemap::Clamp => x.min(1.0),
    }
}

/// The sRGB transfer function.
pub fn srgb(x: f32) -> f32 {
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// 8-bit sRGB pixels of an image: ×2^exposure, tone mapping, sRGB.
pub fn to_srgb8(img: &HdrImage, exposure: f32, op: Tonemap) -> Vec<u8> {
    let k = exposure.exp2();
    img.pixels
        .iter()
        .flat_map(|p| p.map(|c| (srgb(tonemap(c * k, op)) * 255.0 + 0.5).clamp(0.0, 255.0) as u8))
        .collect()
}

fn temp_beside(path: &Path) -> Result<tempfile::NamedTempFile, ImageError> {
    viscut_core::atomic::temp_beside(path).map_err(|e| err(path, e))
}

/// Writes 8-bit RGB pixels as PNG, atomically.
pub fn write_rgb8_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), ImageError> {
    let tmp = temp_beside(path)?;
    image::save_buffer_with_format(
        tmp.path(),
        rgb,
        width,
        height,
        image::ColorType::Rgb8,
        image::ImageFormat::Png,
    )
    .map_err(|e| err(path, e))?;
    tmp.persist(path).map_err(|e| err(path, e.error))?;
    viscut_core::atomic::make_readable(path).map_err(|e| err(path, e))?;
    Ok(())
}

/// Writes a tone-mapped sRGB PNG, atomically.
pub fn write_png(
    path: &Path,
    img: &HdrImage,
    exposure: f32,
    op: Tonemap,
) -> Result<(), ImageError> {
    write_rgb8_png(path, img.width, img.height, &to_srgb8(img, exposure, op))
}

/// Writes a linear f32 OpenEXR (ZIP compression), atomically.
pub fn write_exr(path: &Path, img: &HdrImage) -> Result<(), ImageError> {
    use exr::prelude::*;
    let tmp = temp_beside(path)?;
    let w = img.width as usize;
    let pixels = img.pixels.clone();
    let layer = Layer::new(
        (img.width as usize, img.height as usize),
        LayerAttributes::named("viscut"),
        Encoding::SMALL_LOSSLESS,
        SpecificChannels::rgb(move |pos: Vec2<usize>| {
            let p = pixels[pos.y() * w + pos.x()];
            (p[0], p[1], p[2])
        }),
    );
    Image::from_layer(layer)
        .write()
        .to_file(tmp.path())
        .map_err(|e| err(path, e))?;
    tmp.persist(path).map_err(|e| err(path, e.error))?;
    viscut_core::atomic::make_readable(path).map_err(|e| err(path, e))?;
    Ok(())
}

/// Writes PNG or EXR by the extension (PNG with exposure and tone mapping).
pub fn write_image(
    path: &Path,
    img: &HdrImage,
    exposure: f32,
    op: Tonemap,
) -> Result<(), ImageError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("png") => write_png(path, img, exposure, op),
        Some("exr") => write_exr(path, img),
        _ => Err(err(path, "unknown image format (expected .png or .exr)")),
    }
}

/// Reads a linear image back: EXR as stored, PNG through the inverse sRGB curve (no
/// tone mapping is undone).
pub fn read_image(path: &Path) -> Result<HdrImage, ImageError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("exr") => {
            // The maps' reader: sizes checked against the file before decoding.
            let bytes = std::fs::read(path).map_err(|e| err(path, e))?;
            let (w, h, pixels, _) = crate::envmap::read_exr(&bytes).map_err(|e| err(path, e))?;
            Ok(HdrImage {
                width: w as u32,
                height: h as u32,
                pixels,
            })
        }
        Some("png") => {
            let img = image::open(path).map_err(|e| err(path, e))?.to_rgb8();
            let lin = |c: u8| {
                let x = c as f32 / 255.0;
                if x <= 0.04045 {
                    x / 12.92
                } else {
                    ((x + 0.055) / 1.055).powf(2.4)
                }
            };
            Ok(HdrImage {
                width: img.width(),
                height: img.height(),
                pixels: img
                    .pixels()
                    .map(|p| [lin(p[0]), lin(p[1]), lin(p[2])])
                    .collect(),
            })
        }
        _ => Err(err(path, "unknown image format (expected .png or .exr)")),
    }
}
