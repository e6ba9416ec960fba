//! `Simulation::stability` (the linearised cycle-averaged surge-sway-yaw equations) agrees
//! with what a kicked straight run does.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::Simulation;

/// `spec` on `robot`, planar, with the Munk moment, at a 2 ms step.
fn planar(robot: &tursiops::Robot, spec: &tursiops::ModelSpec) -> Simulation {
    Simulation::new(robot.clone(), Box::new(spec.build(robot).unwrap()))
        .dynamics(tursiops::DynamicsOptions {
            munk_moment: true,
            planar: true,
        })
        .dt_s(2e-3)
}

#[test]
fn straight_swimming_equilibrium_is_straight_and_its_verdict_matches_a_kicked_run() {
    let s = Simulation::dolphin()
        .unwrap()
        .duration_s(60.0)
        .stability()
        .unwrap();
    let [u, v, r] = s.equilibrium;
    assert!(u > 0.05, "surge {u}");
    assert!(v.abs() < 1e-9 && r.abs() < 1e-9, "sway {v}, yaw rate {r}");
    assert_eq!(s.eigenvalues.len(), 3);
    assert!(
        s.eigenvalues
            .iter()
            .all(|z| z[0].is_finite() && z[1].is_finite())
    );
    // The criterion's sign is the sway-yaw pair's verdict (with Y_v, N_r < 0).
    let [y_v, _, _, n_r] = s.derivatives;
    assert!(y_v < 0.0 && n_r < 0.0, "{:?}", s.derivatives);
    // The components and the inertial terms add up to the total.
    for k in 0..4 {
        let sum: f64 = s.components.iter().map(|c| c.derivatives[k]).sum();
        assert!(
            (sum - s.derivatives[k]).abs() < 1e-5 * s.derivatives[k].abs().max(1.0),
            "derivative {k}: {sum} against {}",
            s.derivatives[k]
        );
    }
    // A kick of 0.005 rad/s from the equilibrium: it decays if stable, grows if not.
    let kick = 0.005;
    let m = Simulation::dolphin()
        .unwrap()
        .initial_twist([u, 0.0, 0.0, 0.0, 0.0, kick])
        .duration_s(240.0)
        .dt_s(2e-3)
        .run()
        .unwrap()
        .metrics;
    if s.stable {
        assert!(m.yaw_rate_rad_s.abs() < 0.5 * kick, "stable, but {m:?}");
    } else {
        assert!(m.yaw_rate_rad_s.abs() > 2.0 * kick, "unstable, but {m:?}");
    }
}

/// The positive control: a vertical fin aft of the centre of mass (a dorsal plate of
/// 0.08 m^2 at x = -0.45 m, as a real dolphin's dorsal fin and tail stock supply) gives a
/// restoring side force linear in the sideslip, and straight swimming becomes stable; a
/// kick then decays.
#[test]
fn a_vertical_fin_aft_makes_straight_swimming_stable() {
    let hydro = format!(
        "{}\n[[surface]]\nlink = \"body\"\nrole = \"dorsal\"\narea_m2 = 0.08\n\
         centroid_m = [-0.45, 0.0, 0.10]\nnormal = [0.0, 1.0, 0.0]\n\
         span_axis = [0.0, 0.0, 1.0]\nchord_m = 0.2\naspect_ratio = 2.0\n\
         reynolds_length_m = 0.2\n",
        tursiops::robot::DOLPHIN_HYDRO
    );
    let robot = tursiops::Robot::from_strs(
        tursiops::robot::DOLPHIN_URDF,
        std::path::Path::new("dolphin.urdf"),
        &hydro,
        std::path::Path::new("dolphin-with-dorsal-fin.hydro.toml"),
        "test",
    )
    .unwrap();
    let spec = tursiops::ModelSpec::paper().unwrap();
    let sim = || planar(&robot, &spec);
    let s = sim().duration_s(60.0).stability().unwrap();
    assert!(s.stable, "{:?}", s.eigenvalues);
    assert!(s.criterion > 0.0, "criterion {}", s.criterion);
    let dorsal = s
        .components
        .iter()
        .find(|c| c.name == "dorsal_lift")
        .expect("the dorsal fin's share");
    assert!(
        dorsal.derivatives[2] > 0.0,
        "dorsal N_v {:?}",
        dorsal.derivatives
    );
    let m = sim()
        .initial_twist([s.equilibrium[0], 0.0, 0.0, 0.0, 0.0, 0.05])
        .duration_s(120.0)
        .run()
        .unwrap()
        .metrics;
    assert!(m.yaw_rate_rad_s.abs() < 1e-3, "kick did not decay: {m:?}");
}

/// `models/hull.toml` (the consistent hull) is directionally stable, and a kicked straight
/// run decays at the rate of the linearisation's slowest eigenvalue.
#[test]
fn the_hull_models_kick_decays_at_its_slowest_eigenvalue() {
    let robot = tursiops::Robot::dolphin().unwrap();
    let spec = tursiops::ModelSpec::load(concat!(env!("CARGO_MANIFEST_DIR"), "/models/hull.toml"))
        .unwrap();
    let sim = || planar(&robot, &spec);
    let s = sim().duration_s(60.0).stability().unwrap();
    assert!(s.stable && s.criterion > 0.0, "{:?}", s.eigenvalues);
    let slowest = s
        .eigenvalues
        .iter()
        .map(|z| z[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let run = sim()
        .initial_twist([s.equilibrium[0], 0.0, 0.0, 0.0, 0.0, 0.02])
        .duration_s(40.0)
        .run()
        .unwrap();
    let (t, r) = (&run.trajectory.t_s, &run.trajectory.r_rad_s);
    // At whole gait cycles, once the faster modes (-0.44 and -1.39 1/s) have died away.
    let at = |time: f64| r[t.iter().position(|&x| x >= time - 1e-9).unwrap()];
    let (early, late) = (at(15.0), at(35.0));
    assert!(
        early > 0.0 && late > 0.0 && late < early,
        "{early} then {late}"
    );
    let rate = (late / early).ln() / 20.0;
    assert!(
        (rate - slowest).abs() < 0.1 * slowest.abs(),
        "the kick decays at {rate} 1/s, the slowest eigenvalue is {slowest}"
    );
}
