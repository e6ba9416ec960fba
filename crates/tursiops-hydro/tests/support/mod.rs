//! What the hydro tests share.

#![allow(dead_code, clippy::unwrap_used)] // each test file uses a part of it

use tursiops_hydro::{BodyState, ForceInput, ForceModel, Wrench};
use tursiops_robot::{Kinematics, Robot, Side, SurfaceRole};

/// The dolphin at rest with its joints at zero (the pectoral fins level: normal +z, chord
/// +x towards the leading edge, span +y on the left fin), and the index of its left
/// pectoral fin among the surfaces.
pub fn dolphin_at_rest() -> (Robot, Kinematics, usize) {
    let robot = Robot::dolphin().unwrap();
    let kinematics = Kinematics::new(&robot);
    let left = robot
        .surfaces()
        .iter()
        .position(|s| s.role == SurfaceRole::Pectoral && s.side == Some(Side::Left))
        .unwrap();
    (robot, kinematics, left)
}

/// The wrench of the component `name` of `model` at rest time 0, which must report it
/// exactly once.
pub fn component(
    model: &dyn ForceModel,
    robot: &Robot,
    k: &Kinematics,
    body: &BodyState,
    name: &str,
) -> Wrench {
    let mut got = None;
    model.for_each_component(&ForceInput::new(robot, k, body, 0.0), &mut |n, w| {
        if n == name {
            assert!(got.is_none(), "{name} reported twice");
            got = Some(w);
        }
    });
    got.unwrap_or_else(|| panic!("no component {name}"))
}
