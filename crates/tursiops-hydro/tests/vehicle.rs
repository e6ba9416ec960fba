//! The streamlined-vehicle components (`tursiops_hydro::vehicle`) against values worked
//! by hand from Fossen's definitions (Fossen 2021, sec. 8.4.2; `remus100.py` and
//! `gnc.py` of his Python Vehicle Simulator) on the REMUS 100 (`robots/remus100.*`):
//! linear damping, hull lift and drag, cross-flow drag, control surfaces, propeller.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::f64::consts::{PI, TAU};

use tursiops_hydro::vehicle::{
    BodyLiftDrag, ControlSurfaceForces, CrossFlowDrag, DampingTimes, LinearDamping,
    PropellerForces, StripRule,
};
use tursiops_hydro::{BodyState, ForceInput, ForceModel, Wrench};
use tursiops_robot::{JointMotion, Kinematics, Robot, Vec3, prolate_spheroid_added_mass};

const RHO: f64 = 1026.0;
const L: f64 = 1.6;
const D: f64 = 0.19;
/// The centre of buoyancy (Fossen's CO) above the centre of mass.
const ZB: f64 = 0.02;
/// Fossen's spheroid mass and inertia about the centre of mass.
const M: f64 = 31.029384975800248;
const IX: f64 = 0.11201607976263891;

fn remus() -> Robot {
    Robot::load("../../robots/remus100.urdf").unwrap()
}

fn body(v: [f64; 3], w: [f64; 3]) -> BodyState {
    BodyState {
        linear_velocity_m_s: Vec3::from(v),
        angular_velocity_rad_s: Vec3::from(w),
        ..BodyState::default()
    }
}

fn wrench(model: &dyn ForceModel, robot: &Robot, kin: &Kinematics, b: &BodyState) -> Wrench {
    model.wrench(&ForceInput::new(robot, kin, b, 0.0))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-12)
}

fn fossen_damping() -> DampingTimes {
    DampingTimes {
        translation_s: [20.0, 20.0, 20.0],
        roll_pitch_ratio: [0.3, 0.8],
        yaw_s: 1.0,
        fade_s_m: 3.0,
    }
}

#[test]
fn linear_damping_is_fossens_diagonal_at_the_centre_of_buoyancy() {
    let robot = remus();
    let kin = Kinematics::new(&robot);
    let d = LinearDamping::for_robot(&robot, fossen_damping()).unwrap();
    let [a11, a22, _, a55, _] = prolate_spheroid_added_mass(0.8, 0.095, RHO).unwrap();
    let a44 = 0.3 * IX;
    let iy = M * (0.8 * 0.8 + 0.095 * 0.095) / 5.0;
    // Fossen's M at CO: M_RB = H(r_bg)^T diag(m, m, m, Ix, Iy, Iz) H(r_bg) puts m z_g^2 on
    // the roll and pitch diagonal; the added mass is diagonal there.
    let m44 = IX + M * ZB * ZB + a44;
    let m55 = iy + M * ZB * ZB + a55;
    let weight = M * 9.81;
    let d44 = 2.0 * 0.3 * (weight * ZB / m44).sqrt() * m44;
    let d55 = 2.0 * 0.8 * (weight * ZB / m55).sqrt() * m55;
    let want = [
        (M + a11) / 20.0,
        (M + a22) / 20.0,
        (M + a22) / 20.0,
        d44,
        d55,
        iy + a55,
    ];
    for (i, (got, want)) in d.diagonal.iter().zip(want).enumerate() {
        assert!(close(*got, want, 1e-12), "D[{i}] {got} against {want}");
    }
    assert!(wrench(&d, &robot, &kin, &body([0.0; 3], [0.0; 3])) == Wrench::zero());
    // Surge at 1 m/s: the fade exp(-3 U), and the force at CO gives a pitch moment about
    // the centre of mass below it.
    let w = wrench(&d, &robot, &kin, &body([1.0, 0.0, 0.0], [0.0; 3]));
    let fx = -want[0] * (-3.0f64).exp();
    assert!(close(w.force.x, fx, 1e-12) && w.force.y == 0.0 && w.force.z == 0.0);
    assert!(close(w.torque.y, ZB * fx, 1e-12), "{w:?}");
    // Heave does not fade; yaw is damped by M66 / T_yaw.
    let w = wrench(&d, &robot, &kin, &body([0.0, 0.0, 0.5], [0.0, 0.0, 0.2]));
    assert!(close(w.force.z, -want[2] * 0.5, 1e-12));
    assert!(close(w.torque.z, -want[5] * 0.2, 1e-12));
}

#[test]
fn damping_ratios_need_a_restoring_moment() {
    // The dolphin-like case: a robot whose centre of buoyancy is at its centre of mass
    // has no roll or pitch natural frequency.
    let text = std::fs::read_to_string("../../robots/remus100.hydro.toml").unwrap();
    let level = text.replace(
        "centre_of_buoyancy_m = [0.0, 0.0, 0.02]",
        "centre_of_buoyancy_m = [0.0, 0.0, 0.0]",
    );
    assert_ne!(level, text);
    let urdf = std::fs::read_to_string("../../robots/remus100.urdf").unwrap();
    let robot = Robot::from_strs(
        &urdf,
        std::path::Path::new("remus100.urdf"),
        &level,
        std::path::Path::new("remus100.hydro.toml"),
        "test",
    )
    .unwrap();
    assert!(LinearDamping::for_robot(&robot, fossen_damping()).is_none());
    let no_ratios = DampingTimes {
        roll_pitch_ratio: [0.0, 0.0],
        ..fossen_damping()
    };
    assert!(LinearDamping::for_robot(&robot, no_ratios).is_some());
}

#[test]
fn hull_lift_and_drag_follow_the_wing_of_beard_and_mclain() {
    let robot = remus();
    let kin = Kinematics::new(&robot);
    let model = BodyLiftDrag::for_robot(&robot, 0.7, 0.42, 0.7);
    let s = 0.7 * L * D;
    let cd0 = 0.42 * PI * (D / 2.0).powi(2) / s;
    assert!(close(model.parasitic_drag, cd0, 1e-12));
    assert!(wrench(&model, &robot, &kin, &body([0.0; 3], [0.0; 3])) == Wrench::zero());
    // At u = 2 m/s, w = 0.2 m/s (velocities at CO: no rotation here).
    let (u, w) = (2.0, 0.2);
    let alpha = f64::atan2(w, u);
    let ar = D * D / s;
    let cl = PI * ar / (1.0 + (1.0 + (ar / 2.0).powi(2)).sqrt()) * alpha;
    let cd = cd0 + cl * cl / (PI * 0.7 * ar);
    let q = 0.5 * RHO * (u * u + w * w) * s;
    let x = alpha.cos() * (-q * cd) - alpha.sin() * (-q * cl);
    let z = alpha.sin() * (-q * cd) + alpha.cos() * (-q * cl);
    let got = wrench(&model, &robot, &kin, &body([u, 0.0, w], [0.0; 3]));
    assert!(
        close(got.force.x, x, 1e-12) && close(got.force.z, z, 1e-12),
        "{got:?}"
    );
    assert!(got.force.z < 0.0, "the hull resists heave");
    // Applied at CO, 0.02 m above the centre of mass: a pitch moment z_b X only.
    assert!(close(got.torque.y, ZB * x, 1e-12) && got.torque.x == 0.0 && got.torque.z == 0.0);
    // Sway adds to the speed, not to the angle of attack.
    let swaying = wrench(&model, &robot, &kin, &body([u, 0.3, w], [0.0; 3]));
    let scale = (u * u + 0.09 + w * w) / (u * u + w * w);
    assert!(close(swaying.force.x, x * scale, 1e-12));
}

#[test]
fn cross_flow_drag_sums_hoerners_strips() {
    let robot = remus();
    let kin = Kinematics::new(&robot);
    let cd = 1.1977288343558283;
    let strips = |n: usize, rule: StripRule| CrossFlowDrag {
        length_m: L,
        height_m: D,
        section_drag_coefficient: cd,
        strips: n,
        rule,
        centre_m: Vec3::new(0.0, 0.0, ZB),
    };
    let k = 0.5 * RHO * D * cd;
    // Pure sway: every strip meets v; Fossen's 21 stations of L/20 cover 1.05 L.
    let v = 0.1;
    for (rule, length) in [(StripRule::Midpoint, L), (StripRule::Fossen, 1.05 * L)] {
        let w = wrench(
            &strips(20, rule),
            &robot,
            &kin,
            &body([1.0, v, 0.0], [0.0; 3]),
        );
        assert!(
            close(w.force.y, -k * v * v * length, 1e-12),
            "{rule:?} {w:?}"
        );
        assert!(w.torque.z.abs() < 1e-15, "{rule:?} {w:?}");
        // At CO, above the centre of mass: a roll moment -z_b Y.
        assert!(close(w.torque.x, -ZB * w.force.y, 1e-12));
    }
    // Pure yaw: no net force, and the moment -k r|r| integral of x^2 |x| = L^4/32.
    let r = 0.3;
    let fine = wrench(
        &strips(10_000, StripRule::Midpoint),
        &robot,
        &kin,
        &body([0.0; 3], [0.0, 0.0, r]),
    );
    assert!(fine.force.y.abs() < 1e-12);
    assert!(
        close(fine.torque.z, -k * r * r * L.powi(4) / 32.0, 1e-7),
        "{fine:?}"
    );
    // Fossen's sum at 20 strips, worked term by term.
    let dx = L / 20.0;
    let want: f64 = (0..=20)
        .map(|i| {
            let x = -L / 2.0 + i as f64 * dx;
            -k * x * (x * r).abs() * (x * r) * dx
        })
        .sum();
    let got = wrench(
        &strips(20, StripRule::Fossen),
        &robot,
        &kin,
        &body([0.0; 3], [0.0, 0.0, r]),
    );
    assert!(close(got.torque.z, want, 1e-12), "{got:?} {want}");
    // Mirror: the opposite sway and yaw give the opposite force and yaw moment.
    let a = wrench(
        &strips(20, StripRule::Fossen),
        &robot,
        &kin,
        &body([1.0, 0.05, 0.0], [0.0, 0.0, 0.2]),
    );
    let b = wrench(
        &strips(20, StripRule::Fossen),
        &robot,
        &kin,
        &body([1.0, -0.05, 0.0], [0.0, 0.0, -0.2]),
    );
    assert!(close(a.force.y, -b.force.y, 1e-12) && close(a.torque.z, -b.torque.z, 1e-12));
}

#[test]
fn control_surfaces_lift_with_the_deflection_and_drag_with_its_square() {
    let robot = remus();
    let mut kin = Kinematics::new(&robot);
    let model = ControlSurfaceForces;
    let rudder = robot.joint_id("rudder").unwrap();
    let stern = robot.joint_id("stern_plane").unwrap();
    let straight = body([2.0, 0.0, 0.0], [0.0; 3]);
    assert!(
        wrench(&model, &robot, &kin, &straight) == Wrench::zero(),
        "no deflection, no force"
    );
    let deflect = |kin: &mut Kinematics, joint: tursiops_robot::JointId, delta: f64| {
        let mut motions = vec![JointMotion::default(); robot.joints().len()];
        motions[joint.0].angle_rad = delta;
        kin.update(&robot, &motions);
    };
    // Rudder at 0.1 rad, u = 2 m/s: Fossen's Y_r = -rho U^2 A_r C_L delta / 2 in NED (to
    // port, +y here), X_r = -rho U^2 A_r C_L delta^2 / 2, at x = -a, 0.02 m above the
    // centre of mass.
    deflect(&mut kin, rudder, 0.1);
    let q = 0.5 * RHO * 4.0 * 0.0133 * 0.5;
    let w = wrench(&model, &robot, &kin, &straight);
    assert!(
        close(w.force.y, q * 0.1, 1e-12) && close(w.force.x, -q * 0.01, 1e-12),
        "{w:?}"
    );
    assert!(w.force.z.abs() < 1e-15);
    let r = Vec3::new(-0.8, 0.0, ZB);
    let t = r.cross(&w.force);
    assert!((w.torque - t).norm() < 1e-12, "{w:?}");
    assert!(
        w.torque.z < 0.0,
        "trailing edge to starboard: the bow turns to starboard"
    );
    // The speed is the one in the plane normal to the hinge: sway counts, heave does not.
    let swaying = wrench(&model, &robot, &kin, &body([2.0, 0.5, 0.7], [0.0; 3]));
    assert!(
        close(swaying.force.y, q * 0.1 * (4.25 / 4.0), 1e-12),
        "{swaying:?}"
    );
    // Stern planes at 0.1 rad: up at the tail (Fossen's Z_s < 0 in NED), nose down.
    deflect(&mut kin, rudder, 0.0);
    deflect(&mut kin, stern, 0.1);
    let q = 0.5 * RHO * 4.0 * 0.0133 * 0.7;
    let w = wrench(&model, &robot, &kin, &straight);
    assert!(
        close(w.force.z, q * 0.1, 1e-12) && close(w.force.x, -q * 0.01, 1e-12),
        "{w:?}"
    );
    assert!(w.torque.y > 0.0, "REP-103 pitch positive is nose down");
}

#[test]
fn the_propeller_thrusts_with_fossens_linear_coefficients() {
    let robot = remus();
    let mut kin = Kinematics::new(&robot);
    let model = PropellerForces;
    let joint = robot.joint_id("propeller").unwrap();
    let spin = |kin: &mut Kinematics, rpm: f64| {
        let mut motions = vec![JointMotion::default(); robot.joints().len()];
        motions[joint.0].rate_rad_s = rpm * TAU / 60.0;
        kin.update(&robot, &motions);
    };
    let dp: f64 = 0.14;
    let n = 1525.0 / 60.0;
    assert!(wrench(&model, &robot, &kin, &body([1.0, 0.0, 0.0], [0.0; 3])) == Wrench::zero());
    // Bollard pull: K_T0 and K_Q0; the hull feels (1 - t) T, a tenth of Q rolls it.
    spin(&mut kin, 1525.0);
    let w = wrench(&model, &robot, &kin, &body([0.0; 3], [0.0; 3]));
    let thrust = RHO * dp.powi(4) * 0.4566 * n * n;
    let torque = RHO * dp.powi(5) * 0.0700 * n * n;
    assert!(close(w.force.x, 0.9 * thrust, 1e-12), "{w:?}");
    assert!(close(w.torque.x, 0.1 * torque, 1e-12), "{w:?}");
    // At the fit's advance ratio (V_a = J n D, U = V_a / 0.944), the fit's coefficients.
    let u = 0.6632 * n * dp / 0.944;
    let w = wrench(&model, &robot, &kin, &body([u, 0.0, 0.0], [0.0; 3]));
    assert!(
        close(w.force.x, 0.9 * RHO * dp.powi(4) * 0.1798 * n * n, 1e-12),
        "{w:?}"
    );
    assert!(
        close(w.torque.x, 0.1 * RHO * dp.powi(5) * 0.0312 * n * n, 1e-12),
        "{w:?}"
    );
    // The thrust acts on the axis at the tail, 0.02 m above the centre of mass.
    assert!(close(w.torque.y, ZB * w.force.x, 1e-12));
    // Reverse: the bollard coefficients, whatever the speed.
    spin(&mut kin, -1000.0);
    let w = wrench(&model, &robot, &kin, &body([u, 0.0, 0.0], [0.0; 3]));
    let nr: f64 = -1000.0 / 60.0;
    assert!(close(
        w.force.x,
        0.9 * RHO * dp.powi(4) * 0.4566 * nr.abs() * nr,
        1e-12
    ));
}
