//! The timed runs: on each engine, the same sequence of edits — a BRDF edit (the
//! Blinn-Phong exponent), a view change, a lighting rotation, 10 object moves and as
//! many turns of the moved object about +Y — with
//! the engines taking turns in a rotating order (`../shared/design/METHOD.md`,
//! "Rendering": BRDF, view and lighting edits redo only the shading; a move re-merges).

use std::time::Instant;

use glam::Vec3;
use serde::Serialize;
use viscut_core::brdf::{Brdf, ParamValue};
use viscut_render::camera::Camera;
use viscut_render::engine::{Engine, MergeMethod};

use crate::methods::{METHODS, method_name};
use crate::scenes::Moves;
use crate::{BenchError, BenchOptions, BenchScene, PerMethod};

/// Raw timings.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Samples {
    /// BRDF edits.
    pub brdf_edit: Vec<f64>,
    /// View changes.
    pub view_change: Vec<f64>,
    /// Lighting rotations.
    pub light_change: Vec<f64>,
    /// Object moves.
    pub object_move: Vec<f64>,
    /// Turns of the moved object about +Y (issue 15), timed as the moves are.
    pub object_turn: Vec<f64>,
    /// Vertices merged per turn.
    pub turn_merged: Vec<usize>,
    /// Merges of the moves.
    pub merge: Vec<f64>,
    /// The merge traversal alone in the moves.
    pub traversal: Vec<f64>,
    /// Vertices merged per move.
    pub merged: Vec<usize>,
}

/// One method's engine and what it measured.
pub(crate) struct Contender {
    /// The engine.
    pub engine: Engine,
    /// Its timings.
    pub samples: Samples,
    /// Time of its first full merge (s).
    pub full_merge: f64,
}

impl Contender {
    /// The engine, merged once in full from `eye` (timed).
    pub fn new(mut engine: Engine, eye: Vec3) -> Self {
        let full_merge = engine.update(eye).merge;
        Contender {
            engine,
            samples: Samples::default(),
            full_merge,
        }
    }
}

/// The edits every method is timed on.
pub(crate) struct EditSequence<'a> {
    /// The scene's camera.
    pub camera: &'a Camera,
    /// Its position.
    pub eye: Vec3,
    /// The object whose BRDF is edited.
    pub edit_object: usize,
    /// The object moves.
    pub moves: &'a Moves,
}

/// The Blinn-Phong exponent of a run's BRDF edit: 70 and back to 15.
fn edit_exponent(run: usize) -> f32 {
    if run.is_multiple_of(2) { 70.0 } else { 15.0 }
}

/// The BRDF with run `run`'s exponent: an error for a BRDF without one.
fn exponent_edit(brdf: &Brdf, run: usize) -> Result<Brdf, BenchError> {
    let mut brdf = brdf.clone();
    brdf.set("exponent", ParamValue::Scalar(edit_exponent(run)))?;
    Ok(brdf)
}

/// A BRDF edit: the Blinn-Phong exponent (a BRDF without one is an error).
fn time_brdf_edit(c: &mut Contender, seq: &EditSequence, run: usize) -> Result<(), BenchError> {
    let e = &mut c.engine;
    let brdf = exponent_edit(&e.objects()[seq.edit_object].brdf, run)?;
    let t = Instant::now();
    e.set_brdf(seq.edit_object, brdf);
    e.update(seq.eye);
    c.samples.brdf_edit.push(t.elapsed().as_secs_f64());
    Ok(())
}

/// A view change, and back (untimed).
fn time_view_change(c: &mut Contender, seq: &EditSequence, run: usize) {
    let e = &mut c.engine;
    let other = seq.camera.orbit(0.25 + 0.05 * run as f32, 0.05).position;
    let t = Instant::now();
    e.update(other);
    c.samples.view_change.push(t.elapsed().as_secs_f64());
    e.update(seq.eye);
}

/// A lighting rotation.
fn time_light_change(c: &mut Contender, seq: &EditSequence, run: usize) -> Result<(), BenchError> {
    let e = &mut c.engine;
    let t = Instant::now();
    e.set_rotation(((run + 1) as f32 * 17.0).to_radians())?;
    e.update(seq.eye);
    c.samples.light_change.push(t.elapsed().as_secs_f64());
    Ok(())
}

/// The object moves: time from the move to all colours updated, and the merge's parts.
fn time_moves(c: &mut Contender, seq: &EditSequence) {
    let e = &mut c.engine;
    for p in &seq.moves.path {
        let t = Instant::now();
        e.move_object(seq.moves.object, *p);
        let u = e.update(seq.eye);
        c.samples.object_move.push(t.elapsed().as_secs_f64());
        c.samples.merge.push(u.merge);
        c.samples.traversal.push(u.traversal);
        c.samples.merged.push(u.merged);
    }
}

/// Turns of the moved object about +Y where the moves left it, as many as the moves and
/// timed as they are (from the turn to all colours updated): 7° more at each, then back
/// to its rotation before them, so that every run starts alike.
fn time_turns(c: &mut Contender, seq: &EditSequence) -> Result<(), BenchError> {
    let e = &mut c.engine;
    let i = seq.moves.object;
    let start = e.objects()[i].rotation;
    let n = seq.moves.path.len();
    for k in 0..n {
        let q = if k + 1 == n {
            start
        } else {
            glam::Quat::from_rotation_y((7.0 * (k + 1) as f32).to_radians()) * start
        };
        let t = Instant::now();
        e.turn_object(i, q)?;
        let u = e.update(seq.eye);
        c.samples.object_turn.push(t.elapsed().as_secs_f64());
        c.samples.turn_merged.push(u.merged);
    }
    Ok(())
}

/// One run of the sequence on one engine.
fn time_run(c: &mut Contender, seq: &EditSequence, run: usize) -> Result<(), BenchError> {
    time_brdf_edit(c, seq, run)?;
    time_view_change(c, seq, run);
    time_light_change(c, seq, run)?;
    time_moves(c, seq);
    time_turns(c, seq)
}

/// The order of the engines in run `run`: the report's order rotated by `run`.
pub(crate) fn turn_order(run: usize) -> [MergeMethod; 3] {
    std::array::from_fn(|k| METHODS[(k + run) % METHODS.len()])
}

/// `opts.runs` runs of the sequence on every engine, taking turns.
pub(crate) fn time_runs(
    cs: &mut PerMethod<Contender>,
    seq: &EditSequence,
    which: BenchScene,
    opts: &BenchOptions,
) -> Result<(), BenchError> {
    for run in 0..opts.runs {
        for m in turn_order(run) {
            if opts.progress {
                eprint!(
                    "\r{}: run {}/{} {:<20}",
                    which.name(),
                    run + 1,
                    opts.runs,
                    method_name(m)
                );
            }
            time_run(cs.get_mut(m), seq, run)?;
        }
    }
    if opts.progress {
        eprintln!();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engines_take_turns_in_a_rotating_order() {
        use MergeMethod::{Counter, CounterLiteral, Overlap};
        assert_eq!(turn_order(0), [Overlap, CounterLiteral, Counter]);
        assert_eq!(turn_order(1), [CounterLiteral, Counter, Overlap]);
        assert_eq!(turn_order(2), [Counter, Overlap, CounterLiteral]);
        assert_eq!(turn_order(3), turn_order(0));
    }

    #[test]
    fn the_exponent_edit_sets_the_exponent_or_fails() {
        use viscut_core::brdf::{BlinnPhong, Lambert};
        let bp = Brdf::BlinnPhong(BlinnPhong {
            diffuse: [0.5; 3],
            specular: [0.25; 3],
            exponent: 15.0,
            ..Default::default()
        });
        for (run, want) in [(0, 70.0), (1, 15.0)] {
            match exponent_edit(&bp, run).unwrap() {
                Brdf::BlinnPhong(b) => assert_eq!(b.exponent, want),
                other => panic!("the model changed: {other:?}"),
            }
        }
        // A wrong parameter name is an error, not a silent no-op.
        let lambert = Brdf::Lambert(Lambert { albedo: [0.5; 3] });
        let e = exponent_edit(&lambert, 0).unwrap_err();
        assert!(matches!(e, BenchError::Core(_)), "{e}");
    }

    #[test]
    fn the_exponent_edit_alternates() {
        assert_eq!(edit_exponent(0), 70.0);
        assert_eq!(edit_exponent(1), 15.0);
        assert_eq!(edit_exponent(4), 70.0);
    }
}
