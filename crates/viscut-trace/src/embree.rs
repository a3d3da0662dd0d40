//! The Embree back end: one triangle geometry in a scene built with high quality, any-hit
//! queries in packets of 16 (`rtcOccluded16`, coherent context) for rays from one
//! origin, and single rays otherwise.

use embree3::{
    BufferUsage, BuildQuality, Device, Format, GeometryKind, IntersectContext, Ray16, Scene,
    ValidMask, ValidMaskN,
};
use glam::Vec3;

use crate::{Occluder, Ray, TraceError};

/// Occlusion queries through Embree.
pub struct EmbreeOccluder {
    // The scene holds the device alive.
    scene: Scene<'static>,
}

impl EmbreeOccluder {
    /// Builds an Embree scene over the triangles.
    pub fn new(positions: &[Vec3], triangles: &[[u32; 3]]) -> Result<Self, TraceError> {
        let err = |e: embree3::Error| TraceError::Backend {
            backend: "embree",
            message: format!("{e:?}"),
        };
        let device = Device::new().map_err(err)?;
        let mut scene = device.create_scene().map_err(err)?;
        scene.set_build_quality(BuildQuality::HIGH);
        let mut g = device
            .create_geometry(GeometryKind::TRIANGLE)
            .map_err(err)?;
        g.set_new_buffer::<[f32; 3]>(BufferUsage::VERTEX, 0, Format::FLOAT3, 12, positions.len())
            .map_err(err)?
            .copy_from_slice(&positions.iter().map(|p| p.to_array()).collect::<Vec<_>>());
        g.set_new_buffer::<[u32; 3]>(BufferUsage::INDEX, 0, Format::UINT3, 12, triangles.len())
            .map_err(err)?
            .copy_from_slice(triangles);
        let g = g.commit();
        scene.attach_geometry(&g);
        scene.commit();
        Ok(Self { scene })
    }
}

impl Occluder for EmbreeOccluder {
    fn name(&self) -> &'static str {
        "embree"
    }

    fn occluded_from(&self, origin: Vec3, dirs: &[Vec3], tnear: f32, out: &mut [bool]) {
        let mut ctx = IntersectContext::coherent();
        let o = origin.to_array();
        for (chunk, res) in dirs.chunks(16).zip(out.chunks_mut(16)) {
            let mut packet = Ray16::empty();
            let mut valid = ValidMaskN::<16>::all_active();
            for i in 0..16 {
                if i < chunk.len() {
                    packet.org_x[i] = o[0];
                    packet.org_y[i] = o[1];
                    packet.org_z[i] = o[2];
                    packet.dir_x[i] = chunk[i].x;
                    packet.dir_y[i] = chunk[i].y;
                    packet.dir_z[i] = chunk[i].z;
                    packet.tnear[i] = tnear;
                    packet.tfar[i] = f32::INFINITY;
                } else {
                    valid.lanes_mut()[i] = ValidMask::Invalid;
                }
            }
            self.scene.occluded16(&mut ctx, &mut packet, &valid);
            for (i, r) in res.iter_mut().enumerate() {
                // Embree marks an occluded ray by setting tfar to −∞.
                *r = packet.tfar[i] == f32::NEG_INFINITY;
            }
        }
    }

    fn occluded(&self, rays: &[Ray], out: &mut [bool]) {
        let mut ctx = IntersectContext::incoherent();
        for (r, hit) in rays.iter().zip(out.iter_mut()) {
            let mut ray =
                embree3::Ray::segment(r.origin.to_array(), r.dir.to_array(), r.tnear, r.tfar);
            *hit = self.scene.occluded(&mut ctx, &mut ray);
        }
    }
}
