//! The data folder: where a scene's data files (`.vcut`, see
//! `../shared/design/METHOD.md`, "Data files") are found, or precomputed when missing
//! or stale. A file is named after its source, the first bytes of the source hash and
//! the cut coding, so that instances of one mesh share a file and a changed mesh or
//! parameter gets a new one. (The scene key and the flag that name the folder are
//! called `cache`, as they always were.)

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use viscut_core::format::DataFile;
use viscut_core::tree::DirectionTree;
use viscut_mesh::Mesh;
use viscut_precompute::estimate::ResourceCheck;
use viscut_precompute::{
    PrecomputeParams, PrecomputeReport, Precomputer, find_vcf_donor, source_hash, vcf_hash,
};
use viscut_render::RenderError;
use viscut_render::engine::MergeMethod;
use viscut_trace::Backend;

use crate::BuildError;

fn sanitise(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// How a scene is turned into an engine.
#[derive(Clone, Debug)]
pub struct BuildOptions {
    /// Ray tracing back end for precomputation.
    pub backend: Backend,
    /// Progress bars on standard error.
    pub progress: bool,
    /// The merge traversal (its coding decides which data files are used).
    pub method: MergeMethod,
    /// Recompute data even when a current file exists.
    pub force: bool,
    /// What a precomputation's estimated memory and disk are checked against
    /// ([`viscut_precompute::estimate`]).
    pub resources: ResourceCheck,
    /// Whether ground-field lookups keep to one side of each object's footprint on the
    /// plane (`viscut_core::field::Footprint`; run time only, not part of the data).
    pub footprints: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            backend: Backend::best(),
            progress: false,
            method: MergeMethod::Counter,
            force: false,
            resources: ResourceCheck::Machine,
            footprints: true,
        }
    }
}

/// The data file path of a mesh in a data folder: `{source}-{hash}-{coding}.vcut`.
///
/// Every part of the name comes from an explicit, stable name ([`crate::object::Primitive::name`]
/// or the mesh file's stem, `CutCoding::name`), never from `{:?}` of an enum, so renaming
/// a variant does not orphan users' data files.
pub fn data_path(data_dir: &Path, name: &str, mesh: &Mesh, params: &PrecomputeParams) -> PathBuf {
    let h = source_hash(mesh, params);
    let hex: String = h[..8].iter().map(|b| format!("{b:02x}")).collect();
    data_dir.join(format!(
        "{}-{hex}-{}.vcut",
        sanitise(name),
        params.coding.name()
    ))
}

/// A mesh to find the data file of.
pub struct DataRequest<'a> {
    /// The object's name (for progress messages).
    pub object: &'a str,
    /// The name of its source (mesh file stem or primitive), which names the file.
    pub source: &'a str,
    /// The geometry in its frame.
    pub mesh: &'a Mesh,
    /// The parameters of its data.
    pub params: &'a PrecomputeParams,
}

/// The data files of one build: each opened once, precomputed first where missing or
/// stale.
pub struct DataFiles<'a> {
    dir: PathBuf,
    opts: &'a BuildOptions,
    tree: &'a DirectionTree,
    open: HashMap<PathBuf, Arc<DataFile>>,
    /// Data files used, with whether each was computed now.
    pub used: Vec<(PathBuf, bool)>,
    /// Precomputation reports of the files computed now.
    pub precomputed: Vec<PrecomputeReport>,
}

impl<'a> DataFiles<'a> {
    /// The options they are built with.
    pub fn options(&self) -> &BuildOptions {
        self.opts
    }

    /// The data files in `dir`, precomputed (when needed) as `opts` says on `tree`.
    pub fn new(dir: PathBuf, opts: &'a BuildOptions, tree: &'a DirectionTree) -> Self {
        Self {
            dir,
            opts,
            tree,
            open: HashMap::new(),
            used: Vec::new(),
            precomputed: Vec::new(),
        }
    }

    /// The current data file of a mesh, precomputed now if there is none.
    pub fn get(&mut self, r: &DataRequest) -> Result<Arc<DataFile>, BuildError> {
        let path = data_path(&self.dir, r.source, r.mesh, r.params);
        if let Some(d) = self.open.get(&path) {
            return Ok(d.clone());
        }
        let hash = source_hash(r.mesh, r.params);
        let current = !self.opts.force && DataFile::open(&path, Some(&hash)).is_ok();
        if !current {
            self.precompute(r, &path)?;
        }
        self.used.push((path.clone(), !current));
        let d = Arc::new(DataFile::open(&path, Some(&hash))?);
        self.open.insert(path.clone(), d.clone());
        Ok(d)
    }

    /// Precomputes the data file at `path`, taking VCF cuts over from a file of the
    /// same geometry where there is one (unless forced).
    fn precompute(&mut self, r: &DataRequest, path: &Path) -> Result<(), BuildError> {
        let opts = self.opts;
        std::fs::create_dir_all(&self.dir).map_err(|e| RenderError::Io {
            path: self.dir.clone(),
            source: e,
        })?;
        if opts.progress {
            eprintln!(
                "precomputing {} ({} vertices) into {}",
                r.object,
                r.mesh.positions.len(),
                path.display()
            );
        }
        let donor = if opts.force {
            None
        } else {
            find_vcf_donor(&self.dir, &vcf_hash(r.mesh, r.params), path)
        };
        let mut job = Precomputer::new(r.mesh, r.params);
        job.backend = opts.backend;
        job.progress = opts.progress;
        job.tree = Some(self.tree);
        job.vcf_donor = donor.as_ref();
        job.resources = opts.resources;
        if let (Some(d), true) = (&donor, opts.progress) {
            eprintln!("  taking the VCF cuts over from {}", d.path().display());
        }
        self.precomputed.push(job.run(path)?);
        Ok(())
    }
}
