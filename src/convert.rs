//! The one place where domain types (nalgebra, f64) meet the glam (f32) types that rapier,
//! parry and kiss3d share (one glam, through glamx 0.3).

use glamx::{Pose3 as Pose, Quat as Rotation, Vec3 as Vector};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// nalgebra f64 vector → glam f32.
pub fn vec_to_glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// glam f32 vector → nalgebra f64.
pub fn vec_from_glam(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// nalgebra f64 rotation → glam f32 quaternion.
pub fn rot_to_glam(q: &UnitQuaternion<f64>) -> Rotation {
    let c = q.quaternion().coords;
    Rotation::from_xyzw(c.x as f32, c.y as f32, c.z as f32, c.w as f32).normalize()
}

/// glam f32 quaternion → nalgebra f64 rotation.
pub fn rot_from_glam(q: &Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(
        q.w as f64, q.x as f64, q.y as f64, q.z as f64,
    ))
}

/// A pose from a position and a rotation.
pub fn pose(p: &Vector3<f64>, q: &UnitQuaternion<f64>) -> Pose {
    Pose::from_parts(vec_to_glam(p), rot_to_glam(q))
}
