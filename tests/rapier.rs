#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The rapier backend through the facade: a Pattern III turn against the native RK4, and
//! a long run inside the paper's tank.
#![cfg(feature = "rapier")]

use tursiops::dynamics::{IntegratorKind, State};
use tursiops::gait::PatternGait;
use tursiops::hydro::ModelSpec;
use tursiops::rapier::{RapierOptions, RapierSimulator, Tank};
use tursiops::robot::Robot;
use tursiops::{GaitParams, Pattern, Simulation};

#[test]
fn rapier_and_rk4_agree_on_a_pattern_iii_turn_at_30_degrees() {
    let gait = GaitParams {
        pattern: Pattern::HeadOffset,
        head_offset_rad: 30f64.to_radians(),
        ..GaitParams::default()
    };
    let run = |kind| {
        Simulation::dolphin()
            .unwrap()
            .gait(gait)
            .integrator(kind)
            .duration_s(150.0)
            .run()
            .unwrap()
            .metrics
    };
    let native = run(IntegratorKind::Rk4);
    let rapier = run(IntegratorKind::Rapier);
    assert!(native.settled && rapier.settled);
    let yaw = (rapier.yaw_rate_rad_s - native.yaw_rate_rad_s).abs() / native.yaw_rate_rad_s.abs();
    let radius = (rapier.radius_m - native.radius_m).abs() / native.radius_m;
    assert!(
        yaw < 0.03,
        "yaw rate {} vs {}",
        rapier.yaw_rate_rad_s,
        native.yaw_rate_rad_s
    );
    assert!(
        radius < 0.03,
        "radius {} vs {}",
        rapier.radius_m,
        native.radius_m
    );
}

#[test]
fn with_tank_walls_a_600_s_straight_run_stays_inside_the_tank() {
    let robot = Robot::dolphin().unwrap();
    let model = ModelSpec::paper().unwrap().build(&robot).unwrap();
    // Straight ahead at about 0.26 m/s: without walls it would leave the 6 m tank
    // within 15 s. With them it swims into the end wall and stays pressed against it.
    let gait = PatternGait::with_joints(
        &robot,
        GaitParams {
            pattern: Pattern::Straight,
            ..GaitParams::default()
        },
        &Default::default(),
    )
    .unwrap();
    let options = RapierOptions {
        dt_s: 4e-3,
        planar: true,
        tank: Some(Tank::paper()),
        ..RapierOptions::default()
    };
    let mut sim = RapierSimulator::new(&robot, &model, &gait, options, &State::rest()).unwrap();
    let mut travelled = 0.0;
    let mut last = sim.state().position();
    while sim.time_s() < 600.0 - 1e-9 {
        for _ in 0..25 {
            sim.step().unwrap();
        }
        assert!(
            sim.inside_tank(),
            "a link left the tank at t = {:.1} s",
            sim.time_s()
        );
        let p = sim.state().position();
        travelled += (p - last).norm();
        last = p;
    }
    // From the tank's centre to the end wall is 3 m, less the nose's 0.5 m ahead of the
    // centre of mass and the wall's contact.
    let x = sim.state().position().x;
    assert!(
        travelled > 2.3 && x > 2.3 && x < 3.0,
        "travelled {travelled} m, ended at x = {x} m"
    );
}

/// A gait that hides which joints it holds, so the rapier backend keeps every joint.
struct Opaque<'g>(&'g PatternGait);
impl tursiops::robot::JointTrajectory for Opaque<'_> {
    fn sample(&self, t_s: f64, out: &mut [tursiops::robot::JointMotion]) {
        self.0.sample(t_s, out);
    }
    fn period_s(&self) -> f64 {
        self.0.period_s()
    }
}

/// Rebuilding the world when ramped joints come to rest (Pattern IV: the head at its
/// offset and the swings at eq. 22's posture, at the end of the 2 s ramp), with their
/// links merged, changes only rapier's first-order discretisation: 6-DOF runs with and
/// without it differ by O(dt), halving with dt, and by less than 1e-4 at dt = 1 ms.
#[test]
fn rebuilding_when_ramped_joints_come_to_rest_leaves_the_motion_unchanged() {
    use tursiops::robot::JointTrajectory;
    let robot = Robot::dolphin().unwrap();
    let model = ModelSpec::paper().unwrap().build(&robot).unwrap();
    let gait = PatternGait::new(
        &robot,
        GaitParams {
            pattern: Pattern::HeadAndFins,
            head_offset_rad: 30f64.to_radians(),
            ..GaitParams::default()
        },
    )
    .unwrap();
    let head = robot.joint_id("head_yaw").unwrap();
    assert_eq!(gait.held_from(head), Some((2.0, 30f64.to_radians())));
    let run = |gait: &dyn JointTrajectory, dt_s: f64| {
        let options = RapierOptions {
            dt_s,
            ..RapierOptions::default()
        };
        let mut sim = RapierSimulator::new(&robot, &model, gait, options, &State::rest()).unwrap();
        for _ in 0..(5.0 / dt_s).round() as usize {
            sim.step().unwrap();
        }
        assert!(sim.state().position().norm() > 0.3, "it swam");
        sim.state()
    };
    let gap = |dt: f64| (run(&gait, dt).0 - run(&Opaque(&gait), dt).0).abs().max();
    let (coarse, fine) = (gap(1e-3), gap(0.5e-3));
    assert!(coarse < 1e-4, "{coarse:e}");
    let order = coarse / fine;
    assert!((1.5..2.5).contains(&order), "{coarse:e} -> {fine:e}");
}
