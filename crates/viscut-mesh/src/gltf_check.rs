//! What the gltf crate would trust, checked before it reads: every accessor a
//! primitive names exists (gltf-json 1.4.1 indexes it unchecked while validating);
//! images have a source and, in a buffer view, a MIME type, and textures name images
//! and samplers that exist (the crate unwraps them); buffers are read here, not by
//! `gltf::import_buffers`: `data:` URIs are decoded, other URIs must be relative paths
//! inside the file's folder (no scheme, no absolute path, no `..`), read up to the
//! buffer's declared length; every accessor read is the type viscut needs
//! (`POSITION`/`NORMAL` FLOAT VEC3, indices unsigned SCALAR, `COLOR_0` and `TEXCOORD_n`
//! float or normalized) and lies inside its view and buffer, sparse parts included; a
//! bad one is an error naming the accessor, never skipped.

use std::io::Read;
use std::path::{Component, Path};

use gltf::accessor::{DataType, Dimensions};

use crate::{MeshErrorKind, MeshLimits};

fn parse_err(m: String) -> MeshErrorKind {
    MeshErrorKind::Parse(m)
}

/// Refuses a primitive naming an accessor that does not exist, before the gltf crate's
/// validation would index it.
pub(crate) fn check_references(root: &gltf::json::Root) -> Result<(), MeshErrorKind> {
    let n = root.accessors.len();
    for (mi, mesh) in root.meshes.iter().enumerate() {
        for (pi, p) in mesh.primitives.iter().enumerate() {
            let named = p.attributes.values().chain(p.indices.iter()).chain(
                p.targets.iter().flatten().flat_map(|t| {
                    t.positions
                        .iter()
                        .chain(t.normals.iter())
                        .chain(t.tangents.iter())
                }),
            );
            for a in named {
                if a.value() >= n {
                    return Err(parse_err(format!(
                        "mesh {mi} primitive {pi} names accessor {}, but there are {n}",
                        a.value()
                    )));
                }
            }
        }
    }
    check_images(root)
}

/// Refuses what the gltf crate's image and texture accessors would unwrap: an image
/// with neither a buffer view nor a URI, one in a buffer view without a MIME type (the
/// specification requires it there), and references past the end of their arrays.
fn check_images(root: &gltf::json::Root) -> Result<(), MeshErrorKind> {
    let views = root.buffer_views.len();
    for (i, img) in root.images.iter().enumerate() {
        let fault = match (&img.buffer_view, &img.uri) {
            (Some(v), _) if v.value() >= views => Some(format!(
                "names buffer view {}, but there are {views}",
                v.value()
            )),
            (Some(_), _) if img.mime_type.is_none() => {
                Some("lies in a buffer view without a mimeType".to_string())
            }
            (None, None) => Some("has neither a bufferView nor a uri".to_string()),
            _ => None,
        };
        if let Some(f) = fault {
            return Err(parse_err(format!("image {i} {f}")));
        }
    }
    let (images, samplers) = (root.images.len(), root.samplers.len());
    for (i, t) in root.textures.iter().enumerate() {
        if t.source.value() >= images || t.sampler.is_some_and(|s| s.value() >= samplers) {
            return Err(parse_err(format!(
                "texture {i} names image {} or a sampler past the file's {images} images and {samplers} samplers",
                t.source.value()
            )));
        }
    }
    Ok(())
}

/// The data of every buffer, checked against its declared length.
pub(crate) fn buffer_data(
    doc: &gltf::Document,
    blob: Option<Vec<u8>>,
    base: Option<&Path>,
) -> Result<Vec<Vec<u8>>, MeshErrorKind> {
    let mut out = Vec::new();
    let mut blob = blob;
    for b in doc.buffers() {
        let i = b.index();
        let data = match b.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                parse_err(format!(
                    "buffer {i} is the GLB's binary chunk, which the file lacks"
                ))
            })?,
            gltf::buffer::Source::Uri(uri) => uri_data(uri, base, b.length())
                .map_err(|m| parse_err(format!("buffer {i} ({}): {m}", short(uri))))?,
        };
        if data.len() < b.length() {
            return Err(parse_err(format!(
                "buffer {i} declares {} bytes but holds {}",
                b.length(),
                data.len()
            )));
        }
        out.push(data);
    }
    Ok(out)
}

/// A URI shortened for a message (data URIs are long).
fn short(uri: &str) -> String {
    let s: String = uri.chars().take(60).collect();
    if s.len() < uri.len() {
        format!("{s}…")
    } else {
        s
    }
}

/// The bytes a buffer URI names: a base64 `data:` URI, or a relative path inside
/// `base` (read up to `length` bytes).
pub(crate) fn uri_data(uri: &str, base: Option<&Path>, length: usize) -> Result<Vec<u8>, String> {
    use base64::Engine;
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, data) = rest
            .split_once(";base64,")
            .ok_or("a data URI that is not base64")?;
        return base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| format!("bad base64: {e}"));
    }
    let rel = inside_path(uri)?;
    let base = base.ok_or("an external file, but the glTF was given as bytes")?;
    let path = base.join(rel);
    let f = std::fs::File::open(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !f.metadata().map(|m| m.is_file()).unwrap_or(false) {
        return Err(format!("{} is not a regular file", path.display()));
    }
    let mut data = Vec::new();
    f.take(length as u64)
        .read_to_end(&mut data)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(data)
}

/// A URI as a path that stays inside the glTF's folder: percent-decoded, relative,
/// without `..`; anything else is refused with the reason.
pub(crate) fn inside_path(uri: &str) -> Result<std::path::PathBuf, String> {
    if uri.contains(':') {
        return Err("only data: URIs and relative paths are read".into());
    }
    let decoded = percent_decode(uri).ok_or("a badly percent-encoded URI")?;
    let p = Path::new(&decoded);
    if decoded.starts_with(['/', '\\']) || p.is_absolute() {
        return Err("an absolute path; buffers must lie in the glTF's folder".into());
    }
    if decoded.contains('\\') || p.components().any(|c| !matches!(c, Component::Normal(_))) {
        return Err("a path that leaves the glTF's folder (\"..\" or \"\\\")".into());
    }
    Ok(p.to_path_buf())
}

/// Percent-decoding (RFC 3986) into UTF-8; `None` on a bad escape or bytes that are
/// not UTF-8.
fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// What an accessor must be for the role it is read in.
#[derive(Clone, Copy)]
pub(crate) enum Role {
    Position,
    Normal,
    Indices,
    /// `COLOR_n`.
    Color,
    /// `TEXCOORD_n`.
    TexCoord,
}

impl Role {
    fn name(self) -> &'static str {
        match self {
            Role::Position => "POSITION",
            Role::Normal => "NORMAL",
            Role::Indices => "indices",
            Role::Color => "COLOR_0",
            Role::TexCoord => "TEXCOORD",
        }
    }
}

/// Refuses an accessor of the wrong type for its role, or one whose data (dense or
/// sparse) does not lie inside its views and buffers.
pub(crate) fn check_accessor(
    a: &gltf::Accessor<'_>,
    role: Role,
    buffers: &[Vec<u8>],
    limits: &MeshLimits,
) -> Result<(), MeshErrorKind> {
    let err = |m: String| parse_err(format!("accessor {} ({}): {m}", a.index(), role.name()));
    let ok_type = match role {
        Role::Position | Role::Normal => {
            a.data_type() == DataType::F32 && a.dimensions() == Dimensions::Vec3 && !a.normalized()
        }
        Role::Indices => {
            matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
                && a.dimensions() == Dimensions::Scalar
        }
        Role::Color | Role::TexCoord => {
            let dims = match role {
                Role::Color => matches!(a.dimensions(), Dimensions::Vec3 | Dimensions::Vec4),
                _ => a.dimensions() == Dimensions::Vec2,
            };
            let unorm = matches!(a.data_type(), DataType::U8 | DataType::U16) && a.normalized();
            dims && (a.data_type() == DataType::F32 || unorm)
        }
    };
    if !ok_type {
        let want = match role {
            Role::Indices => "an unsigned integer SCALAR",
            Role::Color => "FLOAT or normalized UNSIGNED_BYTE/SHORT VEC3 or VEC4",
            Role::TexCoord => "FLOAT or normalized UNSIGNED_BYTE/SHORT VEC2",
            _ => "FLOAT VEC3 (quantized meshes are not read)",
        };
        return Err(err(format!(
            "is {:?} {:?}, but {} must be {want}",
            a.data_type(),
            a.dimensions(),
            role.name()
        )));
    }
    match role {
        Role::Indices => limits.check_triangles(a.count() as u64 / 3),
        _ => limits.check_vertices(a.count() as u64),
    }?;
    if let Some(v) = a.view() {
        in_view(&v, a.offset(), a.count(), a.size(), buffers).map_err(err)?;
    }
    if let Some(s) = a.sparse() {
        if s.count() > a.count() {
            return Err(err(format!(
                "{} sparse values for {} elements",
                s.count(),
                a.count()
            )));
        }
        let isize = match s.indices().index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        let (iv, vv) = (s.indices().view(), s.values().view());
        for (view, offset, size) in [
            (&iv, s.indices().offset(), isize),
            (&vv, s.values().offset(), a.size()),
        ] {
            if view.stride().is_some() {
                return Err(err("a sparse view has a stride".into()));
            }
            in_view(view, offset, s.count(), size, buffers)
                .map_err(|m| err(format!("sparse part: {m}")))?;
        }
    }
    Ok(())
}

/// Checks that `count` elements of `size` bytes from `offset` lie inside the view, and
/// the view inside its buffer.
fn in_view(
    v: &gltf::buffer::View<'_>,
    offset: usize,
    count: usize,
    size: usize,
    buffers: &[Vec<u8>],
) -> Result<(), String> {
    let buffer = buffers.get(v.buffer().index()).map_or(0, Vec::len) as u64;
    let (vo, vl) = (v.offset() as u64, v.length() as u64);
    if vo.checked_add(vl).is_none_or(|end| end > buffer) {
        return Err(format!(
            "view {} ({vl} bytes at {vo}) lies outside its buffer of {buffer} bytes",
            v.index()
        ));
    }
    let stride = v.stride().unwrap_or(size) as u64;
    if stride < size as u64 {
        return Err(format!("a stride of {stride} bytes for elements of {size}"));
    }
    if count == 0 {
        return Ok(());
    }
    let end = (count as u64 - 1)
        .checked_mul(stride)
        .and_then(|x| x.checked_add(offset as u64 + size as u64));
    if end.is_none_or(|e| e > vl) {
        return Err(format!(
            "{count} elements of {size} bytes (stride {stride}) from byte {offset} overrun view {} of {vl} bytes",
            v.index()
        ));
    }
    Ok(())
}
