//! The Kirchhoff equations about the centre of mass, with the added mass given about the
//! hull's centre and Fossen's truncation of its Munk terms, against Fossen's own form of
//! the same vehicle written out independently: `M nu_dot + C(nu) nu = tau` about the
//! hull's centre `CO` with `M = H(r_bg)^T M_RB,CG H(r_bg) + M_A`,
//! `C = m2c(M_RB, nu) + m2c(M_A, nu)` (Fossen 2021, eqs. 3.29-3.34 and 6.43; `gnc.m2c`),
//! and, for the REMUS 100, the eight entries of `C_A` that `remus100.py` zeroes.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use nalgebra::{Matrix3, Matrix6, Vector6};
use tursiops_dynamics::{BodyDynamics, DynamicsOptions};
use tursiops_hydro::Wrench;
use tursiops_robot::{Robot, Vec3, prolate_spheroid_added_mass};

const ZB: f64 = 0.02;

fn skew(a: &Vec3) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

fn m2c(m: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let m = 0.5 * (m + m.transpose());
    let n1 = nu.fixed_rows::<3>(0).into_owned();
    let n2 = nu.fixed_rows::<3>(3).into_owned();
    let a = m.fixed_view::<3, 3>(0, 0) * n1 + m.fixed_view::<3, 3>(0, 3) * n2;
    let b = m.fixed_view::<3, 3>(3, 0) * n1 + m.fixed_view::<3, 3>(3, 3) * n2;
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(&a)));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-skew(&a)));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&b)));
    c
}

fn remus(zero_munk: bool) -> Robot {
    let urdf = std::fs::read_to_string("../../robots/remus100.urdf").unwrap();
    let hydro = std::fs::read_to_string("../../robots/remus100.hydro.toml").unwrap();
    let hydro = if zero_munk {
        hydro
    } else {
        hydro.replace("zero_munk_terms = true", "zero_munk_terms = false")
    };
    Robot::from_strs(
        &urdf,
        std::path::Path::new("remus100.urdf"),
        &hydro,
        std::path::Path::new("remus100.hydro.toml"),
        "test",
    )
    .unwrap()
}

/// Fossen's body-frame accelerations at CO, moved to the centre of mass.
fn fossen(zero_munk: bool, v_cg: Vec3, w: Vec3, wrench: &Wrench) -> (Vec3, Vec3) {
    let (m, ix, iy) = (31.029384975800248, 0.11201607976263891, 4.027769316783752);
    let r_bg = Vec3::new(0.0, 0.0, -ZB); // the centre of mass from CO, REP-103 axes
    let mut h = Matrix6::identity();
    h.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&skew(&r_bg).transpose());
    let mrb = h.transpose() * Matrix6::from_diagonal(&Vector6::new(m, m, m, ix, iy, iy)) * h;
    let [a1, a2, a3, a5, a6] = prolate_spheroid_added_mass(0.8, 0.095, 1026.0).unwrap();
    let ma = Matrix6::from_diagonal(&Vector6::new(a1, a2, a3, 0.3 * ix, a5, a6));
    let co = -r_bg;
    let v = v_cg + w.cross(&co);
    let nu = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
    let mut ca = m2c(&ma, &nu);
    if zero_munk {
        for (i, j) in [
            (4, 0),
            (0, 4),
            (4, 2),
            (2, 4),
            (5, 0),
            (0, 5),
            (5, 1),
            (1, 5),
        ] {
            ca[(i, j)] = 0.0;
        }
    }
    let c = m2c(&mrb, &nu) + ca;
    let torque_co = wrench.torque + r_bg.cross(&wrench.force);
    let tau = Vector6::new(
        wrench.force.x,
        wrench.force.y,
        wrench.force.z,
        torque_co.x,
        torque_co.y,
        torque_co.z,
    );
    let nu_dot = (mrb + ma).try_inverse().unwrap() * (tau - c * nu);
    let dv_co = nu_dot.fixed_rows::<3>(0).into_owned();
    let dw = nu_dot.fixed_rows::<3>(3).into_owned();
    (dv_co + dw.cross(&r_bg), dw)
}

#[test]
fn kirchhoff_about_the_centre_of_mass_is_fossens_model_about_the_hull_centre() {
    let wrench = Wrench {
        force: Vec3::new(3.0, -2.0, 1.5),
        torque: Vec3::new(0.2, -0.4, 0.7),
    };
    let states = [
        (Vec3::new(2.5, 0.1, -0.05), Vec3::new(0.02, -0.01, 0.1)),
        (Vec3::new(1.0, -0.4, 0.3), Vec3::new(-0.3, 0.2, -0.25)),
    ];
    for zero_munk in [false, true] {
        let robot = remus(zero_munk);
        let dynamics = BodyDynamics::from_robot(&robot, DynamicsOptions::default()).unwrap();
        assert_eq!(dynamics.zero_munk_terms(), zero_munk);
        for (v, w) in states {
            for load in [Wrench::zero(), wrench] {
                let (dv, dw) = dynamics.accelerations(&v, &w, &load);
                let (fv, fw) = fossen(zero_munk, v, w, &load);
                let scale = fv.norm().max(fw.norm());
                assert!(
                    (dv - fv).norm() < 1e-12 * scale && (dw - fw).norm() < 1e-12 * scale,
                    "zero_munk {zero_munk}: {dv:?} {dw:?} against {fv:?} {fw:?}"
                );
            }
        }
    }
}

/// Fossen zeroes the entries in transposed pairs, so `C_A` stays skew-symmetric and a
/// coasting body still keeps its kinetic energy; what changes is how sway and yaw feed
/// each other (the Munk moment), not the energy balance.
#[test]
fn the_truncation_keeps_the_free_bodys_energy_and_drops_the_munk_moment() {
    let (v, w) = (Vec3::new(2.0, 0.3, -0.2), Vec3::new(0.1, 0.05, 0.2));
    let mut yaw_accelerations = Vec::new();
    for zero_munk in [false, true] {
        let dynamics =
            BodyDynamics::from_robot(&remus(zero_munk), DynamicsOptions::default()).unwrap();
        let (dv, dw) = dynamics.accelerations(&v, &w, &Wrench::zero());
        // dE/dt = nu^T M nu_dot.
        let nu = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let nu_dot = Vector6::new(dv.x, dv.y, dv.z, dw.x, dw.y, dw.z);
        let power = nu.dot(&(dynamics.mass_matrix() * nu_dot));
        assert!(power.abs() < 1e-12, "zero_munk {zero_munk}: {power}");
        yaw_accelerations.push(dw.z);
    }
    // The full equations' Munk moment (M_A11 - M_A22) u v turns the nose of a body
    // sliding to port away from its velocity, to starboard (destabilising); without it
    // the yaw acceleration is a small fraction of that.
    let [full, truncated] = [yaw_accelerations[0], yaw_accelerations[1]];
    assert!(
        full < 0.0 && truncated.abs() < 0.01 * full.abs(),
        "{full} {truncated}"
    );
}
