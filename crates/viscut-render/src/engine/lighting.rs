//! The lighting at run time (`../shared/design/METHOD.md`, "Rendering", step 1): the
//! environment map, its projection onto the N directions as a light tree (a leaf holds
//! the lighting integrated over its direction's solid angle, a parent the sum of its two
//! children), scaled by the intensity and rebuilt when the map or its rotation changes.
//!
//! A vertex merged in a frame F turned by φ about +Y (`super::frame`) is shaded with the
//! light tree of F: L_F(ω) = L(R_y(φ) ω), which is the map projected at the environment's
//! rotation minus φ (both rounded to whole sub-texel columns by the projector). These
//! trees are made when a frame is first shaded in and dropped when no vertex is in it.

use std::sync::Arc;
use std::time::Instant;

use glam::{Quat, Vec3};
use viscut_core::light::{EnvMap, EnvProjector, LightTree, NodeRecords};
use viscut_core::rotate::yaw_of;
use viscut_core::tree::DirectionTree;

use super::shade::NodeDirections;
use crate::RenderError;

/// The environment lighting at run time.
#[derive(Debug, Clone)]
pub struct Environment {
    /// The map.
    pub map: Arc<EnvMap>,
    /// Its projection onto the directions.
    pub projector: Arc<EnvProjector>,
    /// Rotation about +Y, radians.
    pub rotation: f32,
    /// Radiance scale.
    pub intensity: f32,
    /// Whether the background shows the map.
    pub background: bool,
    /// A name for messages.
    pub name: String,
}

/// The environment, its light tree, and which node directions shading uses.
pub(super) struct Lighting {
    /// The environment.
    pub env: Environment,
    /// Its light tree (rotated and scaled).
    pub light: LightTree,
    /// Which direction of a node shading uses.
    pub node_directions: NodeDirections,
    /// The light tree's nodes with the directions shading uses, interleaved for the
    /// shading kernel, and the choice of directions they were built for (`None`: not
    /// built for the current light tree).
    records: (NodeRecords, Option<NodeDirections>),
    /// The light trees of the other frames vertices are shaded in, with their records.
    turned: Vec<TurnedLight>,
}

/// The light of a frame turned about +Y.
struct TurnedLight {
    frame: Quat,
    light: LightTree,
    records: NodeRecords,
}

/// The light a vertex in one frame is shaded with.
pub(super) struct FrameLight<'a> {
    /// The light tree.
    pub light: &'a LightTree,
    /// The node directions shading uses.
    pub dirs: &'a [Vec3],
    /// The shading records.
    pub records: &'a NodeRecords,
}

impl Lighting {
    /// `env` projected, with the default node directions.
    pub(super) fn new(env: Environment) -> Result<Self, RenderError> {
        let light = project(&env, env.rotation)?;
        Ok(Self {
            env,
            light,
            node_directions: NodeDirections::default(),
            records: (NodeRecords::default(), None),
            turned: Vec::new(),
        })
    }

    /// The node directions shading uses: `tree`'s mean directions or the light tree's
    /// light-weighted ones.
    pub(super) fn node_dirs<'a>(&'a self, tree: &'a DirectionTree) -> &'a [glam::Vec3] {
        match self.node_directions {
            NodeDirections::Mean => tree.node_dirs(),
            NodeDirections::LightWeighted => self.light.dirs(),
        }
    }

    /// Builds the shading records if the light tree or the choice of directions changed
    /// since they were built (about a millisecond at N = 2^15).
    pub(super) fn update_records(&mut self, tree: &DirectionTree) {
        if self.records.1 != Some(self.node_directions) {
            // The turned frames' records were made for the old choice too.
            self.turned.clear();
            self.records = (
                NodeRecords::new(&self.light, self.node_dirs(tree)),
                Some(self.node_directions),
            );
        }
    }

    /// The records [`Lighting::update_records`] built.
    pub(super) fn records(&self) -> &NodeRecords {
        debug_assert_eq!(self.records.1, Some(self.node_directions));
        &self.records.0
    }

    /// Projects the environment again; returns the seconds it took.
    pub(super) fn relight(&mut self) -> Result<f64, RenderError> {
        let t = Instant::now();
        self.light = project(&self.env, self.env.rotation)?;
        self.records.1 = None;
        self.turned.clear();
        Ok(t.elapsed().as_secs_f64())
    }

    /// Makes the light of every frame in `frames.0` that has none, and drops those of
    /// frames not in `frames.1` (the frames of every cached cut); returns the seconds it
    /// took. (A projection that fails — it
    /// cannot, once the world frame's succeeded with the same map — would leave the
    /// frame the world's light.)
    pub(super) fn prepare_frames(
        &mut self,
        tree: &DirectionTree,
        frames: (&[Quat], &[Quat]),
    ) -> f64 {
        let (frames, kept) = frames;
        let t = Instant::now();
        self.update_records(tree);
        self.turned.retain(|l| kept.contains(&l.frame));
        for &f in frames {
            if f == Quat::IDENTITY || self.turned.iter().any(|l| l.frame == f) {
                continue;
            }
            let phi = yaw_of(f).unwrap_or(0.0);
            let light =
                project(&self.env, self.env.rotation - phi).unwrap_or_else(|_| self.light.clone());
            let dirs = match self.node_directions {
                NodeDirections::Mean => tree.node_dirs(),
                NodeDirections::LightWeighted => light.dirs(),
            };
            let records = NodeRecords::new(&light, dirs);
            self.turned.push(TurnedLight {
                frame: f,
                light,
                records,
            });
        }
        t.elapsed().as_secs_f64()
    }

    /// The light of frame `f` ([`Lighting::prepare_frames`] made it).
    pub(super) fn frame_light<'a>(&'a self, tree: &'a DirectionTree, f: Quat) -> FrameLight<'a> {
        if f == Quat::IDENTITY {
            return FrameLight {
                light: &self.light,
                dirs: self.node_dirs(tree),
                records: self.records(),
            };
        }
        let l = self
            .turned
            .iter()
            .find(|l| l.frame == f)
            .expect("the frame's light was prepared");
        let dirs = match self.node_directions {
            NodeDirections::Mean => tree.node_dirs(),
            NodeDirections::LightWeighted => l.light.dirs(),
        };
        FrameLight {
            light: &l.light,
            dirs,
            records: &l.records,
        }
    }

    /// Replaces the map (a new projector if the size differs); the light tree is not yet
    /// rebuilt ([`Lighting::relight`]).
    pub(super) fn replace_map(
        &mut self,
        tree: &DirectionTree,
        map: Arc<EnvMap>,
        name: String,
    ) -> Result<(), RenderError> {
        if map.width() != self.env.map.width() || map.height() != self.env.map.height() {
            self.env.projector = Arc::new(EnvProjector::new(
                tree,
                map.width(),
                map.height(),
                EnvProjector::DEFAULT_SUBSAMPLES,
            )?);
        }
        self.env.map = map;
        self.env.name = name;
        Ok(())
    }
}

/// The light tree of an environment: its map projected at `rotation`, times its
/// intensity.
fn project(env: &Environment, rotation: f32) -> Result<LightTree, RenderError> {
    let mut lt = env.projector.project(&env.map, rotation)?;
    lt.scale(env.intensity);
    Ok(lt)
}
