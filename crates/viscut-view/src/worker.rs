//! The engine on its own thread, so the interface never waits for it.
//!
//! The interface sends [`Command`]s; the worker builds the engine (precomputing what is
//! missing), then loops: block for a command, take every other command already queued,
//! apply them all, update once, publish the colours. A drag that sends a move every frame
//! therefore costs one update per update's duration, not one per frame: moves that were
//! overtaken while the engine was busy are folded into the next update (only the stale
//! sets of all of them are merged, at the latest positions), and the interface keeps
//! showing the last complete result until the new one is ready.
//!
//! While the pointer drags an object the interface sends [`Command::Drag`]: the engine
//! merges a preview (each field lookup's nearest sample point alone), fast enough to
//! keep the shadows with the object; [`Command::Release`] merges every preview cut
//! exactly. Each result says whether it is exact.
//!
//! What an update redoes follows `../shared/design/METHOD.md`, "Rendering": a move
//! re-merges the cuts of the vertices it touches (step 2), while BRDF, view and lighting
//! edits redo only the vertex colours from the merged cuts kept (step 3; a new map or a
//! rotation also rebuilds the light tree, step 1).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::thread::JoinHandle;

use glam::{Quat, Vec3};
use viscut_core::brdf::Brdf;
use viscut_core::light::EnvMap;
use viscut_mesh::Mesh;
use viscut_render::camera::Camera;
use viscut_render::engine::{Engine, Fidelity, UpdateTimes};
use viscut_render::envmap::load_envmap;
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::scene::Scene;

use crate::message::Message;

/// What the interface asks of the engine.
#[derive(Clone, Debug)]
pub enum Command {
    /// Move object i to a translation, exactly.
    Move(usize, Vec3),
    /// Move object i to a translation while the pointer drags it: a preview
    /// ([`Fidelity::Preview`]) until [`Command::Release`].
    Drag(usize, Vec3),
    /// The drag ended: every preview cut is merged exactly.
    Release,
    /// Turn object i to a rotation, exactly.
    Turn(usize, Quat),
    /// Turn object i while the pointer drags it (Shift-drag): a preview until
    /// [`Command::Release`].
    TurnDrag(usize, Quat),
    /// Set object i's material.
    Brdf(usize, Brdf),
    /// Rotate the environment (radians).
    Rotation(f32),
    /// Scale the environment.
    Intensity(f32),
    /// Show or hide the background.
    Background(bool),
    /// Load another environment map.
    Map(PathBuf),
    /// The viewer moved.
    Eye(Vec3),
}

/// An object as the interface needs it.
#[derive(Clone, Debug)]
pub struct ObjectInfo {
    /// Name.
    pub name: String,
    /// Geometry (object frame).
    pub mesh: Arc<Mesh>,
    /// Translation at load.
    pub translation: Vec3,
    /// Rotation at load.
    pub rotation: Quat,
    /// Material at load.
    pub brdf: Brdf,
    /// Whether it is a ground (not draggable).
    pub is_ground: bool,
}

/// The scene as built.
#[derive(Clone, Debug)]
pub struct SceneInfo {
    /// Objects.
    pub objects: Vec<ObjectInfo>,
    /// The scene's camera.
    pub camera: Camera,
    /// The environment map.
    pub map: Arc<EnvMap>,
    /// Its name.
    pub map_name: String,
    /// Rotation (radians), intensity, background shown.
    pub rotation: f32,
    /// Intensity.
    pub intensity: f32,
    /// Background shown.
    pub background: bool,
    /// Centre and radius around the objects.
    pub bounds: (Vec3, f32),
    /// Vertices in all.
    pub vertices: usize,
}

/// One complete result.
#[derive(Clone, Debug)]
pub struct Shaded {
    /// Increases with every result.
    pub version: u64,
    /// Vertex colours per object.
    pub colors: Vec<Vec<Vec3>>,
    /// The translations they were computed for.
    pub translations: Vec<Vec3>,
    /// The rotations they were computed for.
    pub rotations: Vec<Quat>,
    /// Times of the update.
    pub times: UpdateTimes,
    /// Mean merged cut size.
    pub mean_cut: f64,
    /// Whether every cut is exact (not a drag's preview).
    pub exact: bool,
}

/// What the worker reports.
#[derive(Clone, Debug)]
pub enum Event {
    /// The engine is built.
    Ready(Box<SceneInfo>),
    /// A new result.
    Shaded(Arc<Shaded>),
    /// A new environment map is in use.
    Map(Arc<EnvMap>, String),
    /// A message for the user (a build warning, a failed command).
    Message(Message),
}

/// The worker thread and its channels.
pub struct Worker {
    tx: Sender<Command>,
    rx: Receiver<Event>,
    handle: Option<JoinHandle<()>>,
}

fn publish(e: &Engine, version: u64, t: UpdateTimes) -> Arc<Shaded> {
    Arc::new(Shaded {
        version,
        colors: e.all_colors().to_vec(),
        translations: e.objects().iter().map(|o| o.translation).collect(),
        rotations: e.objects().iter().map(|o| o.rotation).collect(),
        times: t,
        mean_cut: e.mean_cut_size(),
        exact: e.is_exact(),
    })
}

/// The worker's side of the event channel: sends an event and wakes the interface.
struct Outbox<W> {
    tx: Sender<Event>,
    wake: W,
}

impl<W: Fn()> Outbox<W> {
    fn send(&self, e: Event) {
        let _ = self.tx.send(e);
        (self.wake)();
    }
}

/// Builds the engine, reporting the build's warnings; `None` (reported) if it fails.
fn build<W: Fn()>(scene: &Scene, opts: &BuildOptions, out: &Outbox<W>) -> Option<Engine> {
    match build_engine(scene, opts) {
        Ok((e, report)) => {
            for w in report.warnings {
                out.send(Event::Message(Message::warning(format!("warning: {w}"))));
            }
            Some(e)
        }
        Err(e) => {
            let mut msg = e.to_string();
            let mut src = std::error::Error::source(&e);
            while let Some(s) = src {
                msg += &format!(": {s}");
                src = s.source();
            }
            out.send(Event::Message(Message::error(msg)));
            None
        }
    }
}

/// The scene as the interface needs it, from the built engine.
fn scene_info(engine: &Engine, camera: Camera) -> SceneInfo {
    let env = engine.environment();
    SceneInfo {
        objects: engine
            .objects()
            .iter()
            .map(|o| ObjectInfo {
                name: o.name.clone(),
                mesh: o.mesh.clone(),
                translation: o.translation,
                rotation: o.rotation,
                brdf: o.brdf.clone(),
                is_ground: o.is_ground(),
            })
            .collect(),
        camera,
        map: env.map.clone(),
        map_name: env.name.clone(),
        rotation: env.rotation,
        intensity: env.intensity,
        background: env.background,
        bounds: engine.bounds(),
        vertices: engine.vertex_count(),
    }
}

/// Blocks for a command, then takes every other command already queued; `None` once
/// the interface has gone.
fn next_batch(crx: &Receiver<Command>) -> Option<Vec<Command>> {
    let first = crx.recv().ok()?;
    let mut cmds = vec![first];
    loop {
        match crx.try_recv() {
            Ok(c) => cmds.push(c),
            Err(TryRecvError::Empty) => return Some(cmds),
            Err(TryRecvError::Disconnected) => return None,
        }
    }
}

/// Applies one command to the engine (or to the eye position); the message for the
/// user if it failed.
fn apply<W: Fn()>(
    engine: &mut Engine,
    c: Command,
    eye: &mut Vec3,
    out: &Outbox<W>,
) -> Result<(), String> {
    match c {
        Command::Move(i, t) => {
            engine.set_fidelity(Fidelity::Exact);
            engine.move_object(i, t);
            Ok(())
        }
        Command::Drag(i, t) => {
            engine.set_fidelity(Fidelity::Preview);
            engine.move_object(i, t);
            Ok(())
        }
        Command::Release => {
            engine.set_fidelity(Fidelity::Exact);
            Ok(())
        }
        Command::Turn(i, q) => {
            engine.set_fidelity(Fidelity::Exact);
            engine.turn_object(i, q).map_err(|e| e.to_string())
        }
        Command::TurnDrag(i, q) => {
            engine.set_fidelity(Fidelity::Preview);
            engine.turn_object(i, q).map_err(|e| e.to_string())
        }
        Command::Brdf(i, b) => {
            engine.set_brdf(i, b);
            Ok(())
        }
        Command::Rotation(r) => engine.set_rotation(r).map_err(|e| e.to_string()),
        Command::Intensity(k) => engine.set_intensity(k).map_err(|e| e.to_string()),
        Command::Background(b) => {
            engine.set_background(b);
            Ok(())
        }
        Command::Map(p) => match load_envmap(&p) {
            Ok(l) => {
                let map = Arc::new(l.map);
                let name = p.display().to_string();
                let r = engine
                    .set_map(map.clone(), name.clone())
                    .map_err(|e| e.to_string());
                if r.is_ok() {
                    out.send(Event::Map(map, name));
                }
                r
            }
            Err(e) => Err(e.to_string()),
        },
        Command::Eye(e) => {
            *eye = e;
            Ok(())
        }
    }
}

/// The worker thread's body: build, publish the first result, then apply batches of
/// commands, one update per batch.
fn serve<W: Fn()>(scene: &Scene, opts: &BuildOptions, crx: &Receiver<Command>, out: &Outbox<W>) {
    let Some(mut engine) = build(scene, opts, out) else {
        return;
    };
    let camera = scene_camera(scene, &engine);
    out.send(Event::Ready(Box::new(scene_info(&engine, camera))));
    let mut eye = camera.position;
    let mut version = 1;
    let t = engine.update(eye);
    out.send(Event::Shaded(publish(&engine, version, t)));
    while let Some(cmds) = next_batch(crx) {
        for c in cmds {
            if let Err(m) = apply(&mut engine, c, &mut eye, out) {
                out.send(Event::Message(Message::error(m)));
            }
        }
        version += 1;
        let t = engine.update(eye);
        out.send(Event::Shaded(publish(&engine, version, t)));
    }
}

impl Worker {
    /// Starts the worker on `scene`; `wake` is called whenever an event is ready.
    pub fn spawn(scene: Scene, opts: BuildOptions, wake: impl Fn() + Send + 'static) -> Self {
        let (tx, crx) = channel::<Command>();
        let (etx, rx) = channel::<Event>();
        let handle = std::thread::Builder::new()
            .name("viscut-engine".into())
            .spawn(move || serve(&scene, &opts, &crx, &Outbox { tx: etx, wake }))
            .expect("the engine thread starts");
        Self {
            tx,
            rx,
            handle: Some(handle),
        }
    }

    /// Sends a command (ignored once the worker has stopped).
    pub fn send(&self, c: Command) {
        let _ = self.tx.send(c);
    }

    /// Events that arrived since the last call.
    pub fn poll(&self) -> Vec<Event> {
        self.rx.try_iter().collect()
    }

    /// Whether the worker thread has stopped (after a build error).
    pub fn stopped(&self) -> bool {
        self.handle.as_ref().is_none_or(|h| h.is_finished())
    }
}
