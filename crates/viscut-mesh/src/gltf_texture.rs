//! Base-colour textures of a glTF file, sampled at the vertices.
//!
//! An image is a PNG or JPEG (the two formats glTF 2.0 allows) in a buffer view, a
//! `data:` URI or a file inside the glTF's folder. Its size is read from its header
//! and checked against [`MAX_TEXELS`] and the file's remaining budget before it is
//! decoded, and the image crate decodes it under [`image::Limits`] sized from them, so
//! that a small file that declares a huge picture is refused before anything is
//! allocated. Texels are kept as the sRGB bytes they are (the specification's encoding
//! for `baseColorTexture`), shared between the textures that use one image, and turned
//! linear through a table when sampled.
//!
//! Sampling is bilinear at the vertex's `TEXCOORD_n`, with the sampler's wrap modes
//! (repeat, mirrored repeat, clamp to edge), as a texture unit with linear
//! magnification samples the level-0 image. A vertex takes one sample: texture detail
//! finer than the mesh's vertices is not resolved (viscut shades per vertex).

use std::path::Path;

use gltf::texture::WrappingMode;

/// The most texels an image may have (8192²).
pub const MAX_TEXELS: u64 = 1 << 26;

/// The most texels one file's textures may hold together (2^28, 768 MiB as sRGB bytes).
pub const MAX_TOTAL_TEXELS: u64 = 1 << 28;

/// A decoded image (sRGB bytes), with the wrap modes of the sampler it is read with.
#[derive(Clone)]
pub(crate) struct Texture {
    width: u32,
    height: u32,
    /// sRGB bytes per texel, rows from the top (glTF's v = 0 is the image's top row).
    texels: std::sync::Arc<[[u8; 3]]>,
    wrap: [WrappingMode; 2],
}

/// The linear value of each sRGB byte.
fn lut() -> &'static [f32; 256] {
    static LUT: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    LUT.get_or_init(|| std::array::from_fn(|v| srgb_to_linear(v as f32 / 255.0)))
}

/// The sRGB transfer function's inverse (IEC 61966-2-1).
pub(crate) fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl Texture {
    /// Decodes an image's bytes (PNG or JPEG) of at most `budget` texels (and
    /// [`MAX_TEXELS`]), checking its declared size first.
    pub(crate) fn decode(bytes: &[u8], budget: u64) -> Result<Self, String> {
        let reader = || {
            image::ImageReader::new(std::io::Cursor::new(bytes))
                .with_guessed_format()
                .map_err(|e| e.to_string())
        };
        match reader()?.format() {
            Some(image::ImageFormat::Png | image::ImageFormat::Jpeg) => {}
            Some(f) => return Err(format!("{f:?} images are not glTF 2.0 textures")),
            None => return Err("not a PNG or JPEG image".into()),
        }
        let (w, h) = reader()?.into_dimensions().map_err(|e| e.to_string())?;
        let count = u64::from(w) * u64::from(h);
        let limit = MAX_TEXELS.min(budget);
        if count == 0 || count > limit {
            return Err(format!(
                "{w} × {h} texels, outside 1..={limit} (viscut's limit of {MAX_TEXELS} per image and {} per file)",
                MAX_TOTAL_TEXELS
            ));
        }
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(w);
        limits.max_image_height = Some(h);
        limits.max_alloc = Some(count * 16);
        let mut r = reader()?;
        r.limits(limits);
        let img = r.decode().map_err(|e| e.to_string())?.into_rgb8();
        let (width, height) = img.dimensions();
        if (width, height) != (w, h) {
            return Err(format!(
                "declares {w} × {h} texels but holds {width} × {height}"
            ));
        }
        let texels = img.pixels().map(|p| p.0).collect();
        Ok(Self {
            width,
            height,
            texels,
            wrap: [WrappingMode::Repeat; 2],
        })
    }

    /// The same image read with other wrap modes.
    pub(crate) fn with_wrap(&self, wrap: [WrappingMode; 2]) -> Self {
        Self {
            wrap,
            ..self.clone()
        }
    }

    /// How many texels it has.
    pub(crate) fn texel_count(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }

    /// The linear texel at integer coordinates after wrapping.
    fn texel(&self, x: i64, y: i64) -> [f32; 3] {
        let x = wrap(x, self.width, self.wrap[0]);
        let y = wrap(y, self.height, self.wrap[1]);
        let t = self.texels[y * self.width as usize + x];
        let lut = lut();
        [lut[t[0] as usize], lut[t[1] as usize], lut[t[2] as usize]]
    }

    /// The bilinear sample at texture coordinates (u, v), texel centres at half
    /// integers.
    pub(crate) fn sample(&self, uv: [f32; 2]) -> [f32; 3] {
        let fx = f64::from(uv[0]) * f64::from(self.width) - 0.5;
        let fy = f64::from(uv[1]) * f64::from(self.height) - 0.5;
        if !(fx.is_finite() && fy.is_finite()) {
            return self.texel(0, 0);
        }
        // Coordinates far outside [0, 1] wrap the same as their remainder; clamping
        // them first keeps the integer arithmetic in range.
        let (fx, fy) = (fx.clamp(-1e9, 1e9), fy.clamp(-1e9, 1e9));
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = ((fx - x0) as f32, (fy - y0) as f32);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let mut out = [0.0; 3];
        for (dx, dy, w) in [
            (0, 0, (1.0 - tx) * (1.0 - ty)),
            (1, 0, tx * (1.0 - ty)),
            (0, 1, (1.0 - tx) * ty),
            (1, 1, tx * ty),
        ] {
            let t = self.texel(x0 + dx, y0 + dy);
            for c in 0..3 {
                out[c] += w * t[c];
            }
        }
        out
    }
}

/// A texel index along an axis of `n` texels under a wrap mode.
fn wrap(i: i64, n: u32, mode: WrappingMode) -> usize {
    let n = i64::from(n);
    (match mode {
        WrappingMode::ClampToEdge => i.clamp(0, n - 1),
        WrappingMode::Repeat => i.rem_euclid(n),
        WrappingMode::MirroredRepeat => {
            let p = i.rem_euclid(2 * n);
            if p < n { p } else { 2 * n - 1 - p }
        }
    }) as usize
}

/// The bytes of image `img`: its buffer view, or its URI (a `data:` URI or a file
/// inside `base`).
pub(crate) fn image_bytes(
    img: &gltf::Image<'_>,
    buffers: &[Vec<u8>],
    base: Option<&Path>,
) -> Result<Vec<u8>, String> {
    match img.source() {
        gltf::image::Source::View { view, .. } => {
            let buffer = buffers.get(view.buffer().index()).map_or(&[][..], |b| b);
            let (o, l) = (view.offset(), view.length());
            o.checked_add(l)
                .and_then(|end| buffer.get(o..end))
                .map(<[u8]>::to_vec)
                .ok_or_else(|| {
                    format!(
                        "view {} ({l} bytes at {o}) lies outside its buffer of {} bytes",
                        view.index(),
                        buffer.len()
                    )
                })
        }
        gltf::image::Source::Uri { uri, .. } => {
            crate::gltf_check::uri_data(uri, base, MAX_TEXELS as usize * 4)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tex(wrap: WrappingMode) -> Texture {
        Texture {
            width: 2,
            height: 1,
            texels: vec![[0; 3], [255; 3]].into(),
            wrap: [wrap, wrap],
        }
    }

    #[test]
    fn bilinear_sampling_with_wrap_modes() {
        let t = tex(WrappingMode::ClampToEdge);
        assert_eq!(t.sample([0.25, 0.5]), [0.0; 3], "texel centre");
        assert_eq!(t.sample([0.75, 0.5]), [1.0; 3]);
        assert!(
            (t.sample([0.5, 0.5])[0] - 0.5).abs() < 1e-6,
            "between centres"
        );
        assert_eq!(t.sample([-3.0, 9.0]), [0.0; 3], "clamped");
        let r = tex(WrappingMode::Repeat);
        assert_eq!(r.sample([1.25, 0.5]), [0.0; 3]);
        assert!(
            (r.sample([0.0, 0.5])[0] - 0.5).abs() < 1e-6,
            "wraps across the edge"
        );
        let m = tex(WrappingMode::MirroredRepeat);
        assert_eq!(m.sample([1.25, 0.5]), [1.0; 3], "mirrored");
        assert!(t.sample([f32::NAN, 0.0]).iter().all(|c| c.is_finite()));
        assert!(r.sample([1e30, -1e30]).iter().all(|c| c.is_finite()));
    }

    #[test]
    fn srgb_decoding_is_the_standard_curve() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
    }

    #[test]
    fn bad_images_are_refused() {
        let w = MAX_TEXELS;
        assert!(Texture::decode(b"not an image", w).is_err());
        // A PNG header declaring 100000 × 100000 pixels, with nothing after it.
        let mut ihdr = b"IHDR".to_vec();
        ihdr.extend(100_000u32.to_be_bytes());
        ihdr.extend(100_000u32.to_be_bytes());
        ihdr.extend([8, 2, 0, 0, 0]);
        let mut png = b"\x89PNG\r\n\x1a\n\0\0\0\r".to_vec();
        png.extend(&ihdr);
        png.extend(crc32fast::hash(&ihdr).to_be_bytes());
        png.extend(0u32.to_be_bytes());
        png.extend(b"IDAT");
        png.extend(crc32fast::hash(b"IDAT").to_be_bytes());
        let e = Texture::decode(&png, w).err().unwrap();
        assert!(e.contains("100000 × 100000"), "{e}");
    }
}
