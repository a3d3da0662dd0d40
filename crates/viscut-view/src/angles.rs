//! An object's rotation as the panel types it: Euler angles in degrees about the world's
//! X, then Y, then Z (R = R_z · R_y · R_x, the scene file's `euler`; issue 15), and back.

/// The rotation of Euler angles in degrees about the world's X, then Y, then Z
/// (R = R_z · R_y · R_x, the scene file's `euler`).
pub fn rotation_of(e: [f32; 3]) -> glam::Quat {
    let [x, y, z] = e.map(f32::to_radians);
    glam::Quat::from_euler(glam::EulerRot::ZYX, z, y, x)
}

/// The Euler angles of a rotation ([`rotation_of`]'s inverse), degrees.
pub fn euler_of(q: glam::Quat) -> [f32; 3] {
    // A turn about +Y reads as one angle (Euler angles give (180, 60, 180) for 120°).
    if let Some(a) = viscut_core::rotate::yaw_of(q) {
        return [0.0, (a.to_degrees() * 1e4).round() / 1e4 + 0.0, 0.0];
    }
    let (z, y, x) = q.to_euler(glam::EulerRot::ZYX);
    // + 0.0 shows −0 as 0.
    [x, y, z].map(|a| (a.to_degrees() * 1e4).round() / 1e4 + 0.0)
}
