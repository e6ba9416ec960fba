//! `Simulation::explain`: the mean force of every component over the steady cycles, the
//! flow's numbers and the theories' validity notes, checked against physics worked by
//! hand.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::{Direction, GaitParams, ModelSpec, Pattern, Record, Robot, Simulation};

fn recorded(sim: Simulation) -> Simulation {
    sim.record(Record {
        forces: true,
        joints: true,
        ..Record::default()
    })
}

/// A model file under the checkout, `models/` or `tests/fixtures/models/`.
fn model(file: &str) -> ModelSpec {
    ModelSpec::load(format!("{}/{file}", env!("CARGO_MANIFEST_DIR"))).expect("model file")
}

/// Straight swimming in its steady state: the cycle-mean surge force of all components
/// is zero (no mean acceleration), while the thrust and the drag are each of order a
/// newton; the sway force and the yaw moment vanish too (mirror symmetry).
#[test]
fn straight_swimming_thrust_balances_drag() {
    let sim = recorded(Simulation::dolphin().unwrap().duration_s(80.0));
    let result = sim.run().unwrap();
    let why = sim.explain(&result).unwrap();
    let thrust: f64 = why.components.iter().map(|c| c.fx_n.max(0.0)).sum();
    let net: [f64; 3] = why.components.iter().fold([0.0; 3], |a, c| {
        [a[0] + c.fx_n, a[1] + c.fy_n, a[2] + c.mz_n_m]
    });
    assert!(thrust > 0.5, "{why:?}");
    assert!(
        net[0].abs() < 0.01 * thrust,
        "net surge {} of thrust {thrust}",
        net[0]
    );
    assert!(net[1].abs() < 1e-6 && net[2].abs() < 1e-6, "{net:?}");
    assert!(why.swims && why.validity.iter().all(|n| !n.contains("does not swim")));
}

/// In a steady turn the components sum to the centripetal force of the body and its
/// added mass: the planar sway equation `(m + a_22) dv/dt + (m + a_11) u r = Y` (Fossen
/// 2011, eq. 6.52) averaged over steady cycles, with `dv/dt` averaging to zero.
#[test]
fn in_a_steady_turn_the_side_force_is_centripetal() {
    let sim = recorded(
        Simulation::dolphin()
            .unwrap()
            .gait(GaitParams {
                pattern: Pattern::HeadOffset,
                direction: Direction::Left,
                head_offset_rad: 30f64.to_radians(),
                ..GaitParams::default()
            })
            .duration_s(150.0),
    );
    let result = sim.run().unwrap();
    let why = sim.explain(&result).unwrap();
    let side: f64 = why.components.iter().map(|c| c.fy_n).sum();
    let t = &result.trajectory;
    let [a, b] = why.window_s;
    let rows: Vec<usize> = (0..t.len())
        .filter(|&i| t.t_s[i] >= a - 1e-9 && t.t_s[i] < b - 1e-9)
        .collect();
    let ur: f64 = rows.iter().map(|&i| t.u_m_s[i] * t.r_rad_s[i]).sum::<f64>() / rows.len() as f64;
    let robot = Robot::dolphin().unwrap();
    let m = robot.rigid_body().mass_kg + robot.added_mass().diagonal[0];
    let want = m * ur;
    assert!(want > 0.1, "{want}");
    assert!(
        (side - want).abs() < 0.03 * want,
        "side force {side} N, (m + a_11) <u r> = {want} N"
    );
}

/// The fluke's numbers by hand: it beats at the gait's 1 Hz; its trailing edge, 0.30 m
/// behind the caudal joint (centroid 0.225 m plus half the 0.15 m chord), sweeps
/// `2 x 0.30 sin(amplitude)` peak to peak; St and k follow from the mean speed.
#[test]
fn the_flukes_strouhal_number_and_reduced_frequency_are_the_hand_values() {
    let amplitude = 8f64.to_radians();
    let sim = recorded(
        Simulation::dolphin()
            .unwrap()
            .gait(GaitParams {
                caudal_amplitude_rad: amplitude,
                ..GaitParams::default()
            })
            .duration_s(80.0),
    );
    let result = sim.run().unwrap();
    let why = sim.explain(&result).unwrap();
    let c = why.flow.caudal.expect("the fluke beats");
    let excursion = 2.0 * 0.30 * amplitude.sin();
    let u = why.flow.speed_m_s;
    assert!((c.frequency_hz - 1.0).abs() < 1e-9, "{c:?}");
    assert!(
        (c.excursion_m - excursion).abs() < 1e-4 * excursion,
        "{c:?} vs {excursion}"
    );
    assert!(
        (c.strouhal - excursion / u).abs() < 1e-3 * c.strouhal,
        "{c:?}"
    );
    assert!(
        (c.reduced_frequency - std::f64::consts::PI * 0.15 / u).abs() < 1e-9,
        "{c:?}"
    );
    // The pectoral fins are held in the straight gait: no beat.
    assert!(why.flow.pectoral.is_none(), "{:?}", why.flow.pectoral);
    let nu = Robot::dolphin().unwrap().fluid().kinematic_viscosity_m2_s;
    assert!((why.flow.reynolds - u * 1.011 / nu).abs() < 1e-6 * why.flow.reynolds);
}

/// Taylor's resistive fluke pivoting about its leading edge makes no mean thrust: the
/// robot does not swim, has no radius, and the notes say why with the numbers.
#[test]
fn the_resistive_robot_does_not_swim_and_has_no_radius() {
    let robot = Robot::dolphin().unwrap();
    let m = model("tests/fixtures/models/resistive.toml")
        .build(&robot)
        .unwrap();
    let sim = recorded(
        Simulation::new(robot, Box::new(m))
            .gait(GaitParams {
                pattern: Pattern::HeadOffset,
                head_offset_rad: 30f64.to_radians(),
                ..GaitParams::default()
            })
            .duration_s(300.0),
    );
    let result = sim.run().unwrap();
    let why = sim.explain(&result).unwrap();
    assert!(
        !why.swims && result.metrics.speed_m_s < 1e-3,
        "{:?}",
        result.metrics
    );
    assert!(
        result.metrics.radius_m.is_infinite(),
        "{:?}",
        result.metrics
    );
    let c = why.flow.caudal.expect("the fluke still beats");
    assert!(c.strouhal.is_infinite() && c.reduced_frequency.is_infinite());
    // pi c / (C_D A) with c 0.15 m, C_D 1.28 and the fluke's excursion.
    let ratio = std::f64::consts::PI * 0.15 / (1.28 * c.excursion_m);
    let shown = tursiops::hydro::validity::shown(ratio);
    assert!(
        why.validity.iter().any(|n| n.contains("does not swim")),
        "{:?}",
        why.validity
    );
    assert!(
        why.validity
            .iter()
            .any(|n| n.starts_with("resistive") && n.contains(&format!("{shown} times its drag"))),
        "{:?} (want {shown})",
        why.validity
    );
}

/// A run recorded without forces and joints cannot be explained, and says what to record.
#[test]
fn explain_needs_forces_and_joints_recorded() {
    let sim = Simulation::dolphin().unwrap().duration_s(5.0);
    let result = sim.run().unwrap();
    let e = sim.explain(&result).unwrap_err().to_string();
    assert!(e.contains("forces") && e.contains("joints"), "{e}");
}

/// A robot under no forces at all (`--model none`) is explained too: no components, and
/// it does not swim.
#[test]
fn a_model_without_components_is_explained() {
    let sim = recorded(Simulation::new(Robot::dolphin().unwrap(), Box::new(())).duration_s(5.0));
    let result = sim.run().unwrap();
    let why = sim.explain(&result).unwrap();
    assert!(why.components.is_empty() && !why.swims, "{why:?}");
}
