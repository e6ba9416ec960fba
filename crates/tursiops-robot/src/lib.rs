//! Robot descriptions for tursiops: a URDF (links, joints, limits, inertials) plus a
//! hydrodynamic annotation file (fin areas, chords, added mass, fluid properties) that URDF
//! cannot hold, validated together and resolved to typed handles once, at load time.
//!
//! ```
//! use tursiops_robot::Robot;
//! let robot = Robot::dolphin()?;
//! let rb = robot.rigid_body();
//! assert!((rb.mass_kg - 15.020).abs() < 1e-9);
//! # Ok::<(), tursiops_robot::RobotError>(())
//! ```
//!
//! Frames follow REP-103: the body frame sits at the composite centre of mass in the rest
//! pose, x forward, y left, z up.

mod error;
mod geometry;
mod kinematics;
mod robot;
mod spec;
mod spheroid;
/// Random text mutations for the fuzz tests (shared with the workspace's tests).
#[cfg(test)]
#[path = "../../../tests/support/mutation.rs"]
mod test_mutation;

pub use error::{RobotError, shown_number, shown_text, toml_message};
pub use geometry::{CollisionShape, GeometrySummary};
pub use kinematics::{ElementKinematics, JointMotion, JointTrajectory, Kinematics};
pub use robot::{
    AddedMass, BodyData, ControlSurface, Fluid, Head, Hull, Joint, JointId, JointKind, Link,
    LinkId, MAX_URDF_DEPTH, Propeller, RigidBody, Robot, Side, Surface, SurfaceRole, TailStock,
    twist_transfer,
};
pub use spheroid::prolate_spheroid_added_mass;

/// Three-vector of `f64` (nalgebra), the type of every position, velocity and force here.
pub type Vec3 = nalgebra::Vector3<f64>;
/// 3x3 matrix of `f64` (nalgebra).
pub type Mat3 = nalgebra::Matrix3<f64>;

/// The dolphin's URDF, compiled in so that no file is needed on a fresh machine.
pub const DOLPHIN_URDF: &str = include_str!("../../../robots/dolphin.urdf");
/// The dolphin's hydrodynamic annotations, compiled in.
pub const DOLPHIN_HYDRO: &str = include_str!("../../../robots/dolphin.hydro.toml");
