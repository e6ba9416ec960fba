//! The force-free Kirchhoff body: conservation laws and the cost of the paper's truncation.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use nalgebra::{Matrix6, UnitQuaternion};
use tursiops_dynamics::{
    BodyDynamics, DynamicsOptions, FreeBody, Rk4, State, integrate, kirchhoff_derivative,
};
use tursiops_robot::{Robot, Vec3};

fn dolphin_dynamics(options: DynamicsOptions) -> BodyDynamics {
    BodyDynamics::from_robot(&Robot::dolphin().unwrap(), options).unwrap()
}

fn coast(dynamics: BodyDynamics, s0: State, dt: f64, steps: usize) -> State {
    let mut sys = FreeBody { dynamics };
    let mut y = s0.0;
    integrate(&mut sys, &mut Rk4, &mut y, 0.0, dt, steps, |_, _, _| {}).unwrap();
    State(y)
}

#[test]
fn force_free_body_conserves_energy_and_impulse() {
    let d = dolphin_dynamics(DynamicsOptions::default());
    let s0 = State::new(
        Vec3::new(0.1, -0.2, 0.3),
        UnitQuaternion::from_euler_angles(0.2, -0.1, 0.5),
        Vec3::new(0.3, 0.1, -0.05),
        Vec3::new(0.2, -0.3, 0.4),
    );
    let e0 = d.kinetic_energy(&s0.linear_velocity(), &s0.angular_velocity());
    let (p0, l0) = d.world_impulse(&s0);
    let s1 = coast(d.clone(), s0, 1e-3, 20_000);
    let e1 = d.kinetic_energy(&s1.linear_velocity(), &s1.angular_velocity());
    let (p1, l1) = d.world_impulse(&s1);
    assert!(((e1 - e0) / e0).abs() < 1e-9, "energy {e0} -> {e1}");
    assert!(
        (p1 - p0).norm() / p0.norm() < 1e-9,
        "linear impulse {p0:?} -> {p1:?}"
    );
    assert!(
        (l1 - l0).norm() / l0.norm() < 1e-9,
        "angular impulse {l0:?} -> {l1:?}"
    );
}

#[test]
fn without_munk_moment_energy_is_not_conserved() {
    let d = dolphin_dynamics(DynamicsOptions {
        munk_moment: false,
        planar: false,
    });
    let s0 = State::new(
        Vec3::zeros(),
        UnitQuaternion::identity(),
        Vec3::new(0.3, 0.1, 0.0),
        Vec3::new(0.0, 0.0, 0.2),
    );
    let e0 = d.kinetic_energy(&s0.linear_velocity(), &s0.angular_velocity());
    let s1 = coast(d.clone(), s0, 1e-3, 10_000);
    let e1 = d.kinetic_energy(&s1.linear_velocity(), &s1.angular_velocity());
    assert!(
        ((e1 - e0) / e0).abs() > 1e-3,
        "energy {e0} -> {e1} should drift without the Munk moment"
    );
}

#[test]
fn planar_mode_keeps_the_body_in_the_plane() {
    let d = dolphin_dynamics(DynamicsOptions {
        munk_moment: true,
        planar: true,
    });
    let s0 = State::new(
        Vec3::zeros(),
        UnitQuaternion::identity(),
        Vec3::new(0.3, 0.05, 0.0),
        Vec3::new(0.0, 0.0, 0.3),
    );
    let s1 = coast(d.clone(), s0, 1e-3, 5_000);
    assert_eq!(s1.position().z, 0.0);
    let (r, p, _) = s1.attitude().euler_angles();
    assert_eq!((r, p), (0.0, 0.0));
    let e0 = d.kinetic_energy(&s0.linear_velocity(), &s0.angular_velocity());
    let e1 = d.kinetic_energy(&s1.linear_velocity(), &s1.angular_velocity());
    assert!(((e1 - e0) / e0).abs() < 1e-9);
}

#[test]
fn indefinite_mass_matrix_is_rejected() {
    let mut m = Matrix6::identity();
    m[(2, 2)] = -1.0;
    assert!(BodyDynamics::new(m, Matrix6::zeros(), DynamicsOptions::default()).is_err());
}

#[test]
fn divergence_is_reported_with_time_and_variable() {
    // An absurd angular velocity trips the runaway bound at once.
    let d = dolphin_dynamics(DynamicsOptions::default());
    let s0 = State::new(
        Vec3::zeros(),
        UnitQuaternion::identity(),
        Vec3::zeros(),
        Vec3::new(0.0, 0.0, 5e3),
    );
    let mut sys = FreeBody { dynamics: d };
    let mut y = s0.0;
    let err = integrate(&mut sys, &mut Rk4, &mut y, 0.0, 1e-3, 10, |_, _, _| {}).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("t = 0.000000 s") && msg.contains("yaw rate r"),
        "{msg}"
    );
}

/// The planar mode's kinematics (`dx/dt = R v`, `dq/dt = q (0, omega) / 2` with the zero
/// terms dropped) are the 6-DOF formulas' to the bit on planar states: headings in every
/// quadrant, both turning senses, the stored quaternion slightly off unit length as the
/// integrators leave it between normalisations; and the planar accelerations are
/// passed through with heave, roll and pitch exactly zero.
#[test]
fn planar_kinematics_are_the_general_formulas_bit_for_bit() {
    let full = dolphin_dynamics(DynamicsOptions {
        planar: false,
        ..DynamicsOptions::default()
    });
    let planar = dolphin_dynamics(DynamicsOptions {
        planar: true,
        ..DynamicsOptions::default()
    });
    let wrench = tursiops_hydro::Wrench {
        force: Vec3::new(0.7, -0.3, 0.0),
        torque: Vec3::new(0.0, 0.0, 0.05),
    };
    for (k, heading) in [-3.0, -1.7, -0.4, 0.0, 0.9, 2.2, 3.1]
        .into_iter()
        .enumerate()
    {
        for (u, v, r) in [(0.3, 0.02, 0.2), (-0.1, -0.05, -0.4), (0.0, 0.0, 0.0)] {
            let mut s = State::new(
                Vec3::new(1.5, -0.7, 0.0),
                UnitQuaternion::from_axis_angle(&Vec3::z_axis(), heading),
                Vec3::new(u, v, 0.0),
                Vec3::new(0.0, 0.0, r),
            );
            // Off unit length by a few ulp, as between two normalisations.
            let stretch = 1.0 + (k as f64) * 3.0 * f64::EPSILON;
            s.0[3] *= stretch;
            s.0[6] *= stretch;
            let general = kirchhoff_derivative(&full, &s, &wrench);
            let got = kirchhoff_derivative(&planar, &s, &wrench);
            for i in [0, 1, 3, 6] {
                assert_eq!(
                    got[i].to_bits(),
                    general[i].to_bits(),
                    "component {i}, heading {heading}, (u, v, r) = ({u}, {v}, {r})"
                );
            }
            for i in [2, 4, 5, 9, 10, 11] {
                assert_eq!(got[i], 0.0, "component {i}");
            }
            let (dv, dw) =
                planar.accelerations(&s.linear_velocity(), &s.angular_velocity(), &wrench);
            assert_eq!((got[7], got[8], got[12]), (dv.x, dv.y, dw.z));
        }
    }
}
