//! Closed-loop control through the public API, as a robot project would use it: the
//! stepping simulation, joint commands and their limits, user-written and built-in
//! controllers.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use proptest::prelude::*;
use tursiops::control::{
    Commands, ControlInput, Controller, HeadingController, HeadingGains, JointCommand,
    WaypointController,
};
use tursiops::dynamics::{
    BodyDynamics, Dopri5, DynamicsOptions, Rk4, SemiImplicitEuler, Simulator, State, integrate,
};
use tursiops::metrics::heading_response;
use tursiops::robot::JointId;
use tursiops::{GaitParams, IntegratorKind, Pattern, PatternGait, Robot, Simulation};

fn pattern_iv() -> GaitParams {
    GaitParams {
        pattern: Pattern::HeadAndFins,
        head_offset_rad: 0.5,
        ..GaitParams::default()
    }
}

/// `run()` is the stepping loop: the same trajectory to the bit, for every native
/// integrator.
#[test]
fn run_is_the_stepping_loop_bit_for_bit() {
    for kind in [
        IntegratorKind::Rk4,
        IntegratorKind::Euler,
        IntegratorKind::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
        },
    ] {
        let sim = Simulation::dolphin()
            .unwrap()
            .gait(pattern_iv())
            .integrator(kind)
            .duration_s(8.0);
        let whole = sim.run().unwrap();
        let mut stepper = sim.start().unwrap();
        let mut steps = 0;
        while stepper.step().unwrap() {
            steps += 1;
        }
        assert_eq!(steps + 1, 400, "{kind:?}: 8 s at 50 Hz");
        // `result()` is `finish()` without ending the run.
        let copy = stepper.result().unwrap();
        let stepped = stepper.finish().unwrap();
        assert_eq!(copy.trajectory, stepped.trajectory, "{kind:?}");
        assert_eq!(copy.metrics, stepped.metrics, "{kind:?}");
        assert_eq!(copy.evaluations, stepped.evaluations, "{kind:?}");
        assert_eq!(whole.trajectory, stepped.trajectory, "{kind:?}");
        assert_eq!(whole.final_state, stepped.final_state, "{kind:?}");
        assert_eq!(whole.evaluations, stepped.evaluations, "{kind:?}");
    }
}

/// ... and the integrators' own loops over the right-hand side (what `run()` was before
/// the stepping simulation): the control ticks change nothing when nothing is commanded.
#[test]
fn run_equals_the_integrators_own_loops() {
    let robot = Robot::dolphin().unwrap();
    let model = tursiops::ModelSpec::paper().unwrap().build(&robot).unwrap();
    let gait = PatternGait::new(&robot, pattern_iv()).unwrap();
    let options = DynamicsOptions {
        munk_moment: true,
        planar: true,
    };
    let dynamics = BodyDynamics::from_robot(&robot, options).unwrap();
    let sim = |kind| {
        Simulation::dolphin()
            .unwrap()
            .gait(pattern_iv())
            .duration_s(5.0)
            .integrator(kind)
    };
    for (kind, fixed) in [(IntegratorKind::Rk4, true), (IntegratorKind::Euler, false)] {
        let mut native = Simulator::new(&robot, &model, &gait, dynamics.clone());
        let mut y = State::rest().0;
        if fixed {
            integrate(&mut native, &mut Rk4, &mut y, 0.0, 1e-3, 5000, |_, _, _| {}).unwrap();
        } else {
            integrate(
                &mut native,
                &mut SemiImplicitEuler,
                &mut y,
                0.0,
                1e-3,
                5000,
                |_, _, _| {},
            )
            .unwrap();
        }
        let r = sim(kind).run().unwrap();
        assert_eq!(r.final_state.0, y, "{kind:?}");
    }
    let mut native = Simulator::new(&robot, &model, &gait, dynamics);
    let mut y = State::rest().0;
    Dopri5::default()
        .integrate(&mut native, &mut y, 0.0, 0.01, 500, |_, _, _| {})
        .unwrap();
    let r = sim(IntegratorKind::Dopri5 {
        rtol: 1e-8,
        atol: 1e-10,
    })
    .run()
    .unwrap();
    assert_eq!(r.final_state.0, y, "dopri5");
}

/// A controller a user writes against the trait: bang-bang on the heading error with the
/// head alone.
struct BangBang {
    head: JointId,
    target_rad: f64,
    ticks: usize,
}

impl Controller for BangBang {
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
        self.ticks += 1;
        let e = tursiops::control::angle_difference(self.target_rad, input.heading_rad());
        commands.set(self.head, JointCommand::hold(0.5 * e.signum()));
    }
}

#[test]
fn a_users_controller_turns_the_robot_through_the_public_api() {
    let sim = Simulation::dolphin()
        .unwrap()
        .duration_s(60.0)
        .control_rate_hz(20.0);
    let head = sim.robot().joint_id("head_yaw").unwrap();
    for target in [1.0f64, -1.0] {
        let mut c = BangBang {
            head,
            target_rad: target,
            ticks: 0,
        };
        let r = sim.run_controlled(&mut c).unwrap();
        assert_eq!(c.ticks, 1200, "called at 20 Hz for 60 s");
        let end = *r.trajectory.yaw_rad.last().unwrap();
        assert!(
            (end - target).abs() < 0.15,
            "target {target}: heading {end}"
        );
        assert_eq!(r.clipped.total(), 0);
    }
}

#[test]
fn commands_beyond_the_limits_are_clipped_counted_and_held_at_the_limit() {
    let sim = Simulation::dolphin().unwrap().duration_s(4.0);
    let head = sim.robot().joint_id("head_yaw").unwrap();
    let mut run = sim.start().unwrap();
    // 115 deg against a limit of 40; 100 rad/s against 3.
    run.command(head, JointCommand::track(115f64.to_radians(), 100.0))
        .unwrap();
    while run.step().unwrap() {}
    let limit = 40f64.to_radians();
    let at = run.joints()[head.0];
    assert!((at.angle_rad - limit).abs() < 1e-9, "{}", at.angle_rad);
    assert_eq!(at.rate_rad_s, 0.0, "at rest against the stop");
    assert_eq!(run.clipped().angle, 1);
    assert_eq!(run.clipped().rate, 1);
    assert_eq!(run.finish().unwrap().clipped.total(), 2);
    // A command that is not finite is an error naming the joint.
    let mut run = sim.start().unwrap();
    let e = run
        .command(head, JointCommand::hold(f64::NAN))
        .unwrap_err()
        .to_string();
    assert!(e.contains("head_yaw"), "{e}");
}

#[test]
fn an_ideal_servo_slews_at_the_velocity_limit_and_a_lagged_one_follows_its_time_constant() {
    // Ideal: 0.6 rad at 3 rad/s takes 0.2 s.
    let sim = Simulation::dolphin()
        .unwrap()
        .duration_s(1.0)
        .control_rate_hz(10.0);
    let head = sim.robot().joint_id("head_yaw").unwrap();
    let mut run = sim.start().unwrap();
    run.command(head, JointCommand::hold(0.6)).unwrap();
    run.step().unwrap(); // 0.1 s
    assert!((run.joints()[head.0].angle_rad - 0.3).abs() < 1e-12);
    assert!((run.joints()[head.0].rate_rad_s - 3.0).abs() < 1e-12);
    run.step().unwrap();
    run.step().unwrap();
    assert!((run.joints()[head.0].angle_rad - 0.6).abs() < 1e-12);

    // A 0.1 s lag from the hydro file: 0.2 rad (2 rad/s at the start, under the limit)
    // is 0.2 (1 - 1/e) after one time constant.
    let hydro = tursiops::robot::DOLPHIN_HYDRO.to_string()
        + "\n[[servo]]\njoint = \"head_yaw\"\nlag_s = 0.1\n";
    let robot = Robot::from_strs(
        tursiops::robot::DOLPHIN_URDF,
        Path::new("dolphin.urdf"),
        &hydro,
        Path::new("dolphin.hydro.toml"),
        "test",
    )
    .unwrap();
    assert_eq!(robot.servo_lag_s(head), 0.1);
    let model = tursiops::ModelSpec::paper().unwrap().build(&robot).unwrap();
    let sim = Simulation::new(robot, Box::new(model))
        .duration_s(1.0)
        .control_rate_hz(10.0);
    let mut run = sim.start().unwrap();
    run.command(head, JointCommand::hold(0.2)).unwrap();
    run.step().unwrap();
    let want = 0.2 * (1.0 - (-1.0f64).exp());
    assert!((run.joints()[head.0].angle_rad - want).abs() < 1e-12);

    // A repeated or unknown servo is an error naming the key.
    for (extra, key) in [
        (
            "[[servo]]\njoint = \"nose\"\nlag_s = 0.1\n",
            "servo[0].joint",
        ),
        (
            "[[servo]]\njoint = \"caudal\"\nlag_s = -1\n",
            "servo[0].lag_s",
        ),
    ] {
        let hydro = tursiops::robot::DOLPHIN_HYDRO.to_string() + "\n" + extra;
        let e = Robot::from_strs(
            tursiops::robot::DOLPHIN_URDF,
            Path::new("dolphin.urdf"),
            &hydro,
            Path::new("dolphin.hydro.toml"),
            "test",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn a_reset_run_repeats_itself() {
    let sim = Simulation::dolphin().unwrap().duration_s(20.0);
    let mut c = HeadingController::new(sim.robot(), 1.0, HeadingGains::default()).unwrap();
    let mut run = sim.start().unwrap();
    run.run(&mut c).unwrap();
    let first = run.trajectory().clone();
    run.reset().unwrap();
    c.reset();
    assert_eq!(run.time_s(), 0.0);
    assert_eq!(run.trajectory().len(), 1);
    run.run(&mut c).unwrap();
    assert_eq!(&first, run.trajectory());
}

#[test]
fn the_library_refuses_a_step_too_coarse_for_the_gait() {
    let e = Simulation::dolphin()
        .unwrap()
        .dt_s(0.2)
        .duration_s(10.0)
        .run()
        .unwrap_err()
        .to_string();
    assert!(e.contains("dt_s") && e.contains("too coarse"), "{e}");
}

#[test]
fn recorded_columns_are_there_when_asked_for() {
    let sim = Simulation::dolphin()
        .unwrap()
        .gait(pattern_iv())
        .duration_s(3.0)
        .initial_position_m([1.0, -2.0])
        .initial_heading_rad(0.5)
        .record(tursiops::Record {
            attitude: true,
            joints: true,
            forces: true,
        });
    let r = sim.run().unwrap();
    let t = &r.trajectory;
    assert_eq!((t.x_m[0], t.y_m[0]), (1.0, -2.0));
    assert!((t.yaw_rad[0] - 0.5).abs() < 1e-12);
    assert_eq!(t.roll_rad.len(), t.len());
    assert!(t.roll_rad.iter().all(|r| *r == 0.0), "planar");
    let n = sim.robot().joints().len();
    assert_eq!(t.joint_angle_rad.len(), n);
    assert!(t.joint_angle_rad.iter().all(|c| c.len() == t.len()));
    let head = sim.robot().joint_id("head_yaw").unwrap();
    assert!((t.joint_angle_rad[head.0].last().unwrap() - 0.5).abs() < 1e-9);
    assert!(!t.forces.is_empty());
    assert!(t.forces.iter().all(|c| c.wrench.len() == t.len()));
}

/// The `--heading-deg 90` case of the CLI, and its mirror image.
#[test]
fn a_heading_change_settles_without_overshoot_and_mirrors() {
    let sim = Simulation::dolphin().unwrap().duration_s(120.0);
    let response = |deg: f64| {
        let target = deg.to_radians();
        let mut c = HeadingController::new(sim.robot(), target, HeadingGains::default()).unwrap();
        let r = sim.run_controlled(&mut c).unwrap();
        let t = &r.trajectory;
        heading_response(&t.t_s, &t.yaw_rad, target, 3f64.to_radians())
    };
    let left = response(90.0);
    let right = response(-90.0);
    assert!(left.final_error_rad.abs() < 3f64.to_radians(), "{left:?}");
    assert!(left.overshoot_rad < 20f64.to_radians(), "{left:?}");
    let (ls, rs) = (
        left.settling_time_s.unwrap(),
        right.settling_time_s.unwrap(),
    );
    assert!((ls - rs).abs() <= 0.01 * ls, "{ls} against {rs}");
    assert!((left.overshoot_rad - right.overshoot_rad).abs() <= 0.01 * left.overshoot_rad);
    assert!((left.final_error_rad + right.final_error_rad).abs() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, .. ProptestConfig::default() })]

    /// Every heading is reached and held: within 3 deg over the last 20 s of 150.
    #[test]
    fn every_heading_is_reached_and_held(deg in -180.0f64..180.0) {
        let sim = Simulation::dolphin().unwrap().duration_s(150.0);
        let target = deg.to_radians();
        let mut c = HeadingController::new(sim.robot(), target, HeadingGains::default()).unwrap();
        let r = sim.run_controlled(&mut c).unwrap();
        let t = &r.trajectory;
        for (time, yaw) in t.t_s.iter().zip(&t.yaw_rad) {
            if *time >= 130.0 {
                let e = tursiops::control::angle_difference(target, *yaw);
                prop_assert!(e.abs() < 3f64.to_radians(), "{deg} deg: error {} deg at {time} s", e.to_degrees());
            }
        }
    }
}

#[test]
fn the_square_course_is_done_inside_the_paper_tank() {
    let sim = Simulation::dolphin().unwrap().duration_s(300.0);
    let course = [[2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [0.0, 0.0]];
    let mut c =
        WaypointController::new(sim.robot(), &course, 0.3, 1.0, HeadingGains::default()).unwrap();
    let mut run = sim.start().unwrap();
    while !run.is_finished() && !c.is_done() {
        run.control(&mut c).unwrap();
        run.step().unwrap();
    }
    let status = c.status();
    assert_eq!(status.reached, 4, "{status:?}");
    let t = run.trajectory();
    let span = |v: &[f64]| {
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    assert!(span(&t.x_m) < 6.0 && span(&t.y_m) < 4.0);
}

/// Every gait still works through the control path: the standard Pattern IV gait as an
/// open-loop controller, each joint through its servo at 50 Hz, turns as the gait driving
/// the joints directly does.
#[test]
fn a_gait_through_the_servos_turns_as_the_gait_itself() {
    let gait = tursiops::work_precision::standard_gait();
    let sim = Simulation::dolphin().unwrap().gait(gait).duration_s(60.0);
    let direct = sim.run().unwrap().metrics;
    let mut open =
        tursiops::control::OpenLoop::new(sim.robot(), PatternGait::new(sim.robot(), gait).unwrap());
    let through = sim.run_controlled(&mut open).unwrap();
    assert_eq!(through.clipped.total(), 0);
    let (a, b) = (direct.yaw_rate_rad_s, through.metrics.yaw_rate_rad_s);
    assert!(
        (a - b).abs() < 0.03 * a,
        "yaw rate {a} direct, {b} through the servos"
    );
    let (a, b) = (direct.surge_m_s, through.metrics.surge_m_s);
    assert!(
        (a - b).abs() < 0.03 * a,
        "surge {a} direct, {b} through the servos"
    );
}
