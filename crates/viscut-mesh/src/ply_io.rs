//! PLY (ASCII and binary, either endianness): the `vertex` element's x, y, z (and
//! nx, ny, nz when present) and the `face` element's index list (`vertex_indices` or
//! `vertex_index`), polygons split into fans; other elements and properties are read
//! over.
//!
//! Written here rather than taken from a crate: ply-rs 0.1.3 (the crate viscut used)
//! panics on a header number above 2^64 and allocates what a header declares before
//! reading it, and its maintained forks keep that parser. PLY is small enough that a
//! reader which never trusts a count is shorter than the guards around one that does:
//! every count here only bounds a loop, allocations grow with the bytes actually read,
//! and every refusal names the header line or the element.

use crate::{MeshErrorKind, MeshLimits, Raw};

/// A scalar type of the format.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(word: &str) -> Option<Self> {
        Some(match word {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

/// A property: a scalar, or a list with its count type and item type.
#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Scalar,
    list_count: Option<Scalar>,
}

/// An element of the header: its name, declared count and properties.
#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

fn parse_err(m: String) -> MeshErrorKind {
    MeshErrorKind::Parse(m)
}

/// A `property` line's words after "property".
fn property(rest: &[&str], line: &str) -> Result<Property, String> {
    let ty = |w: &str| Scalar::parse(w).ok_or_else(|| format!("unknown type {w:?}"));
    match rest {
        ["list", c, t, name] => {
            let count = ty(c)?;
            if !count.is_integer() {
                return Err("a list's count must have an integer type".into());
            }
            Ok(Property {
                name: name.to_string(),
                kind: ty(t)?,
                list_count: Some(count),
            })
        }
        [t, name] => Ok(Property {
            name: name.to_string(),
            kind: ty(t)?,
            list_count: None,
        }),
        _ => Err(format!("cannot read {line:?}")),
    }
}

/// Parses the header; returns the elements, the encoding and where the body starts.
fn header(bytes: &[u8]) -> Result<(Vec<Element>, Encoding, usize), MeshErrorKind> {
    // The header ends at the first line that is "end_header" (a comment may hold the
    // words).
    const END: &[u8] = b"\nend_header";
    let end = bytes
        .windows(END.len() + 1)
        .position(|w| &w[..END.len()] == END && matches!(w[END.len()], b'\r' | b'\n'))
        .map(|at| at + 1)
        .ok_or_else(|| parse_err("not a PLY file: no end_header line".into()))?;
    let mut body = end + END.len() - 1;
    // The header ends with a line break: "\n", or "\r\n" from some writers.
    if bytes.get(body) == Some(&b'\r') {
        body += 1;
    }
    if bytes.get(body) == Some(&b'\n') {
        body += 1;
    }
    let text = std::str::from_utf8(&bytes[..end])
        .map_err(|_| parse_err("the PLY header is not text".into()))?;
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, l)) if l.trim_end() == "ply" => {}
        _ => {
            return Err(parse_err(
                "not a PLY file: it does not start with \"ply\"".into(),
            ));
        }
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    for (i, line) in lines {
        let at = |m: &str| parse_err(format!("header line {}: {m}", i + 1));
        let words: Vec<&str> = line.split_ascii_whitespace().collect();
        match words.as_slice() {
            [] | ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, version] => {
                if *version != "1.0" {
                    return Err(at(&format!(
                        "unsupported PLY version {version:?} (1.0 is read)"
                    )));
                }
                encoding = Some(match *f {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::Little,
                    "binary_big_endian" => Encoding::Big,
                    other => return Err(at(&format!("unknown format {other:?}"))),
                });
            }
            ["element", name, count] => {
                let count = count.parse::<u64>().map_err(|_| {
                    at(&format!(
                        "element count {count:?} is not a whole number below 2^64"
                    ))
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    properties: Vec::new(),
                });
            }
            ["property", rest @ ..] => {
                let e = elements
                    .last_mut()
                    .ok_or_else(|| at("a property before any element"))?;
                e.properties.push(property(rest, line).map_err(|m| at(&m))?);
            }
            _ => return Err(at(&format!("cannot read {line:?}"))),
        }
    }
    let encoding = encoding.ok_or_else(|| parse_err("the PLY header has no format line".into()))?;
    Ok((elements, encoding, body))
}

/// Reads values one by one from the body.
struct Body<'a> {
    bytes: &'a [u8],
    at: usize,
    encoding: Encoding,
}

impl Body<'_> {
    fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }

    /// The next value as a number; `None` at the end of the file or on a bad token.
    fn value(&mut self, kind: Scalar) -> Option<f64> {
        if self.encoding == Encoding::Ascii {
            return self.token(kind);
        }
        let b = self.bytes.get(self.at..self.at + kind.size())?;
        self.at += kind.size();
        let le = self.encoding == Encoding::Little;
        macro_rules! num {
            ($t:ty) => {{
                let a = b.try_into().ok()?;
                (if le {
                    <$t>::from_le_bytes(a)
                } else {
                    <$t>::from_be_bytes(a)
                }) as f64
            }};
        }
        Some(match kind {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => num!(i16),
            Scalar::U16 => num!(u16),
            Scalar::I32 => num!(i32),
            Scalar::U32 => num!(u32),
            Scalar::F32 => num!(f32),
            Scalar::F64 => num!(f64),
        })
    }

    fn token(&mut self, kind: Scalar) -> Option<f64> {
        let rest = &self.bytes[self.at..];
        let start = rest.iter().position(|c| !c.is_ascii_whitespace())?;
        let len = rest[start..]
            .iter()
            .position(|c| c.is_ascii_whitespace())
            .unwrap_or(rest.len() - start);
        self.at += start + len;
        let word = std::str::from_utf8(&rest[start..start + len]).ok()?;
        if kind.is_integer() {
            word.parse::<i64>().ok().map(|v| v as f64)
        } else {
            word.parse::<f64>().ok()
        }
    }
}

/// One element instance's values: scalars by property, and the first index list.
struct Instance {
    scalars: Vec<Option<f64>>,
    list: Vec<i64>,
}

impl Instance {
    fn new() -> Self {
        Self {
            scalars: Vec::new(),
            list: Vec::new(),
        }
    }
}

/// Reads one instance of `e` into `out` (reused from instance to instance, so that a
/// million vertices cost no million allocations); `want_list` names the list to keep.
fn instance(
    body: &mut Body<'_>,
    e: &Element,
    want_list: Option<usize>,
    index: u64,
    out: &mut Instance,
) -> Result<(), MeshErrorKind> {
    let short = || {
        parse_err(format!(
            "{} {index}: the file ends or a value is not a number",
            e.name
        ))
    };
    out.scalars.clear();
    out.scalars.resize(e.properties.len(), None);
    out.list.clear();
    for (k, p) in e.properties.iter().enumerate() {
        match p.list_count {
            None => out.scalars[k] = Some(body.value(p.kind).ok_or_else(short)?),
            Some(c) => {
                let n = body.value(c).ok_or_else(short)?;
                if n < 0.0 {
                    return Err(parse_err(format!(
                        "{} {index}: a list of {n} items",
                        e.name
                    )));
                }
                let n = n as u64;
                // A count cannot promise more items than the bytes left could hold.
                if n > body.remaining() as u64 {
                    return Err(short());
                }
                let keep = want_list == Some(k);
                if keep {
                    out.list.reserve(n as usize);
                }
                for _ in 0..n {
                    let v = body.value(p.kind).ok_or_else(short)?;
                    if keep {
                        out.list.push(v as i64);
                    }
                }
            }
        }
    }
    Ok(())
}

/// A scalar property's position by name.
fn find(e: &Element, name: &str) -> Option<usize> {
    e.properties
        .iter()
        .position(|p| p.name == name && p.list_count.is_none())
}

/// Reads a PLY file's bytes.
pub(crate) fn read(bytes: &[u8], limits: &MeshLimits) -> Result<Raw, MeshErrorKind> {
    let (elements, encoding, start) = header(bytes)?;
    let mut body = Body {
        bytes,
        at: start,
        encoding,
    };
    if !elements.iter().any(|e| e.name == "vertex") {
        return Err(parse_err("no vertex element".into()));
    }
    let mut raw = Raw::default();
    let mut normals = Vec::new();
    let mut short_faces = 0usize;
    for e in &elements {
        match e.name.as_str() {
            "vertex" => vertices(&mut body, e, limits, &mut raw, &mut normals)?,
            "face" => faces(&mut body, e, limits, &mut raw, &mut short_faces)?,
            _ => {
                let mut skipped = Instance::new();
                for i in 0..e.count {
                    instance(&mut body, e, None, i, &mut skipped)?;
                }
            }
        }
    }
    if !normals.is_empty() && normals.len() == raw.positions.len() {
        raw.normals = Some(normals);
    }
    if short_faces > 0 {
        raw.warnings.push(format!(
            "skipped {short_faces} faces with fewer than 3 vertices"
        ));
    }
    Ok(raw)
}

fn vertices(
    body: &mut Body<'_>,
    e: &Element,
    limits: &MeshLimits,
    raw: &mut Raw,
    normals: &mut Vec<[f32; 3]>,
) -> Result<(), MeshErrorKind> {
    limits.check_vertices(e.count)?;
    let xyz = ["x", "y", "z"].map(|k| find(e, k));
    let [Some(x), Some(y), Some(z)] = xyz else {
        return Err(parse_err(
            "the vertex element has no scalar x, y and z".into(),
        ));
    };
    let n = match ["nx", "ny", "nz"].map(|k| find(e, k)) {
        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
        _ => None,
    };
    let mut v = Instance::new();
    for i in 0..e.count {
        instance(body, e, None, i, &mut v)?;
        let s = |k: usize| v.scalars[k].unwrap_or(0.0);
        raw.positions.push([s(x), s(y), s(z)]);
        if let Some([a, b, c]) = n {
            normals.push([s(a) as f32, s(b) as f32, s(c) as f32]);
        }
    }
    Ok(())
}

fn faces(
    body: &mut Body<'_>,
    e: &Element,
    limits: &MeshLimits,
    raw: &mut Raw,
    short_faces: &mut usize,
) -> Result<(), MeshErrorKind> {
    let list = e
        .properties
        .iter()
        .position(|p| {
            p.list_count.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index")
        })
        .ok_or_else(|| parse_err("the face element has no vertex_indices list".into()))?;
    if !e.properties[list].kind.is_integer() {
        return Err(parse_err(
            "the face element's vertex_indices are not integers".into(),
        ));
    }
    let mut f = Instance::new();
    for fi in 0..e.count {
        instance(body, e, Some(list), fi, &mut f)?;
        if let Some(&neg) = f.list.iter().find(|i| **i < 0) {
            return Err(MeshErrorKind::NegativeIndex {
                face: fi,
                index: neg,
            });
        }
        if f.list.len() < 3 {
            *short_faces += 1;
            continue;
        }
        limits.check_triangles(raw.triangles.len() as u64 + f.list.len() as u64 - 2)?;
        for k in 1..f.list.len() - 1 {
            raw.triangles
                .push([f.list[0] as u64, f.list[k] as u64, f.list[k + 1] as u64]);
        }
    }
    Ok(())
}
