//! The SVC threshold sweep on the bunny: data size and error for the visibility SVCs
//! under several solid-angle thresholds, and for the paper's V·cos SVCs under several
//! error thresholds (`../shared/design/METHOD.md`, "Cuts" and "The compact cut").

use glam::Vec3;
use viscut_core::cut::ValueCoding;
use viscut_core::svc::SvcFunction;
use viscut_render::compare::error_stats;
use viscut_scene::build::{build_engine, scene_camera};
use viscut_scene::scene::Scene;

use crate::engines::{baseline_bytes, colors, data_bytes, reference};
use crate::{BenchError, BenchOptions, BenchScene, SweepPoint, load_scene};

/// One setting of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SweepConfig {
    /// What the SVCs hold.
    function: SvcFunction,
    /// SVC error threshold.
    svc_error: f32,
    /// SVC solid-angle threshold (sr).
    svc_solid_angle: f32,
}

impl SweepConfig {
    const fn new(function: SvcFunction, svc_error: f32, svc_solid_angle: f32) -> Self {
        SweepConfig {
            function,
            svc_error,
            svc_solid_angle,
        }
    }

    /// The SVC values: 1 bit for visibility, 8 bits for V·cos.
    fn svc_values(self) -> ValueCoding {
        match self.function {
            SvcFunction::Visibility => ValueCoding::Bit,
            SvcFunction::VisibilityCosine => ValueCoding::U8,
        }
    }

    /// The scene with this setting's SVC parameters.
    fn apply(self, base: &Scene) -> Scene {
        let mut s = base.clone();
        let p = &mut s.file.precompute;
        p.svc_function = Some(self.function);
        p.svc_error = Some(self.svc_error);
        p.svc_solid_angle = Some(self.svc_solid_angle);
        p.svc_values = Some(self.svc_values());
        s
    }
}

/// The settings, in the order they run.
const CONFIGS: [SweepConfig; 8] = [
    SweepConfig::new(SvcFunction::Visibility, 0.0, 0.05),
    SweepConfig::new(SvcFunction::Visibility, 0.0, 0.025),
    SweepConfig::new(SvcFunction::Visibility, 0.0, 0.0125),
    SweepConfig::new(SvcFunction::Visibility, 0.0, 0.00625),
    SweepConfig::new(SvcFunction::VisibilityCosine, 0.04, 0.0125),
    SweepConfig::new(SvcFunction::VisibilityCosine, 0.02, 0.0125),
    SweepConfig::new(SvcFunction::VisibilityCosine, 0.01, 0.0125),
    SweepConfig::new(SvcFunction::VisibilityCosine, 0.005, 0.00625),
];

/// The SVC threshold sweep on the bunny: data size and error for the visibility SVCs
/// under several solid-angle thresholds, and for the paper's V·cos SVCs under several
/// error thresholds.
pub fn sweep(opts: &BenchOptions) -> Result<Vec<SweepPoint>, BenchError> {
    let base = load_scene(BenchScene::Bunny, opts)?;
    let mut points = Vec::new();
    let mut reference_colours: Option<Vec<Vec3>> = None;
    for c in CONFIGS {
        let s = c.apply(&base);
        if opts.progress {
            eprintln!(
                "sweep: {}, error {}, solid angle {}",
                c.function.name(),
                c.svc_error,
                c.svc_solid_angle
            );
        }
        let (mut e, _) = build_engine(&s, &opts.build_options())?;
        let cam = scene_camera(&s, &e);
        e.update(cam.position);
        if reference_colours.is_none() {
            reference_colours = Some(reference(
                &e,
                cam.position,
                s.precompute_params().ray_offset,
                opts,
            )?);
        }
        let reference = reference_colours.as_ref().expect("computed above");
        let error = error_stats(&colors(&e), reference);
        let (svc, vcf) = data_bytes(&e);
        points.push(SweepPoint {
            function: c.function,
            svc_error: c.svc_error,
            svc_solid_angle: c.svc_solid_angle,
            data_bytes: svc + vcf,
            baseline_bytes: baseline_bytes(&e),
            error,
        });
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visibility_svcs_are_one_bit_and_v_cos_eight() {
        for c in CONFIGS {
            let want = match c.function {
                SvcFunction::Visibility => ValueCoding::Bit,
                SvcFunction::VisibilityCosine => ValueCoding::U8,
            };
            assert_eq!(c.svc_values(), want);
        }
        let n = |f| CONFIGS.iter().filter(|c| c.function == f).count();
        assert_eq!(
            (n(SvcFunction::Visibility), n(SvcFunction::VisibilityCosine)),
            (4, 4)
        );
    }
}
