//! The cut data file: one object's SVCs and VCF cuts (METHOD.md, "The compact cut";
//! `docs/FORMAT.md` is the byte-level specification).
//!
//! A file is little-endian throughout and readable by memory mapping without copying:
//!
//! ```text
//!     header    magic "VISCUT\r\n", version, header size, parameters, section table,
//!               CRC-32 of the header
//!     sections  each at a multiple of 64 bytes, each with its CRC-32 in the table:
//!               SVC offsets, SVC positions, SVC values,
//!               VCF offsets, VCF positions, VCF values (when the object has a field),
//!               ground offsets, positions, values (when it has a ground field)
//! ```
//!
//! A set of cuts is one global node stream (positions: 4-bit heights or u16/u32
//! level-order indices; values: f32, u8 or bits) and (count + 1) u64 offsets into it, so
//! cut i is nodes [offset_i, offset_{i+1}) (see [`crate::cut`]).
//!
//! The header records every parameter that decides the data (directions, tree
//! ordering, codings, thresholds, field geometry) and a BLAKE3 hash of the source mesh
//! and those parameters. [`DataFile::open`] refuses, with a [`FormatError`] naming what
//! is wrong, files that are not viscut files, of another version, truncated, corrupted
//! (header or section CRC), inconsistent (a cut that does not tile the leaves) or stale
//! (another hash than expected). Nothing in a file can make a reader panic.
//!
//! Files are written to a temporary file beside the destination and renamed over it,
//! so a reader never sees a half-written file.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::cut::{
    AnyCutRef, CutCoding, CutStreams, CutStreamsRef, OffsetsRef, ValueCoding, section_bytes,
};
use crate::error::{CoreError, FormatError};
use crate::field::{FieldGeometry, FieldParams, GroundField, GroundFieldParams, RadiusSpacing};
use crate::select::{ErrorMeasure, SelectParams};
use crate::sphere::RepulsionParams;
use crate::tree::LeafOrdering;

/// The first 8 bytes of every data file.
pub const MAGIC: [u8; 8] = *b"VISCUT\r\n";
/// The format version this program reads and writes.
pub const VERSION: u32 = 2;
/// Sections start at multiples of this.
pub const SECTION_ALIGN: usize = 64;

/// The field of an object as recorded in a data file.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FieldHeader {
    /// Sampling parameters.
    pub params: FieldParams,
    /// Bounding-sphere centre (object frame).
    pub centre: [f32; 3],
    /// Bounding-sphere radius.
    pub radius: f32,
}

impl FieldHeader {
    /// The field's geometry.
    pub fn geometry(&self) -> Result<FieldGeometry, CoreError> {
        FieldGeometry::new(self.params, self.centre.into(), self.radius)
    }
}

/// The ground field of an object as recorded in a data file (its centre and radius are
/// the field's).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GroundHeader {
    /// Sampling parameters.
    pub params: GroundFieldParams,
    /// Height of the ground plane in the object's frame.
    pub height: f32,
}

impl GroundHeader {
    /// The ground field's geometry around `field`.
    pub fn geometry(&self, field: &FieldGeometry) -> Result<GroundField, CoreError> {
        GroundField::new(self.params, field, self.height)
    }
}

/// Everything that decides a data file's contents.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DataParams {
    /// How the directions were generated.
    pub directions: RepulsionParams,
    /// Leaf ordering of the direction tree.
    pub ordering: LeafOrdering,
    /// How cut positions are coded.
    pub coding: CutCoding,
    /// How SVC values are coded.
    pub svc_values: ValueCoding,
    /// How VCF values are coded.
    pub vcf_values: ValueCoding,
    /// What the SVCs hold.
    pub svc_function: SvcFunction,
    /// SVC selection thresholds.
    pub svc: SelectParams,
    /// VCF selection thresholds.
    pub vcf: SelectParams,
    /// The object's field, if it has one.
    pub field: Option<FieldHeader>,
    /// The object's ground field, if it has one (only with a field).
    pub ground: Option<GroundHeader>,
    /// Number of vertices (SVCs).
    pub vertex_count: u64,
    /// BLAKE3 hash of the source mesh and every parameter that decides the cuts.
    #[serde(serialize_with = "hex")]
    pub source_hash: [u8; 32],
    /// BLAKE3 hash of what decides the VCF cuts alone (geometry, directions, field, VCF
    /// thresholds), so that a run with other SVC settings can take them over.
    #[serde(serialize_with = "hex")]
    pub vcf_hash: [u8; 32],
}

fn hex<S: serde::Serializer>(h: &[u8; 32], s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&h.iter().map(|b| format!("{b:02x}")).collect::<String>())
}

/// What an SVC is a cut of (choice).
///
/// The paper's SVC is Ṽ_s = V_s · max(0, n·ω): [`SvcFunction::VisibilityCosine`]. With
/// [`SvcFunction::Visibility`] (default) the cut holds V_s alone, 0 below the tangent
/// plane, and shading applies the cosine at each node's direction
/// ([`crate::shade::ShadeContext::cosine`]): the cut is then exact (binary, zero error
/// threshold, 1-bit values) and only the solid-angle threshold limits node size.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum SvcFunction {
    /// V_s, with the cosine applied at shading.
    #[default]
    Visibility,
    /// V_s · max(0, n·ω), as the paper.
    VisibilityCosine,
}

impl SvcFunction {
    /// Stable numeric code used in data files.
    pub fn code(self) -> u8 {
        match self {
            SvcFunction::Visibility => 0,
            SvcFunction::VisibilityCosine => 1,
        }
    }

    /// Inverse of [`SvcFunction::code`].
    pub fn from_code(c: u8) -> Option<Self> {
        match c {
            0 => Some(SvcFunction::Visibility),
            1 => Some(SvcFunction::VisibilityCosine),
            _ => None,
        }
    }

    /// Name as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SvcFunction::Visibility => "visibility",
            SvcFunction::VisibilityCosine => "visibility-cosine",
        }
    }
}

impl std::str::FromStr for SvcFunction {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "visibility" => Ok(SvcFunction::Visibility),
            "visibility-cosine" => Ok(SvcFunction::VisibilityCosine),
            _ => Err(CoreError::InvalidParameter(format!(
                "unknown SVC function {s:?} (expected visibility or visibility-cosine)"
            ))),
        }
    }
}

/// Kinds of sections.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
enum Section {
    SvcOffsets = 1,
    SvcPositions = 2,
    SvcValues = 3,
    VcfOffsets = 4,
    VcfPositions = 5,
    VcfValues = 6,
    GroundOffsets = 7,
    GroundPositions = 8,
    GroundValues = 9,
}

impl Section {
    fn name(self) -> &'static str {
        match self {
            Section::SvcOffsets => "SVC offsets",
            Section::SvcPositions => "SVC positions",
            Section::SvcValues => "SVC values",
            Section::VcfOffsets => "VCF offsets",
            Section::VcfPositions => "VCF positions",
            Section::VcfValues => "VCF values",
            Section::GroundOffsets => "ground offsets",
            Section::GroundPositions => "ground positions",
            Section::GroundValues => "ground values",
        }
    }
    const ALL: [Section; 9] = [
        Section::SvcOffsets,
        Section::SvcPositions,
        Section::SvcValues,
        Section::VcfOffsets,
        Section::VcfPositions,
        Section::VcfValues,
        Section::GroundOffsets,
        Section::GroundPositions,
        Section::GroundValues,
    ];
}

/// Bytes of one section-table entry.
const ENTRY_BYTES: usize = 32;

struct Put(Vec<u8>);

impl Put {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f32(&mut self, v: f32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
}

struct Get<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Get<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], FormatError> {
        if self.at + n > self.b.len() {
            return Err(FormatError::Truncated(format!(
                "header ends at byte {} but needs {}",
                self.b.len(),
                self.at + n
            )));
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, FormatError> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, FormatError> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn u64(&mut self) -> Result<u64, FormatError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn f32(&mut self) -> Result<f32, FormatError> {
        Ok(f32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn f64(&mut self) -> Result<f64, FormatError> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
}

fn put_params(p: &mut Put, d: &DataParams) {
    p.u32(d.directions.log2_n);
    p.u32(d.ordering.code());
    p.u64(d.directions.seed);
    p.u32(d.directions.iterations);
    p.u32(0);
    p.f64(d.directions.cutoff);
    p.f64(d.directions.step);
    p.u8(d.coding.code());
    p.u8(d.svc_values.code());
    p.u8(d.vcf_values.code());
    p.u8(d.svc.measure.code());
    p.u8(d.vcf.measure.code());
    p.u8(u8::from(d.field.is_some()));
    p.u8(d.svc_function.code());
    p.u8(u8::from(d.ground.is_some()));
    p.f32(d.svc.max_error);
    p.f32(d.svc.max_solid_angle);
    p.f32(d.vcf.max_error);
    p.f32(d.vcf.max_solid_angle);
    let f = d.field.unwrap_or(FieldHeader {
        params: FieldParams::default(),
        centre: [0.0; 3],
        radius: 0.0,
    });
    p.u32(f.params.spheres);
    p.u32(f.params.grid);
    p.f32(f.params.inner);
    p.f32(f.params.outer);
    p.u32(f.params.spacing.code());
    for c in f.centre {
        p.f32(c);
    }
    p.f32(f.radius);
    p.u64(d.vertex_count);
    p.0.extend_from_slice(&d.source_hash);
    p.0.extend_from_slice(&d.vcf_hash);
    let g = d.ground.unwrap_or(GroundHeader {
        params: GroundFieldParams::default(),
        height: 0.0,
    });
    p.u32(g.params.near_rings);
    p.u32(g.params.far_rings);
    p.u32(g.params.sectors);
    p.f32(g.params.near);
    p.f32(g.height);
}

fn get_params(g: &mut Get<'_>) -> Result<DataParams, FormatError> {
    let bad = |what: &str| FormatError::Inconsistent(what.to_string());
    let log2_n = g.u32()?;
    let ordering = LeafOrdering::from_code(g.u32()?).ok_or_else(|| bad("unknown leaf ordering"))?;
    let seed = g.u64()?;
    let iterations = g.u32()?;
    let _ = g.u32()?;
    let cutoff = g.f64()?;
    let step = g.f64()?;
    let coding = CutCoding::from_code(g.u8()?).ok_or_else(|| bad("unknown cut coding"))?;
    let svc_values =
        ValueCoding::from_code(g.u8()?).ok_or_else(|| bad("unknown SVC value coding"))?;
    let vcf_values =
        ValueCoding::from_code(g.u8()?).ok_or_else(|| bad("unknown VCF value coding"))?;
    let svc_measure =
        ErrorMeasure::from_code(g.u8()?).ok_or_else(|| bad("unknown SVC error measure"))?;
    let vcf_measure =
        ErrorMeasure::from_code(g.u8()?).ok_or_else(|| bad("unknown VCF error measure"))?;
    let has_field = g.u8()?;
    let svc_function =
        SvcFunction::from_code(g.u8()?).ok_or_else(|| bad("unknown SVC function"))?;
    let has_ground = g.u8()?;
    let svc = SelectParams {
        max_error: g.f32()?,
        max_solid_angle: g.f32()?,
        measure: svc_measure,
    };
    let vcf = SelectParams {
        max_error: g.f32()?,
        max_solid_angle: g.f32()?,
        measure: vcf_measure,
    };
    let fp = FieldParams {
        spheres: g.u32()?,
        grid: g.u32()?,
        inner: g.f32()?,
        outer: g.f32()?,
        spacing: RadiusSpacing::from_code(g.u32()?).ok_or_else(|| bad("unknown radius spacing"))?,
    };
    let centre = [g.f32()?, g.f32()?, g.f32()?];
    let radius = g.f32()?;
    let vertex_count = g.u64()?;
    let source_hash: [u8; 32] = g.take(32)?.try_into().unwrap();
    let vcf_hash: [u8; 32] = g.take(32)?.try_into().unwrap();
    let gp = GroundFieldParams {
        enabled: true,
        near_rings: g.u32()?,
        far_rings: g.u32()?,
        sectors: g.u32()?,
        near: g.f32()?,
    };
    let height = g.f32()?;
    if !(crate::sphere::MIN_LOG2_N..=crate::sphere::MAX_LOG2_N).contains(&log2_n) {
        return Err(bad("direction count out of range"));
    }
    let field = match has_field {
        0 => None,
        1 => {
            let f = FieldHeader {
                params: fp,
                centre,
                radius,
            };
            f.geometry()
                .map_err(|e| FormatError::Inconsistent(format!("field: {e}")))?;
            Some(f)
        }
        _ => return Err(bad("bad field flag")),
    };
    let ground = match (has_ground, &field) {
        (0, _) => None,
        (1, Some(f)) => {
            let h = GroundHeader { params: gp, height };
            let geo = f
                .geometry()
                .map_err(|e| FormatError::Inconsistent(format!("field: {e}")))?;
            h.geometry(&geo)
                .map_err(|e| FormatError::Inconsistent(format!("ground field: {e}")))?;
            Some(h)
        }
        (1, None) => return Err(bad("a ground field without a field")),
        _ => return Err(bad("bad ground field flag")),
    };
    svc.validate()
        .and(vcf.validate())
        .map_err(|e| FormatError::Inconsistent(e.to_string()))?;
    Ok(DataParams {
        directions: RepulsionParams {
            log2_n,
            seed,
            iterations,
            cutoff,
            step,
        },
        ordering,
        coding,
        svc_values,
        vcf_values,
        svc_function,
        svc,
        vcf,
        field,
        ground,
        vertex_count,
        source_hash,
        vcf_hash,
    })
}

/// Writes a data file atomically (temporary file, then rename).
///
/// `svc` holds one cut per vertex; `vcf` one per field point, present exactly when
/// `params.field` is; `ground` one per ground-field point, present exactly when
/// `params.ground` is.
pub fn write_data_file(
    path: &Path,
    params: &DataParams,
    svc: &CutStreams,
    vcf: Option<&CutStreams>,
    ground: Option<&CutStreams>,
) -> Result<(), CoreError> {
    let io = |e: std::io::Error| CoreError::Io {
        path: path.to_path_buf(),
        source: e,
    };
    let check = |s: &CutStreams, values: ValueCoding, what: &str| -> Result<(), CoreError> {
        if s.coding != params.coding
            || s.value_coding != values
            || s.big_h != params.directions.log2_n
        {
            return Err(CoreError::InvalidParameter(format!(
                "{what} streams do not match the parameters"
            )));
        }
        Ok(())
    };
    check(svc, params.svc_values, "SVC")?;
    if svc.len() as u64 != params.vertex_count {
        return Err(CoreError::InvalidParameter("one SVC per vertex".into()));
    }
    match (vcf, &params.field) {
        (Some(v), Some(f)) => {
            check(v, params.vcf_values, "VCF")?;
            if v.len() != f.params.point_count() {
                return Err(CoreError::InvalidParameter(
                    "one VCF cut per field point".into(),
                ));
            }
        }
        (None, None) => {}
        _ => {
            return Err(CoreError::InvalidParameter(
                "VCF cuts go with a field".into(),
            ));
        }
    }
    match (ground, &params.ground, &params.field) {
        (Some(g), Some(h), Some(_)) => {
            check(g, params.vcf_values, "ground field")?;
            if g.len() != h.params.point_count() {
                return Err(CoreError::InvalidParameter(
                    "one ground-field cut per ground-field point".into(),
                ));
            }
        }
        (None, None, _) => {}
        _ => {
            return Err(CoreError::InvalidParameter(
                "ground-field cuts go with a ground field and a field".into(),
            ));
        }
    }
    let offsets_bytes = |o: &[u64]| -> Vec<u8> { o.iter().flat_map(|x| x.to_le_bytes()).collect() };
    let mut bodies: Vec<(Section, Vec<u8>)> = vec![
        (Section::SvcOffsets, offsets_bytes(&svc.offsets)),
        (Section::SvcPositions, svc.positions.clone()),
        (Section::SvcValues, svc.values.clone()),
    ];
    if let Some(v) = vcf {
        bodies.push((Section::VcfOffsets, offsets_bytes(&v.offsets)));
        bodies.push((Section::VcfPositions, v.positions.clone()));
        bodies.push((Section::VcfValues, v.values.clone()));
    }
    if let Some(g) = ground {
        bodies.push((Section::GroundOffsets, offsets_bytes(&g.offsets)));
        bodies.push((Section::GroundPositions, g.positions.clone()));
        bodies.push((Section::GroundValues, g.values.clone()));
    }
    let mut head = Put(Vec::new());
    head.0.extend_from_slice(&MAGIC);
    head.u32(VERSION);
    head.u32(0); // header size, patched below
    put_params(&mut head, params);
    head.u32(bodies.len() as u32);
    let table_at = head.0.len();
    head.0.resize(table_at + ENTRY_BYTES * bodies.len(), 0);
    let header_size = head.0.len() + 4;
    let mut at = header_size.next_multiple_of(SECTION_ALIGN);
    let mut entries = Put(Vec::new());
    for (kind, body) in &bodies {
        entries.u32(*kind as u32);
        entries.u32(0);
        entries.u64(at as u64);
        entries.u64(body.len() as u64);
        entries.u32(crc32fast::hash(body));
        entries.u32(0);
        at = (at + body.len()).next_multiple_of(SECTION_ALIGN);
    }
    head.0[table_at..table_at + entries.0.len()].copy_from_slice(&entries.0);
    head.0[12..16].copy_from_slice(&(header_size as u32).to_le_bytes());
    let crc = crc32fast::hash(&head.0);
    head.u32(crc);

    let mut tmp = temp_beside(path).map_err(io)?;
    {
        let mut w = std::io::BufWriter::with_capacity(1 << 20, tmp.as_file_mut());
        w.write_all(&head.0).map_err(io)?;
        let mut written = head.0.len();
        for (_, body) in &bodies {
            let pad = written.next_multiple_of(SECTION_ALIGN) - written;
            w.write_all(&[0u8; SECTION_ALIGN][..pad]).map_err(io)?;
            w.write_all(body).map_err(io)?;
            written += pad + body.len();
        }
        w.flush().map_err(io)?;
    }
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    make_readable(path).map_err(io)?;
    Ok(())
}

/// A temporary file in `path`'s folder, named with `path`'s extension, to be persisted
/// over `path` once complete: the one mechanism behind every atomic write of viscut
/// (a reader never sees a half-written output, and a failed write leaves none).
pub fn temp_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    tempfile::Builder::new()
        .suffix(&format!(
            ".{}",
            path.extension().and_then(|e| e.to_str()).unwrap_or("tmp")
        ))
        .tempfile_in(dir)
}

/// Writes `bytes` to `path` atomically (through [`temp_beside`], synced, then renamed),
/// with the usual permissions.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut tmp = temp_beside(path)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_data()?;
    tmp.persist(path).map_err(|e| e.error)?;
    make_readable(path)
}

/// Gives a file written through a temporary file the usual permissions (rw-r--r--):
/// temporary files are created private.
pub fn make_readable(path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o644))?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}

#[derive(Clone, Copy, Debug)]
struct Span {
    at: usize,
    len: usize,
}

#[derive(Clone, Copy, Debug)]
struct CutSet {
    offsets: Span,
    positions: Span,
    values: Span,
}

/// A data file opened by memory mapping, checked, ready for lookups.
///
/// Typical use: `DataFile::open(path, Some(&hash))?`, then [`DataFile::svc`] per vertex
/// and [`DataFile::vcf`] per field point.
///
/// The mapping assumes the file is not modified while it is open (as for every mapped
/// file); viscut itself only ever replaces data files by renaming.
#[derive(Debug)]
pub struct DataFile {
    path: PathBuf,
    map: memmap2::Mmap,
    params: DataParams,
    svc: CutSet,
    vcf: Option<CutSet>,
    ground: Option<CutSet>,
}

impl DataFile {
    /// Opens and checks a data file; with `expect_hash`, refuses data made from
    /// another mesh or other parameters.
    pub fn open(path: &Path, expect_hash: Option<&[u8; 32]>) -> Result<Self, CoreError> {
        let file = std::fs::File::open(path).map_err(|e| CoreError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        // SAFETY: the mapping is read-only and viscut never writes a data file in place
        // (it writes a new file and renames it), so the bytes stay as mapped.
        let map = unsafe { memmap2::Mmap::map(&file) }.map_err(|e| CoreError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        let fail = |kind: FormatError| CoreError::Format {
            path: path.to_path_buf(),
            kind,
        };
        let (params, svc, vcf, ground) = Self::parse(&map, expect_hash).map_err(fail)?;
        let f = Self {
            path: path.to_path_buf(),
            map,
            params,
            svc,
            vcf,
            ground,
        };
        let inconsistent =
            |what: &str, e: CoreError| fail(FormatError::Inconsistent(format!("{what}: {e}")));
        f.svc_streams()
            .validate()
            .map_err(|e| inconsistent("SVC", e))?;
        if let Some(v) = f.vcf_streams() {
            v.validate().map_err(|e| inconsistent("VCF", e))?;
        }
        if let Some(g) = f.ground_streams() {
            g.validate().map_err(|e| inconsistent("ground field", e))?;
        }
        Ok(f)
    }

    /// Reads only the header's parameters (magic, version and header checksum
    /// checked; sections not read): for finding a file among many.
    pub fn read_params(path: &Path) -> Result<DataParams, CoreError> {
        use std::io::Read;
        let fail = |kind: FormatError| CoreError::Format {
            path: path.to_path_buf(),
            kind,
        };
        let mut f = std::fs::File::open(path).map_err(|e| CoreError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        let mut head = vec![0u8; 16];
        f.read_exact(&mut head)
            .map_err(|_| fail(FormatError::Truncated("shorter than any header".into())))?;
        if head[..8] != MAGIC {
            return Err(fail(FormatError::BadMagic));
        }
        let version = u32::from_le_bytes(head[8..12].try_into().unwrap());
        if version != VERSION {
            return Err(fail(FormatError::WrongVersion {
                found: version,
                expected: VERSION,
            }));
        }
        let size = u32::from_le_bytes(head[12..16].try_into().unwrap()) as usize;
        if !(20..=1 << 20).contains(&size) {
            return Err(fail(FormatError::Inconsistent("header size".into())));
        }
        head.resize(size, 0);
        f.read_exact(&mut head[16..])
            .map_err(|_| fail(FormatError::Truncated("header".into())))?;
        let stored = u32::from_le_bytes(head[size - 4..].try_into().unwrap());
        let found = crc32fast::hash(&head[..size - 4]);
        if stored != found {
            return Err(fail(FormatError::Corrupted {
                section: "header",
                found,
                expected: stored,
            }));
        }
        get_params(&mut Get {
            b: &head[..size - 4],
            at: 16,
        })
        .map_err(fail)
    }

    fn parse(
        b: &[u8],
        expect_hash: Option<&[u8; 32]>,
    ) -> Result<(DataParams, CutSet, Option<CutSet>, Option<CutSet>), FormatError> {
        if b.len() < 16 {
            return Err(if b.len() >= 8 && b[..8] != MAGIC {
                FormatError::BadMagic
            } else {
                FormatError::Truncated(format!("{} bytes is shorter than any header", b.len()))
            });
        }
        if b[..8] != MAGIC {
            return Err(FormatError::BadMagic);
        }
        let mut g = Get { b, at: 8 };
        let version = g.u32()?;
        if version != VERSION {
            return Err(FormatError::WrongVersion {
                found: version,
                expected: VERSION,
            });
        }
        let header_size = g.u32()? as usize;
        if header_size > b.len() {
            return Err(FormatError::Truncated(format!(
                "header of {header_size} bytes but the file has {}",
                b.len()
            )));
        }
        if header_size < 20 {
            return Err(FormatError::Inconsistent("header too small".into()));
        }
        let stored = u32::from_le_bytes(b[header_size - 4..header_size].try_into().unwrap());
        let found = crc32fast::hash(&b[..header_size - 4]);
        if stored != found {
            return Err(FormatError::Corrupted {
                section: "header",
                found,
                expected: stored,
            });
        }
        let mut g = Get {
            b: &b[..header_size - 4],
            at: 16,
        };
        let params = get_params(&mut g)?;
        let count = g.u32()? as usize;
        if count > Section::ALL.len() {
            return Err(FormatError::Inconsistent(format!("{count} sections")));
        }
        let mut spans: [Option<Span>; 10] = [None; 10];
        for _ in 0..count {
            let kind = g.u32()?;
            let _ = g.u32()?;
            let at = g.u64()?;
            let len = g.u64()?;
            let crc = g.u32()?;
            let _ = g.u32()?;
            let sec = Section::ALL
                .iter()
                .copied()
                .find(|s| *s as u32 == kind)
                .ok_or_else(|| FormatError::Inconsistent(format!("unknown section kind {kind}")))?;
            let end = at
                .checked_add(len)
                .filter(|e| *e <= b.len() as u64)
                .ok_or_else(|| {
                    FormatError::Truncated(format!(
                        "section {} ends at byte {} but the file has {}",
                        sec.name(),
                        at.saturating_add(len),
                        b.len()
                    ))
                })?;
            let (at, end) = (at as usize, end as usize);
            if at < header_size {
                return Err(FormatError::Inconsistent(format!(
                    "section {} overlaps the header",
                    sec.name()
                )));
            }
            let found = crc32fast::hash(&b[at..end]);
            if found != crc {
                return Err(FormatError::Corrupted {
                    section: sec.name(),
                    found,
                    expected: crc,
                });
            }
            if spans[kind as usize]
                .replace(Span { at, len: end - at })
                .is_some()
            {
                return Err(FormatError::Inconsistent(format!(
                    "section {} appears twice",
                    sec.name()
                )));
            }
        }
        if let Some(h) = expect_hash
            && *h != params.source_hash
        {
            return Err(FormatError::Stale("source hash differs".into()));
        }
        let set = |a: Section, p: Section, v: Section| -> Result<Option<CutSet>, FormatError> {
            match (spans[a as usize], spans[p as usize], spans[v as usize]) {
                (Some(offsets), Some(positions), Some(values)) => Ok(Some(CutSet {
                    offsets,
                    positions,
                    values,
                })),
                (None, None, None) => Ok(None),
                _ => Err(FormatError::Inconsistent(format!(
                    "{} without its other sections",
                    a.name()
                ))),
            }
        };
        let svc = set(
            Section::SvcOffsets,
            Section::SvcPositions,
            Section::SvcValues,
        )?
        .ok_or_else(|| FormatError::Inconsistent("no SVC sections".into()))?;
        let vcf = set(
            Section::VcfOffsets,
            Section::VcfPositions,
            Section::VcfValues,
        )?;
        if svc.offsets.len != 8 * (params.vertex_count as usize + 1) {
            return Err(FormatError::Inconsistent(format!(
                "{} vertices need {} offset bytes, found {}",
                params.vertex_count,
                8 * (params.vertex_count + 1),
                svc.offsets.len
            )));
        }
        match (&vcf, &params.field) {
            (Some(v), Some(f)) => {
                if v.offsets.len != 8 * (f.params.point_count() + 1) {
                    return Err(FormatError::Inconsistent(
                        "VCF offsets do not match the field".into(),
                    ));
                }
            }
            (None, None) => {}
            _ => {
                return Err(FormatError::Inconsistent(
                    "VCF sections and field header disagree".into(),
                ));
            }
        }
        let ground = set(
            Section::GroundOffsets,
            Section::GroundPositions,
            Section::GroundValues,
        )?;
        match (&ground, &params.ground) {
            (Some(g), Some(h)) => {
                if g.offsets.len != 8 * (h.params.point_count() + 1) {
                    return Err(FormatError::Inconsistent(
                        "ground-field offsets do not match the ground field".into(),
                    ));
                }
            }
            (None, None) => {}
            _ => {
                return Err(FormatError::Inconsistent(
                    "ground-field sections and header disagree".into(),
                ));
            }
        }
        Ok((params, svc, vcf, ground))
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The parameters recorded in the header.
    pub fn params(&self) -> &DataParams {
        &self.params
    }

    /// Height of the direction tree.
    pub fn big_h(&self) -> u32 {
        self.params.directions.log2_n
    }

    fn streams(&self, set: &CutSet, values: ValueCoding) -> CutStreamsRef<'_> {
        let s = |sp: Span| &self.map[sp.at..sp.at + sp.len];
        CutStreamsRef {
            big_h: self.big_h(),
            coding: self.params.coding,
            value_coding: values,
            positions: s(set.positions),
            values: s(set.values),
            offsets: OffsetsRef::Bytes(s(set.offsets)),
        }
    }

    /// The SVCs, one per vertex.
    pub fn svc_streams(&self) -> CutStreamsRef<'_> {
        self.streams(&self.svc, self.params.svc_values)
    }

    /// The VCF cuts, one per field point.
    pub fn vcf_streams(&self) -> Option<CutStreamsRef<'_>> {
        self.vcf
            .as_ref()
            .map(|v| self.streams(v, self.params.vcf_values))
    }

    /// The ground-field cuts, one per ground-field point.
    pub fn ground_streams(&self) -> Option<CutStreamsRef<'_>> {
        self.ground
            .as_ref()
            .map(|g| self.streams(g, self.params.vcf_values))
    }

    /// All cuts re-encoded: SVCs, VCF cuts and ground-field cuts (for `viscut convert`
    /// and the benchmark's baseline data), with the parameters they go with.
    pub fn reencode(
        &self,
        coding: CutCoding,
        svc_values: ValueCoding,
        vcf_values: ValueCoding,
    ) -> Result<ReencodedData, CoreError> {
        let mut params = self.params.clone();
        params.coding = coding;
        params.svc_values = svc_values;
        params.vcf_values = vcf_values;
        Ok(ReencodedData {
            params,
            svc: self.svc_streams().reencode(coding, svc_values)?,
            vcf: self
                .vcf_streams()
                .map(|v| v.reencode(coding, vcf_values))
                .transpose()?,
            ground: self
                .ground_streams()
                .map(|g| g.reencode(coding, vcf_values))
                .transpose()?,
        })
    }

    /// SVC of vertex i.
    pub fn svc(&self, i: usize) -> AnyCutRef<'_> {
        self.svc_streams().cut(i)
    }

    /// Total bytes of the file.
    pub fn file_bytes(&self) -> usize {
        self.map.len()
    }

    /// Size figures of every set of cuts in both codings.
    pub fn stats(&self) -> DataStats {
        let big_h = self.big_h();
        let sec = |s: CutStreamsRef<'_>, values: ValueCoding| {
            let mut sizes: Vec<u32> = (0..s.len()).map(|i| s.cut_len(i) as u32).collect();
            sizes.sort_unstable();
            let nodes = s.nodes();
            SectionStats::new(
                &sizes,
                |c, v| section_bytes(c, v, big_h, s.len(), nodes),
                values,
            )
        };
        DataStats {
            svc: sec(self.svc_streams(), self.params.svc_values),
            vcf: self.vcf_streams().map(|v| sec(v, self.params.vcf_values)),
            ground: self
                .ground_streams()
                .map(|g| sec(g, self.params.vcf_values)),
        }
    }
}

/// Cut-size statistics and byte counts of one set of cuts.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SectionStats {
    /// Number of cuts.
    pub cuts: usize,
    /// Nodes in all.
    pub nodes: usize,
    /// Smallest cut.
    pub min: u32,
    /// Median cut.
    pub median: u32,
    /// Mean nodes per cut.
    pub mean: f64,
    /// 95th percentile.
    pub p95: u32,
    /// Largest cut.
    pub max: u32,
    /// Histogram over power-of-two buckets: `histogram[b]` counts cuts of 2^b ..
    /// 2^(b+1) − 1 nodes.
    pub histogram: Vec<usize>,
    /// Histogram over 10 equal buckets from `min` to `max`: bucket b counts cuts of
    /// `min + b·w` .. `min + (b+1)·w − 1` nodes, w = [`SectionStats::linear_width`].
    pub linear_histogram: Vec<usize>,
    /// Bytes height-coded with the stored value coding.
    pub height_bytes: usize,
    /// Bytes index-coded with the stored value coding.
    pub index_bytes: usize,
    /// Bytes index-coded with f32 values: the baseline of [2] + [6].
    pub baseline_bytes: usize,
}

impl SectionStats {
    fn bucket_width(min: u32, max: u32) -> u32 {
        (max - min) / 10 + 1
    }

    /// Width in nodes of the buckets of [`SectionStats::linear_histogram`].
    pub fn linear_width(&self) -> u32 {
        Self::bucket_width(self.min, self.max)
    }

    fn new(
        sorted: &[u32],
        bytes: impl Fn(CutCoding, ValueCoding) -> usize,
        values: ValueCoding,
    ) -> Self {
        let cuts = sorted.len();
        let pick = |q: f64| {
            sorted
                .get(((cuts as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(0)
        };
        let nodes: usize = sorted.iter().map(|&s| s as usize).sum();
        let mut histogram = vec![0usize; 18];
        for &s in sorted {
            histogram[(31 - s.max(1).leading_zeros()) as usize] += 1;
        }
        while histogram.len() > 1 && *histogram.last().unwrap() == 0 {
            histogram.pop();
        }
        let (lo, hi) = (
            sorted.first().copied().unwrap_or(0),
            sorted.last().copied().unwrap_or(0),
        );
        let width = Self::bucket_width(lo, hi);
        let mut linear_histogram = vec![0usize; 10];
        for &s in sorted {
            linear_histogram[((s - lo) / width) as usize] += 1;
        }
        Self {
            linear_histogram,
            cuts,
            nodes,
            min: lo,
            median: pick(0.5),
            mean: if cuts > 0 {
                nodes as f64 / cuts as f64
            } else {
                0.0
            },
            p95: pick(0.95),
            max: hi,
            histogram,
            height_bytes: bytes(CutCoding::Height, values),
            index_bytes: bytes(CutCoding::Index, values),
            baseline_bytes: bytes(CutCoding::Index, ValueCoding::F32),
        }
    }
}

/// Size figures of a data file.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DataStats {
    /// The SVCs.
    pub svc: SectionStats,
    /// The VCF cuts, if any.
    pub vcf: Option<SectionStats>,
    /// The ground-field cuts, if any.
    pub ground: Option<SectionStats>,
}

impl DataStats {
    fn sets(&self) -> impl Iterator<Item = &SectionStats> {
        std::iter::once(&self.svc)
            .chain(self.vcf.as_ref())
            .chain(self.ground.as_ref())
    }

    /// Bytes of all cuts height-coded.
    pub fn height_bytes(&self) -> usize {
        self.sets().map(|s| s.height_bytes).sum()
    }

    /// Bytes of all cuts in the baseline's coding (index-coded, f32 values).
    pub fn baseline_bytes(&self) -> usize {
        self.sets().map(|s| s.baseline_bytes).sum()
    }
}

/// A data file's cuts re-encoded ([`DataFile::reencode`]), ready for
/// [`write_data_file`].
#[derive(Clone, Debug)]
pub struct ReencodedData {
    /// The parameters, with the new codings.
    pub params: DataParams,
    /// SVCs.
    pub svc: CutStreams,
    /// VCF cuts.
    pub vcf: Option<CutStreams>,
    /// Ground-field cuts.
    pub ground: Option<CutStreams>,
}

impl ReencodedData {
    /// Writes them to `path` (atomically).
    pub fn write(&self, path: &Path) -> Result<(), CoreError> {
        write_data_file(
            path,
            &self.params,
            &self.svc,
            self.vcf.as_ref(),
            self.ground.as_ref(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cut::Cut;

    fn sample(coding: CutCoding) -> (DataParams, CutStreams, CutStreams) {
        let field = FieldParams {
            spheres: 2,
            grid: 1,
            ..Default::default()
        };
        let params = DataParams {
            directions: RepulsionParams::with_log2_n(6),
            ordering: LeafOrdering::MedianSplit,
            coding,
            svc_values: ValueCoding::U8,
            vcf_values: ValueCoding::Bit,
            svc_function: SvcFunction::VisibilityCosine,
            svc: SelectParams {
                max_error: 0.05,
                max_solid_angle: 0.5,
                measure: ErrorMeasure::MeanAbsolute,
            },
            vcf: SelectParams {
                max_error: 0.0,
                max_solid_angle: f32::INFINITY,
                measure: ErrorMeasure::MeanAbsolute,
            },
            field: Some(FieldHeader {
                params: field,
                centre: [0.0, 1.0, 0.0],
                radius: 1.0,
            }),
            ground: None,
            vertex_count: 3,
            source_hash: [7; 32],
            vcf_hash: [9; 32],
        };
        let a = Cut::from_parts(6, vec![5, 4, 3, 3], vec![0.0, 0.5, 1.0, 0.2]).unwrap();
        let b = Cut::root(6, 0.7);
        let svc = CutStreams::pack(6, coding, ValueCoding::U8, [&a, &b, &a]);
        let vcf_cuts: Vec<Cut> = (0..12)
            .map(|i| {
                if i % 2 == 0 {
                    Cut::root(6, 1.0)
                } else {
                    Cut::from_parts(6, vec![5, 5], vec![0.0, 1.0]).unwrap()
                }
            })
            .collect();
        let vcf = CutStreams::pack(6, coding, ValueCoding::Bit, &vcf_cuts);
        (params, svc, vcf)
    }

    #[test]
    fn round_trip_both_codings() {
        let dir = tempfile::tempdir().unwrap();
        for coding in [CutCoding::Height, CutCoding::Index] {
            let (params, svc, vcf) = sample(coding);
            let path = dir.path().join("a.vcut");
            write_data_file(&path, &params, &svc, Some(&vcf), None).unwrap();
            let f = DataFile::open(&path, Some(&[7; 32])).unwrap();
            assert_eq!(f.params(), &params);
            assert_eq!(
                f.svc(0).to_cut(6).unwrap(),
                svc.view().cut(0).to_cut(6).unwrap()
            );
            assert_eq!(f.vcf_streams().unwrap().len(), 12);
            let st = f.stats();
            assert_eq!(st.svc.nodes, 9);
            assert_eq!(st.svc.height_bytes, 5 + 9 + 32);
            assert_eq!(st.svc.baseline_bytes, 18 + 36 + 32);
        }
    }

    #[test]
    fn round_trip_with_a_ground_field() {
        let dir = tempfile::tempdir().unwrap();
        let (mut params, svc, vcf) = sample(CutCoding::Height);
        let gp = GroundFieldParams {
            near_rings: 2,
            far_rings: 1,
            sectors: 3,
            ..Default::default()
        };
        params.ground = Some(GroundHeader {
            params: gp,
            height: 0.25,
        });
        let cuts: Vec<Cut> = (0..9)
            .map(|i| Cut::from_parts(6, vec![5, 5], vec![(i % 2) as f32, 1.0]).unwrap())
            .collect();
        let ground = CutStreams::pack(6, CutCoding::Height, ValueCoding::Bit, &cuts);
        let path = dir.path().join("g.vcut");
        // The ground cuts must come with the header and match its point count.
        assert!(write_data_file(&path, &params, &svc, Some(&vcf), None).is_err());
        let short = CutStreams::pack(6, CutCoding::Height, ValueCoding::Bit, &cuts[..8]);
        assert!(write_data_file(&path, &params, &svc, Some(&vcf), Some(&short)).is_err());
        write_data_file(&path, &params, &svc, Some(&vcf), Some(&ground)).unwrap();
        let f = DataFile::open(&path, Some(&[7; 32])).unwrap();
        assert_eq!(f.params(), &params);
        let g = f.ground_streams().unwrap();
        assert_eq!(g.len(), 9);
        for (i, c) in cuts.iter().enumerate() {
            assert_eq!(&g.cut(i).to_cut(6).unwrap(), c);
        }
        assert_eq!(f.stats().ground.unwrap().nodes, 18);
        // The ground sections are checked like the others: the file's last byte is the
        // ground values'.
        let mut bytes = std::fs::read(&path).unwrap();
        *bytes.last_mut().unwrap() ^= 0x01;
        let bad = dir.path().join("bad.vcut");
        std::fs::write(&bad, &bytes).unwrap();
        assert!(matches!(
            expect_err(&bad, None),
            FormatError::Corrupted {
                section: "ground values",
                ..
            }
        ));
        // Re-encoded to the baseline's coding and back, nothing changes.
        let r = f
            .reencode(CutCoding::Index, ValueCoding::F32, ValueCoding::F32)
            .unwrap();
        let p2 = dir.path().join("g2.vcut");
        r.write(&p2).unwrap();
        let f2 = DataFile::open(&p2, Some(&[7; 32])).unwrap();
        assert_eq!(f2.params().ground, params.ground);
        assert_eq!(
            f2.ground_streams().unwrap().cut(3).to_cut(6).unwrap(),
            cuts[3]
        );
    }

    fn expect_err(path: &Path, hash: Option<&[u8; 32]>) -> FormatError {
        match DataFile::open(path, hash) {
            Err(CoreError::Format { kind, .. }) => kind,
            other => panic!("expected a format error, got {other:?}"),
        }
    }

    #[test]
    fn refuses_every_kind_of_bad_file() {
        let dir = tempfile::tempdir().unwrap();
        let (params, svc, vcf) = sample(CutCoding::Height);
        let path = dir.path().join("a.vcut");
        write_data_file(&path, &params, &svc, Some(&vcf), None).unwrap();
        let good = std::fs::read(&path).unwrap();
        let bad = dir.path().join("b.vcut");

        // Stale.
        assert!(matches!(
            expect_err(&path, Some(&[8; 32])),
            FormatError::Stale(_)
        ));
        // Not ours.
        std::fs::write(&bad, b"P6\n3 3\n255\n....................").unwrap();
        assert_eq!(expect_err(&bad, None), FormatError::BadMagic);
        // Wrong version.
        let mut v = good.clone();
        v[8] = 9;
        std::fs::write(&bad, &v).unwrap();
        assert!(matches!(
            expect_err(&bad, None),
            FormatError::WrongVersion { found: 9, .. }
        ));
        // Truncated at every length.
        for cut in [0, 5, 12, 40, good.len() / 2, good.len() - 1] {
            std::fs::write(&bad, &good[..cut]).unwrap();
            let e = expect_err(&bad, None);
            assert!(
                matches!(e, FormatError::Truncated(_) | FormatError::Corrupted { .. }),
                "cut at {cut}: {e:?}"
            );
        }
        // A flipped bit anywhere is caught.
        for at in (16..good.len()).step_by(7) {
            let mut c = good.clone();
            c[at] ^= 0x10;
            std::fs::write(&bad, &c).unwrap();
            if let Ok(f) = DataFile::open(&bad, None) {
                // Only padding bytes may change without notice.
                assert_eq!(f.svc_streams().nodes(), 9, "flip at {at} went unnoticed");
                let raw = &c[at];
                let _ = raw;
                assert!(good[at] == 0, "flip at {at} (non-padding) went unnoticed");
            }
        }
    }

    #[test]
    fn refuses_cuts_that_do_not_tile() {
        let dir = tempfile::tempdir().unwrap();
        let (params, mut svc, vcf) = sample(CutCoding::Height);
        // Heights of cut 0: 5, 4, 3, 3 → make the second 5 (overlaps the end).
        svc.positions[0] = 5 | (5 << 4);
        let path = dir.path().join("a.vcut");
        write_data_file(&path, &params, &svc, Some(&vcf), None).unwrap();
        assert!(matches!(
            expect_err(&path, None),
            FormatError::Inconsistent(_)
        ));
    }
}
