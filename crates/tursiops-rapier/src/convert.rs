//! Conversions between the robot crate's nalgebra types and rapier's.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use rapier3d_f64::math::{Rotation, Vector};
use rapier3d_f64::prelude::Pose;
use tursiops_robot::Vec3;

/// A robot-crate vector as rapier's.
pub(crate) fn v3(v: &Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A rapier vector as the robot crate's.
pub(crate) fn na(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// A unit quaternion as rapier's rotation.
pub(crate) fn rot(q: &UnitQuaternion<f64>) -> Rotation {
    let c = q.quaternion();
    Rotation::from_xyzw(c.i, c.j, c.k, c.w)
}

/// A rapier rotation as a unit quaternion.
pub(crate) fn unrot(r: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z))
}

/// An isometry as rapier's pose.
pub(crate) fn pose(iso: &nalgebra::Isometry3<f64>) -> Pose {
    Pose::from_parts(v3(&iso.translation.vector), rot(&iso.rotation))
}

/// The rotation that takes the x axis to `axis` (rapier measures a revolute joint's angle
/// about the x axis of its frames).
pub(crate) fn x_to(axis: &Vec3) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vec3::x(), axis).unwrap_or_else(|| {
        // axis = -x: half a turn about z.
        UnitQuaternion::from_axis_angle(&Vec3::z_axis(), std::f64::consts::PI)
    })
}

pub(crate) fn skew(r: &Vec3) -> Matrix3<f64> {
    r.cross_matrix()
}
