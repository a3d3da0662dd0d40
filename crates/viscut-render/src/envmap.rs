//! Reading environment maps: Radiance `.hdr` (the image crate) and OpenEXR `.exr` (the
//! exr crate, every compression it knows, DWAA and DWAB included), equirectangular,
//! oriented as `viscut_core::light` says.
//!
//! Lossy EXR compressions (DWAA/DWAB, B44) ring, leaving some texels slightly negative;
//! those are clamped to 0 and counted in the warnings. A file the decoder cannot read is
//! refused with the compression named, never turned into garbage.

use std::path::{Path, PathBuf};

use viscut_core::light::{EnvMap, Rgb};

/// An environment map error with the file.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct EnvError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub message: String,
}

/// A loaded map and what was repaired.
#[derive(Clone, Debug)]
pub struct LoadedEnv {
    /// The map.
    pub map: EnvMap,
    /// The file's compression (EXR) or format.
    pub encoding: String,
    /// Repairs made.
    pub warnings: Vec<String>,
}

/// The most texels a map may have: 2^27 (16384 × 8192), 1.5 GiB as f32 RGB.
pub const MAX_TEXELS: u64 = 1 << 27;

/// The most texels per byte of file a map may declare: Radiance RLE holds at most 127
/// texels in 8 bytes, and deflate (EXR's ZIP) at most about 1032 bytes per byte of
/// 6-byte half-float texels. A header that promises more than its file can hold is
/// refused before anything is allocated.
const TEXELS_PER_BYTE: u64 = 256;

/// The map formats viscut reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EnvFormat {
    /// Radiance RGBE (`.hdr`).
    Hdr,
    /// OpenEXR (`.exr`).
    Exr,
}

impl EnvFormat {
    /// The format a file's extension names.
    pub fn of_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "hdr" => Some(EnvFormat::Hdr),
            "exr" => Some(EnvFormat::Exr),
            _ => None,
        }
    }
}

/// Reads an equirectangular map (format from the extension).
pub fn load_envmap(path: &Path) -> Result<LoadedEnv, EnvError> {
    let err = |m: String| EnvError {
        path: path.to_path_buf(),
        message: m,
    };
    let format = EnvFormat::of_path(path)
        .ok_or_else(|| err("unknown environment map format (expected .hdr or .exr)".into()))?;
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return Err(err("not a regular file".into()));
    }
    let bytes = std::fs::read(path).map_err(|e| err(format!("cannot read: {e}")))?;
    decode_envmap(&bytes, format).map_err(err)
}

/// Reads an equirectangular map from bytes in memory: what [`load_envmap`] does once it
/// has read the file.
pub fn decode_envmap(bytes: &[u8], format: EnvFormat) -> Result<LoadedEnv, String> {
    let (w, h, texels, encoding) = match format {
        EnvFormat::Hdr => read_hdr(bytes)?,
        EnvFormat::Exr => read_exr(bytes)?,
    };
    if w != 2 * h {
        return Err(format!(
            "an equirectangular map is twice as wide as high; this one is {w} × {h}"
        ));
    }
    let (map, clamped) = EnvMap::new(w, h, texels).map_err(|e| e.to_string())?;
    let mut warnings = Vec::new();
    if clamped > 0 {
        warnings.push(format!(
            "clamped {clamped} negative values to 0 (lossy {encoding} rings)"
        ));
    }
    Ok(LoadedEnv {
        map,
        encoding,
        warnings,
    })
}

/// Refuses a declared size that is out of bounds, or more than `len` bytes can hold.
fn check_size(w: u64, h: u64, len: usize) -> Result<(), String> {
    let texels = w.saturating_mul(h);
    if w == 0 || h == 0 {
        return Err(format!("the map is {w} × {h} texels"));
    }
    if texels > MAX_TEXELS {
        return Err(format!(
            "the map declares {w} × {h} texels, more than the limit of {MAX_TEXELS}"
        ));
    }
    if texels > (len as u64).saturating_mul(TEXELS_PER_BYTE).max(4096) {
        return Err(format!(
            "the header declares {w} × {h} texels, more than a file of {len} bytes can hold"
        ));
    }
    Ok(())
}

fn read_hdr(bytes: &[u8]) -> Result<(usize, usize, Vec<Rgb>, String), String> {
    use image::ImageDecoder;
    // Radiance files start "#?RADIANCE" or, as many writers (Blender among them) put
    // it, "#?RGBE". The image crate's strict mode knows only the first, so check the
    // "#?" here and let its lenient mode read the rest of the header.
    if bytes.len() < 2 {
        return Err("not a Radiance HDR file (too short)".into());
    }
    if &bytes[..2] != b"#?" {
        return Err("not a Radiance HDR file (no #? signature)".into());
    }
    let dec = image::codecs::hdr::HdrDecoder::new_nonstrict(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a Radiance HDR file: {e}"))?;
    let (w, h) = dec.dimensions();
    check_size(w as u64, h as u64, bytes.len())?;
    let mut buf = vec![0u8; dec.total_bytes() as usize];
    dec.read_image(&mut buf)
        .map_err(|e| format!("cannot decode: {e}"))?;
    let texels = buf
        .chunks_exact(12)
        .map(|c| {
            let f = |k: usize| f32::from_ne_bytes([c[k], c[k + 1], c[k + 2], c[k + 3]]);
            [f(0), f(4), f(8)]
        })
        .collect();
    Ok((w as usize, h as usize, texels, "Radiance RGBE".into()))
}

/// The name of an EXR compression, without the word the exr crate appends.
fn compression_name(c: exr::compression::Compression) -> String {
    let s = c.to_string();
    let name = s.strip_suffix(" compression").unwrap_or(&s);
    format!("EXR {name} compression")
}

/// Decodes the first RGB layer of an EXR file's bytes, its size checked first: width,
/// height, texels and the compression's name.
pub(crate) fn read_exr(bytes: &[u8]) -> Result<(usize, usize, Vec<Rgb>, String), String> {
    use exr::prelude::*;
    let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false)
        .map_err(|e| format!("not a readable OpenEXR file: {e}"))?;
    let header = meta.headers.first().ok_or("the EXR file has no layers")?;
    let compression = compression_name(header.compression);
    for h in &meta.headers {
        check_size(
            h.layer_size.width() as u64,
            h.layer_size.height() as u64,
            bytes.len(),
        )?;
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| (res.width(), vec![[0.0f32; 3]; res.width() * res.height()]),
            |img: &mut (usize, Vec<Rgb>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                img.1[pos.y() * img.0 + pos.x()] = [r, g, b];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(|e| format!("cannot decode its pixels ({compression}): {e}"))?;
    let size = image.layer_data.size;
    Ok((
        size.width(),
        size.height(),
        image.layer_data.channel_data.pixels.1,
        compression,
    ))
}
