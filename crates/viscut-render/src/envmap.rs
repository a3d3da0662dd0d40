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

/// Reads an equirectangular map (format from the extension).
pub fn load_envmap(path: &Path) -> Result<LoadedEnv, EnvError> {
    let err = |m: String| EnvError {
        path: path.to_path_buf(),
        message: m,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    let (w, h, texels, encoding) = match ext.as_str() {
        "hdr" => read_hdr(path).map_err(err)?,
        "exr" => read_exr(path).map_err(err)?,
        _ => {
            return Err(err(
                "unknown environment map format (expected .hdr or .exr)".into(),
            ));
        }
    };
    if w != 2 * h {
        return Err(err(format!(
            "an equirectangular map is twice as wide as high; this one is {w} × {h}"
        )));
    }
    let (map, clamped) = EnvMap::new(w, h, texels).map_err(|e| err(e.to_string()))?;
    let mut warnings = Vec::new();
    if clamped > 0 {
        warnings.push(format!(
            "clamped {clamped} negative values to 0 ({encoding} compression ringing)"
        ));
    }
    Ok(LoadedEnv {
        map,
        encoding,
        warnings,
    })
}

fn read_hdr(path: &Path) -> Result<(usize, usize, Vec<Rgb>, String), String> {
    use image::ImageDecoder;
    use std::io::{Read, Seek};
    let f = std::fs::File::open(path).map_err(|e| format!("cannot open: {e}"))?;
    let mut r = std::io::BufReader::new(f);
    // Radiance files start "#?RADIANCE" or, as many writers (Blender among them) put
    // it, "#?RGBE". The image crate's strict mode knows only the first, so check the
    // "#?" here and let its lenient mode read the rest of the header.
    let mut magic = [0u8; 2];
    r.read_exact(&mut magic)
        .map_err(|_| "not a Radiance HDR file (too short)".to_string())?;
    if &magic != b"#?" {
        return Err("not a Radiance HDR file (no #? signature)".into());
    }
    r.rewind().map_err(|e| format!("cannot read: {e}"))?;
    let dec = image::codecs::hdr::HdrDecoder::new_nonstrict(r)
        .map_err(|e| format!("not a Radiance HDR file: {e}"))?;
    let (w, h) = dec.dimensions();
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
    Ok((w as usize, h as usize, texels, "rgbe".into()))
}

fn read_exr(path: &Path) -> Result<(usize, usize, Vec<Rgb>, String), String> {
    let meta = exr::meta::MetaData::read_from_file(path, false)
        .map_err(|e| format!("not a readable OpenEXR file: {e}"))?;
    let header = meta.headers.first().ok_or("the EXR file has no layers")?;
    let compression = header.compression.to_string();
    let image = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0.0f32; 3]; res.width() * res.height()]),
        |img: &mut (usize, Vec<Rgb>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            img.1[pos.y() * img.0 + pos.x()] = [r, g, b];
        },
    )
    .map_err(|e| format!("cannot decode its pixels ({compression} compression): {e}"))?;
    let size = image.layer_data.size;
    Ok((
        size.width(),
        size.height(),
        image.layer_data.channel_data.pixels.1,
        compression,
    ))
}
