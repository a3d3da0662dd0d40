//! The lighting at run time (`../shared/design/METHOD.md`, "Rendering", step 1): the
//! environment map, its projection onto the N directions as a light tree (a leaf holds
//! the lighting integrated over its direction's solid angle, a parent the sum of its two
//! children), scaled by the intensity and rebuilt when the map or its rotation changes.

use std::sync::Arc;
use std::time::Instant;

use viscut_core::light::{EnvMap, EnvProjector, LightTree, NodeRecords};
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
}

impl Lighting {
    /// `env` projected, with the default node directions.
    pub(super) fn new(env: Environment) -> Result<Self, RenderError> {
        let light = project(&env)?;
        Ok(Self {
            env,
            light,
            node_directions: NodeDirections::default(),
            records: (NodeRecords::default(), None),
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
        self.light = project(&self.env)?;
        self.records.1 = None;
        Ok(t.elapsed().as_secs_f64())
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

/// The light tree of an environment: its map projected at its rotation, times its
/// intensity.
fn project(env: &Environment) -> Result<LightTree, RenderError> {
    let mut lt = env.projector.project(&env.map, env.rotation)?;
    lt.scale(env.intensity);
    Ok(lt)
}
