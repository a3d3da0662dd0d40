//! Base-colour textures of a glTF file, sampled at the vertices.
//!
//! An image is a PNG or JPEG (the two formats glTF 2.0 allows) in a buffer view, a
//! `data:` URI or a file inside the glTF's folder; the image crate decodes it under
//! [`image::Limits`] sized from [`MAX_TEXELS`], so that a small file that declares a
//! huge picture is refused before anything is allocated. Texels are sRGB-encoded (the
//! specification's rule for `baseColorTexture`) and are decoded to linear RGB once.
//!
//! Sampling is bilinear at the vertex's `TEXCOORD_n`, with the sampler's wrap modes
//! (repeat, mirrored repeat, clamp to edge), as a texture unit with linear
//! magnification samples the level-0 image. A vertex takes one sample: texture detail
//! finer than the mesh's vertices is not resolved (viscut shades per vertex).

use std::path::Path;

use gltf::texture::WrappingMode;

/// The most texels an image may have (8192²).
pub const MAX_TEXELS: u64 = 1 << 26;

/// A decoded texture in linear RGB, with its sampler's wrap modes.
pub(crate) struct Texture {
    width: u32,
    height: u32,
    /// Linear RGB per texel, rows from the top (glTF's v = 0 is the image's top row).
    texels: Vec<[f32; 3]>,
    wrap: [WrappingMode; 2],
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
    /// Decodes an image's bytes (PNG or JPEG).
    pub(crate) fn decode(bytes: &[u8], wrap: [WrappingMode; 2]) -> Result<Self, String> {
        let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| e.to_string())?;
        match reader.format() {
            Some(image::ImageFormat::Png | image::ImageFormat::Jpeg) => {}
            Some(f) => return Err(format!("{f:?} images are not glTF 2.0 textures")),
            None => return Err("not a PNG or JPEG image".into()),
        }
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(16384);
        limits.max_image_height = Some(16384);
        limits.max_alloc = Some(MAX_TEXELS * 8);
        reader.limits(limits);
        let img = reader.decode().map_err(|e| e.to_string())?.into_rgb8();
        let (width, height) = img.dimensions();
        if u64::from(width) * u64::from(height) > MAX_TEXELS {
            return Err(format!(
                "{width} × {height} texels, more than viscut's limit of {MAX_TEXELS}"
            ));
        }
        let lut: Vec<f32> = (0..=255u8)
            .map(|v| srgb_to_linear(f32::from(v) / 255.0))
            .collect();
        let texels = img
            .pixels()
            .map(|p| [lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize]])
            .collect();
        Ok(Self {
            width,
            height,
            texels,
            wrap,
        })
    }

    /// The texel at integer coordinates after wrapping.
    fn texel(&self, x: i64, y: i64) -> [f32; 3] {
        let x = wrap(x, self.width, self.wrap[0]);
        let y = wrap(y, self.height, self.wrap[1]);
        self.texels[y * self.width as usize + x]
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
            crate::gltf_io::uri_data(uri, base, MAX_TEXELS as usize * 4)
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
            texels: vec![[0.0; 3], [1.0; 3]],
            wrap: [wrap, wrap],
        }
    }

    #[test]
    fn bilinear_sampling_with_wrap_modes() {
        let t = tex(WrappingMode::ClampToEdge);
        assert_eq!(t.sample([0.25, 0.5]), [0.0; 3], "texel centre");
        assert_eq!(t.sample([0.75, 0.5]), [1.0; 3]);
        assert_eq!(t.sample([0.5, 0.5]), [0.5; 3], "between centres");
        assert_eq!(t.sample([-3.0, 9.0]), [0.0; 3], "clamped");
        let r = tex(WrappingMode::Repeat);
        assert_eq!(r.sample([1.25, 0.5]), [0.0; 3]);
        assert_eq!(r.sample([0.0, 0.5]), [0.5; 3], "wraps across the edge");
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
        let w = [WrappingMode::Repeat; 2];
        assert!(Texture::decode(b"not an image", w).is_err());
        // A PNG header declaring 100000 × 100000 pixels, with nothing after it.
        let mut png = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR".to_vec();
        png.extend(100_000u32.to_be_bytes());
        png.extend(100_000u32.to_be_bytes());
        png.extend([8, 2, 0, 0, 0, 0, 0, 0, 0]);
        assert!(Texture::decode(&png, w).is_err());
    }
}
