//! The hull's manoeuvring forces (`type = "hull"`) against values worked by hand on the
//! dolphin's planform (`robots/dolphin.hydro.toml`, `[hull]`): surge drag along the axis,
//! cross-flow drag by strips, viscous body lift at its centre of pressure, the tail stock's
//! slender-wing lift, and the head's potential force acting on its offset only.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use tursiops_hydro::quasi_steady::drag_coefficient;
use tursiops_hydro::{BodyState, ForceInput, ForceModel, HullForces, Wrench};
use tursiops_robot::{JointMotion, Kinematics, Robot, Vec3};

const RHO: f64 = 1000.0;
const NU: f64 = 1.0e-6;

fn hull(robot: &Robot) -> HullForces {
    let mut h = HullForces::default();
    h.prepare(robot);
    h
}

fn components(
    model: &HullForces,
    robot: &Robot,
    kin: &Kinematics,
    body: &BodyState,
) -> Vec<(String, Wrench)> {
    let mut out = Vec::new();
    model.for_each_component(&ForceInput::new(robot, kin, body, 0.0), &mut |n, w| {
        out.push((n.to_string(), w));
    });
    out
}

fn component(all: &[(String, Wrench)], name: &str) -> Wrench {
    all.iter()
        .find(|(n, _)| n == name)
        .map(|(_, w)| *w)
        .unwrap_or_else(|| panic!("no component {name}"))
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
        "{what}: got {a:e}, want {b:e}"
    );
}

fn body(u: f64, v: f64, r: f64) -> BodyState {
    BodyState {
        linear_velocity_m_s: Vec3::new(u, v, 0.0),
        angular_velocity_rad_s: Vec3::new(0.0, 0.0, r),
        ..BodyState::default()
    }
}

/// At rest nothing acts, and the total is the sum of the components.
#[test]
fn zero_velocity_gives_zero_force_and_the_parts_sum_to_the_total() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let model = hull(&robot);
    let still = BodyState::default();
    let w = model.wrench(&ForceInput::new(&robot, &kin, &still, 0.0));
    assert_eq!(w.force, Vec3::zeros());
    assert_eq!(w.torque, Vec3::zeros());
    let moving = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, -0.05, 0.02),
        angular_velocity_rad_s: Vec3::new(0.1, -0.2, 0.3),
        ..BodyState::default()
    };
    let total = model.wrench(&ForceInput::new(&robot, &kin, &moving, 0.0));
    let mut sum = Wrench::zero();
    for (_, w) in components(&model, &robot, &kin, &moving) {
        sum += w;
    }
    assert!((total.force - sum.force).norm() < 1e-12);
    assert!((total.torque - sum.torque).norm() < 1e-12);
    assert!(
        total
            .force
            .iter()
            .chain(total.torque.iter())
            .all(|x| x.is_finite())
    );
}

/// Straight ahead at u with the head straight: eq. 32's drag along the axis alone,
/// `-c |u|^0.6 u` with c from the body's wetted area and length, eq. 28's on the head's
/// area and length, no side force and no moment, and the head's potential force exactly
/// zero (the straight forebody's is the Munk moment's).
#[test]
fn surge_is_drag_along_the_axis_and_a_straight_head_has_no_potential_force() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let model = hull(&robot);
    let u: f64 = 0.3;
    let all = components(&model, &robot, &kin, &body(u, 0.0, 0.0));
    let c_body = drag_coefficient(RHO, 0.735, 1.011, NU, 1.0);
    close(
        component(&all, "hull_surge_drag").force.x,
        -c_body * u.powf(0.6) * u,
        "surge drag",
    );
    let c_head = drag_coefficient(RHO, 0.171, 0.270, NU, 1.0);
    let head = component(&all, "head_drag");
    close(head.force.x, -c_head * u.powf(0.6) * u, "head axial drag");
    close(head.force.y, 0.0, "head side force");
    let p = component(&all, "head_offset_potential");
    assert_eq!(p.force, Vec3::zeros());
    for (name, w) in &all {
        assert!(
            w.force.y.abs() < 1e-15 && w.torque.norm() < 1e-15,
            "{name}: {w:?}"
        );
    }
}

/// Sideslip v at forward speed u: the body lift `-1/2 rho c d^2 |u| v` at the centre of
/// pressure `x_nose - 0.7 L`, the tail stock's `-(pi/4) rho h^2 |u| v` at its mid-length,
/// and the strips' `-1/2 rho C_cf sum h dx |v| v` over the planform's stations.
#[test]
fn sideslip_lift_and_cross_flow_match_hand_values() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let model = hull(&robot);
    let (u, v) = (0.3, 0.05);
    let all = components(&model, &robot, &kin, &body(u, v, 0.0));
    // d^2 = W H = 0.255 x 0.236; x_cp = 0.48 - 0.7 x 1.011.
    let x_cp = 0.48 - 0.7 * 1.011;
    let lift = -0.5 * RHO * 0.7 * 0.255 * 0.236 * u * v;
    let w = component(&all, "hull_lift");
    close(w.force.y, lift, "body lift");
    close(w.torque.z, x_cp * lift, "body lift moment");
    // Tail stock: h = 0.08 m, trailing edge -0.40 m, length 0.15 m.
    let x_ts = -0.40 + 0.075;
    let ts = -FRAC_PI_4 * RHO * 0.08 * 0.08 * u * v;
    let w = component(&all, "tail_stock_lift");
    close(w.force.y, ts, "tail stock lift");
    close(w.torque.z, x_ts * ts, "tail stock moment");
    // Strips: 20 over [-0.40, 0.21], heights interpolated between the stations.
    let xs = [-0.40, -0.30, -0.20, -0.10, 0.00, 0.10, 0.21];
    let hs = [0.08, 0.12, 0.18, 0.22, 0.236, 0.23, 0.19];
    let height = |x: f64| {
        let k = (1..xs.len()).find(|&k| x <= xs[k]).unwrap();
        hs[k - 1] + (x - xs[k - 1]) / (xs[k] - xs[k - 1]) * (hs[k] - hs[k - 1])
    };
    let dx = 0.61 / 20.0;
    let side: f64 = (0..20)
        .map(|k| height(-0.40 + (k as f64 + 0.5) * dx) * dx)
        .sum();
    let w = component(&all, "hull_cross_flow");
    close(
        w.force.y,
        -0.5 * RHO * 0.72 * side * v.abs() * v,
        "cross-flow drag",
    );
}

/// The head yawed by delta at forward speed u: its potential force is slender-body
/// theory's on the offset, `1/2 rho (pi H0^2 / 2) u^2 sin(delta) cos(delta)` normal to the
/// head's axis, towards the side it is yawed to (a left head turns the robot left), with
/// H0 the hull's foremost height (0.19 m); mirrored for a right yaw.
#[test]
fn a_yawed_head_pulls_towards_its_offset_with_slender_body_force() {
    let robot = Robot::dolphin().unwrap();
    let model = hull(&robot);
    let u: f64 = 0.25;
    let mut yaw_moment = [0.0; 2];
    for (i, delta) in [20f64.to_radians(), -20f64.to_radians()]
        .into_iter()
        .enumerate()
    {
        let mut m = vec![JointMotion::default(); robot.joints().len()];
        m[robot.joint_id("head_yaw").unwrap().0].angle_rad = delta;
        let mut kin = Kinematics::new(&robot);
        kin.update(&robot, &m);
        let all = components(&model, &robot, &kin, &body(u, 0.0, 0.0));
        let w = component(&all, "head_offset_potential");
        let magnitude = 0.5 * RHO * FRAC_PI_2 * 0.19 * 0.19 * u * u * delta.sin() * delta.cos();
        // Normal to the head's axis (cos delta, sin delta, 0), on its left for delta > 0.
        let normal = Vec3::new(-delta.sin(), delta.cos(), 0.0);
        let want = normal * magnitude;
        assert!(
            (w.force - want).norm() < 1e-12,
            "delta {delta}: {:?} against {want:?}",
            w.force
        );
        yaw_moment[i] = w.torque.z;
    }
    assert!(yaw_moment[0] > 0.0, "a left head turns the robot left");
    close(yaw_moment[1], -yaw_moment[0], "mirror image");
}

/// Mirror symmetry: reversing sway and yaw rate reverses every side force and yaw moment
/// and keeps the surge force; the planar branch of the strips agrees with the general one.
#[test]
fn mirrored_motion_gives_mirrored_forces_and_planar_agrees_with_general() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let model = hull(&robot);
    let a = model.wrench(&ForceInput::new(&robot, &kin, &body(0.28, 0.04, 0.3), 0.0));
    let b = model.wrench(&ForceInput::new(
        &robot,
        &kin,
        &body(0.28, -0.04, -0.3),
        0.0,
    ));
    close(b.force.x, a.force.x, "surge");
    close(b.force.y, -a.force.y, "sway");
    close(b.torque.z, -a.torque.z, "yaw");
    // A heave velocity of 1e-300 takes the general branch; the forces agree to rounding.
    let mut general = body(0.28, 0.04, 0.3);
    general.linear_velocity_m_s.z = 1e-300;
    let c = model.wrench(&ForceInput::new(&robot, &kin, &general, 0.0));
    assert!((c.force - a.force).norm() < 1e-12 && (c.torque - a.torque).norm() < 1e-12);
}

/// A hull component computes the same forces for a robot it was not prepared for.
#[test]
fn unprepared_hull_computes_the_geometry_itself() {
    let robot = Robot::dolphin().unwrap();
    let kin = Kinematics::new(&robot);
    let prepared = hull(&robot);
    let bare = HullForces::default();
    let s = body(0.27, -0.03, 0.2);
    let a = prepared.wrench(&ForceInput::new(&robot, &kin, &s, 0.0));
    let b = bare.wrench(&ForceInput::new(&robot, &kin, &s, 0.0));
    assert_eq!(a.force, b.force);
    assert_eq!(a.torque, b.torque);
}
