//! The REMUS 100 from its files against Fossen's Python Vehicle Simulator: the turning
//! circle at a held rudder of 5, 10 and 15 deg with the propeller at 1525 rpm
//! (`reference/remus100-fossen.toml`, made by `scripts/fossen/remus_turning_circle.py`
//! from his code; the simulator is not a dependency). Fossen integrates with Euler's
//! method at 0.005 s; here RK4 at 0.01 s, 6-DOF, 300 s from rest, as his runs.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::{DynamicsOptions, JointHold, ModelSpec, Record, Robot, Simulation};

const DT_S: f64 = 0.01;

struct Turn {
    rudder_deg: f64,
    yaw_rate_rad_s: f64,
    speed_m_s: f64,
    radius_m: f64,
    pitch_deg: f64,
    time_to_90_deg_s: f64,
    tactical_diameter_m: f64,
}

fn reference() -> Vec<Turn> {
    let text = std::fs::read_to_string("reference/remus100-fossen.toml").unwrap();
    let table: toml::Table = toml::from_str(&text).unwrap();
    let f = |t: &toml::Value, k: &str| t.get(k).and_then(toml::Value::as_float).unwrap();
    table["turn"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| Turn {
            rudder_deg: f(t, "rudder_deg"),
            yaw_rate_rad_s: f(t, "yaw_rate_rad_s"),
            speed_m_s: f(t, "speed_m_s"),
            radius_m: f(t, "radius_m"),
            pitch_deg: f(t, "pitch_deg"),
            time_to_90_deg_s: f(t, "time_to_90_deg_s"),
            tactical_diameter_m: f(t, "tactical_diameter_m"),
        })
        .collect()
}

/// The turn at `rudder_deg`: yaw rate (Fossen's sign: positive to starboard), radius,
/// speed, steady pitch (positive nose up), time to 90 deg and tactical diameter.
fn turn(rudder_deg: f64) -> [f64; 6] {
    turn_of(Robot::load("robots/remus100.urdf").unwrap(), rudder_deg)
}

fn turn_of(robot: Robot, rudder_deg: f64) -> [f64; 6] {
    let model = ModelSpec::load(robot.model_path().unwrap())
        .unwrap()
        .build(&robot)
        .unwrap();
    let rudder = robot.joint_id("rudder").unwrap();
    let result = Simulation::new(robot, Box::new(model))
        .hold(rudder, JointHold::Angle(rudder_deg.to_radians()))
        .dynamics(DynamicsOptions {
            planar: false,
            ..DynamicsOptions::default()
        })
        .record(Record {
            attitude: true,
            ..Record::default()
        })
        .dt_s(DT_S)
        .duration_s(300.0)
        .run()
        .unwrap();
    let m = result.metrics;
    assert!(m.settled, "the {rudder_deg} deg turn did not settle");
    let t = &result.trajectory;
    // Fossen's steady window: the last 60 s.
    let from = t.t_s.partition_point(|&s| s < 240.0);
    let pitch = &t.pitch_rad[from..];
    // REP-103 pitch is positive nose down; Fossen's (NED) positive nose up.
    let pitch_up_deg = -(pitch.iter().sum::<f64>() / pitch.len() as f64).to_degrees();
    [
        -m.yaw_rate_rad_s,
        m.radius_m,
        m.speed_m_s,
        pitch_up_deg,
        m.time_to_90_deg_s.unwrap(),
        m.tactical_diameter_m.unwrap(),
    ]
}

#[test]
fn the_remus_turning_circle_matches_fossens_simulator() {
    let reference = reference();
    assert_eq!(reference.len(), 3);
    for r in &reference {
        let [yaw, radius, speed, pitch, t90, tactical] = turn(r.rudder_deg);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let what = format!(
            "rudder {} deg: yaw {yaw} ({}), radius {radius} ({}), speed {speed} ({}), pitch {pitch} ({}), t90 {t90} ({}), tactical {tactical} ({})",
            r.rudder_deg,
            r.yaw_rate_rad_s,
            r.radius_m,
            r.speed_m_s,
            r.pitch_deg,
            r.time_to_90_deg_s,
            r.tactical_diameter_m
        );
        // 2% on the steady turn, the pitch's sign and 10% of its size.
        assert!(rel(yaw, r.yaw_rate_rad_s) < 0.02, "{what}");
        assert!(rel(radius, r.radius_m) < 0.02, "{what}");
        assert!(rel(speed, r.speed_m_s) < 0.02, "{what}");
        assert!(
            pitch * r.pitch_deg > 0.0 && rel(pitch, r.pitch_deg) < 0.10,
            "{what}"
        );
        // The same equations: what is left is Euler's step against RK4's and the world
        // yaw rate here against the body's there (the vehicle rolls in the turn), a few
        // parts in a thousand; the transient metrics likewise.
        assert!(rel(yaw, r.yaw_rate_rad_s) < 0.005, "{what}");
        assert!(rel(radius, r.radius_m) < 0.005, "{what}");
        assert!(rel(speed, r.speed_m_s) < 0.002, "{what}");
        assert!(rel(pitch, r.pitch_deg) < 0.02, "{what}");
        assert!(rel(t90, r.time_to_90_deg_s) < 0.01, "{what}");
        assert!(rel(tactical, r.tactical_diameter_m) < 0.01, "{what}");
    }
}

/// A positive rudder turns the trailing edge to starboard and the vehicle to starboard
/// (a negative yaw rate in REP-103), a negative one to port. Only the propeller's torque,
/// which rolls the vehicle one way, tells the two apart: without it they mirror exactly.
#[test]
fn the_rudder_mirrors() {
    let right = turn(10.0);
    let left = turn(-10.0);
    assert!(right[0] > 0.05 && left[0] < -0.05, "{left:?} {right:?}");
    assert!(
        (left[0] + right[0]).abs() < 0.01 * right[0],
        "{left:?} {right:?}"
    );
    let urdf = std::fs::read_to_string("robots/remus100.urdf").unwrap();
    let hydro = std::fs::read_to_string("robots/remus100.hydro.toml").unwrap();
    let torque_free = hydro.replace("torque_factor = 0.1", "torque_factor = 0.0");
    assert_ne!(torque_free, hydro);
    let robot = |text: &str| {
        Robot::from_strs(
            &urdf,
            std::path::Path::new("robots/remus100.urdf"),
            text,
            std::path::Path::new("robots/remus100.hydro.toml"),
            "test",
        )
        .unwrap()
    };
    let right = turn_of(robot(&torque_free), 10.0);
    let left = turn_of(robot(&torque_free), -10.0);
    for i in 0..6 {
        let sign = if i == 0 { -1.0 } else { 1.0 };
        assert!(
            (left[i] - sign * right[i]).abs() < 1e-9 * right[i].abs().max(1.0),
            "{i}: {left:?} {right:?}"
        );
    }
}
