#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The rapier backend against the native equations and against its own contract: the
//! force-free Kirchhoff body, joints landing on the gait's angles, divergence errors.

use tursiops_dynamics::{
    BodyDynamics, DynamicsError, DynamicsOptions, FreeBody, Rk4, State, integrate,
};
use tursiops_hydro::{ForceInput, ForceModel, Wrench};
use tursiops_rapier::{RapierOptions, RapierSimulator, Tank};
use tursiops_robot::{AddedMass, JointMotion, JointTrajectory, Robot, Vec3};

/// Every joint held at zero.
struct Still;
impl JointTrajectory for Still {
    fn sample(&self, _t: f64, out: &mut [JointMotion]) {
        out.fill(JointMotion::default());
    }
    fn period_s(&self) -> f64 {
        1.0
    }
}

/// Every joint swinging at its own frequency, within its limits.
struct Wave;
impl JointTrajectory for Wave {
    fn sample(&self, t: f64, out: &mut [JointMotion]) {
        for (j, m) in out.iter_mut().enumerate() {
            let w = 2.0 * std::f64::consts::PI * (0.5 + 0.25 * j as f64);
            *m = JointMotion {
                angle_rad: 0.3 * (w * t).sin(),
                rate_rad_s: 0.3 * w * (w * t).cos(),
                stroke_time_s: f64::INFINITY,
                ..JointMotion::default()
            };
        }
    }
    fn period_s(&self) -> f64 {
        4.0
    }
}

fn tumbling() -> State {
    State::new(
        Vec3::zeros(),
        Default::default(),
        Vec3::new(0.3, 0.2, 0.1),
        Vec3::new(0.1, 0.2, 0.3),
    )
}

#[test]
fn force_free_body_agrees_with_the_native_kirchhoff_equations() {
    let robot = Robot::dolphin().unwrap();
    let start = tumbling();
    let mut sim =
        RapierSimulator::new(&robot, &(), &Still, RapierOptions::default(), &start).unwrap();
    let dynamics = BodyDynamics::from_robot(&robot, DynamicsOptions::default()).unwrap();
    let mut native = FreeBody {
        dynamics: dynamics.clone(),
    };
    let mut y = start.0;
    let e0 = dynamics.kinetic_energy(&start.linear_velocity(), &start.angular_velocity());
    assert!((sim.kinetic_energy_j() - e0).abs() < 1e-9 * e0);
    let (p0, l0) = dynamics.world_impulse(&start);
    let steps = 20_000; // 20 s at 1 ms
    let mut worst_energy: f64 = 0.0;
    let mut t = 0.0;
    for _ in 0..steps / 100 {
        for _ in 0..100 {
            sim.step().unwrap();
        }
        integrate(&mut native, &mut Rk4, &mut y, t, 1e-3, 100, |_, _, _| {}).unwrap();
        t += 0.1;
        let n = State(y);
        let e_native = dynamics.kinetic_energy(&n.linear_velocity(), &n.angular_velocity());
        worst_energy = worst_energy.max((sim.kinetic_energy_j() - e_native).abs() / e0);
    }
    assert!(worst_energy < 1e-4, "energy differs by {worst_energy:e}");
    let s = sim.state();
    let (p1, l1) = dynamics.world_impulse(&s);
    assert!((p1 - p0).norm() < 1e-4 * p0.norm(), "{p0} -> {p1}");
    assert!((l1 - l0).norm() < 1e-3 * l0.norm(), "{l0} -> {l1}");
    // Same path: positions within 1 mm after 20 s and about 8 m of travel.
    assert!((s.position() - State(y).position()).norm() < 1e-3);
}

#[test]
fn a_body_coasting_straight_keeps_its_speed_exactly() {
    let robot = Robot::dolphin().unwrap();
    let start = State::new(
        Vec3::zeros(),
        Default::default(),
        Vec3::new(0.4, 0.0, 0.0),
        Vec3::zeros(),
    );
    let mut sim =
        RapierSimulator::new(&robot, &(), &Still, RapierOptions::default(), &start).unwrap();
    for _ in 0..2000 {
        sim.step().unwrap();
    }
    let s = sim.state();
    assert!((s.linear_velocity() - Vec3::new(0.4, 0.0, 0.0)).norm() < 1e-9);
    assert!((s.position() - Vec3::new(0.8, 0.0, 0.0)).norm() < 1e-6);
}

#[test]
fn joints_land_on_the_gait_angles_and_their_inertia_moves_the_body() {
    // In vacuum (no added mass): the multibody's own momentum is then conserved.
    let robot = Robot::dolphin()
        .unwrap()
        .with_added_mass(AddedMass::diagonal([0.0; 6]));
    let mut sim =
        RapierSimulator::new(&robot, &(), &Wave, RapierOptions::default(), &State::rest()).unwrap();
    let mut motions = vec![JointMotion::default(); robot.joints().len()];
    let mut moved = 0.0_f64;
    for _ in 0..1500 {
        sim.step().unwrap();
        Wave.sample(sim.time_s(), &mut motions);
        let angles: Vec<f64> = motions.iter().map(|m| m.angle_rad).collect();
        let expected = robot.link_poses(&angles);
        let world = sim.link_poses();
        let body = world[0];
        for (i, (w, e)) in world.iter().zip(&expected).enumerate() {
            let rel = body.inverse() * w;
            let err = (rel.translation.vector - e.translation.vector).norm()
                + rel.rotation.angle_to(&e.rotation);
            assert!(err < 1e-9, "link {i} at t = {}: {err:e}", sim.time_s());
        }
        moved = moved.max(sim.state().position().norm());
    }
    // The flailing appendages alone shift the body (momentum is shared)...
    assert!(
        moved > 1e-4,
        "the body did not react to its appendages ({moved})"
    );
    // ...but the multibody's centre of mass stays put (no external force).
    let total: f64 = robot.links().iter().map(|l| l.mass_kg).sum();
    let com: Vec3 = sim
        .link_poses()
        .iter()
        .zip(robot.links())
        .map(|(p, l)| (p * nalgebra::Point3::from(l.com_m)).coords * l.mass_kg)
        .sum::<Vec3>()
        / total;
    assert!(
        com.norm() < 2e-5,
        "composite centre of mass drifted to {com}"
    );
}

/// A model that fails: NaN force after one second.
struct Broken;
impl ForceModel for Broken {
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let v = if input.time_s > 1.0 { f64::NAN } else { 0.0 };
        Wrench {
            force: Vec3::new(v, 0.0, 0.0),
            torque: Vec3::zeros(),
        }
    }
    fn name(&self) -> &str {
        "broken"
    }
}

#[test]
fn a_diverging_run_stops_with_the_time_and_the_variable() {
    let robot = Robot::dolphin().unwrap();
    let mut sim = RapierSimulator::new(
        &robot,
        &Broken,
        &Still,
        RapierOptions::default(),
        &State::rest(),
    )
    .unwrap();
    let err = sim.run(5000, |_, _, _| {}).unwrap_err();
    match err {
        DynamicsError::Diverged { time_s, .. } => assert!((1.0..1.01).contains(&time_s)),
        other => panic!("{other}"),
    }
    let text = err.to_string();
    assert!(text.contains("1.00"), "{text}");
}

#[test]
fn bad_options_are_refused_by_name() {
    let robot = Robot::dolphin().unwrap();
    let bad_dt = RapierOptions {
        dt_s: -1.0,
        ..RapierOptions::default()
    };
    let e = RapierSimulator::new(&robot, &(), &Still, bad_dt, &State::rest())
        .err()
        .unwrap();
    assert!(e.to_string().contains("dt"), "{e}");
    let bad_tank = RapierOptions {
        tank: Some(Tank {
            size_m: [6.0, f64::NAN, 1.5],
            centre_m: [0.0; 3],
        }),
        ..RapierOptions::default()
    };
    let e = RapierSimulator::new(&robot, &(), &Still, bad_tank, &State::rest())
        .err()
        .unwrap();
    assert!(e.to_string().contains("tank size y"), "{e}");
}

/// The caudal fin and the left flap swing; every other joint is held at zero (at 0.2 rad
/// for the head yaw). `report` says whether the gait tells the backend so.
struct Partial {
    report: bool,
    robot: Robot,
}
impl JointTrajectory for Partial {
    fn sample(&self, t: f64, out: &mut [JointMotion]) {
        out.fill(JointMotion::default());
        for (name, amp, f) in [("caudal", 0.3, 1.0), ("pectoral_left_flap", 0.6, 1.5)] {
            let j = self.robot.joint_id(name).unwrap().0;
            let w = 2.0 * std::f64::consts::PI * f;
            out[j] = JointMotion {
                angle_rad: amp * (w * t).sin(),
                rate_rad_s: amp * w * (w * t).cos(),
                stroke_time_s: f64::INFINITY,
                ..JointMotion::default()
            };
        }
        out[self.robot.joint_id("head_yaw").unwrap().0].angle_rad = HEAD;
    }
    fn period_s(&self) -> f64 {
        2.0
    }
    fn constant_angle(&self, joint: tursiops_robot::JointId) -> Option<f64> {
        let name = self.robot.joints()[joint.0].name.as_str();
        match name {
            _ if !self.report => None,
            "caudal" | "pectoral_left_flap" => None,
            "head_yaw" => Some(HEAD),
            _ => Some(0.0),
        }
    }
}

/// Merging the links of held joints into their parents' rigid bodies (what the backend
/// does when the gait reports them) changes only rapier's first-order discretisation (its
/// per-body gyroscopic terms), not the motion: the same 6-DOF run under the paper model,
/// with and without the report, differs by O(dt), halving when dt halves, and is below
/// 1e-4 at dt = 1 ms. Also checks that a joint held away from zero from the start (the
/// head at 0.2 rad, no ramp) starts there: a snap from rapier's zero would be O(1).
#[test]
fn merging_held_joints_leaves_the_motion_unchanged() {
    let robot = Robot::dolphin().unwrap();
    let model = tursiops_hydro::ModelSpec::paper()
        .unwrap()
        .build(&robot)
        .unwrap();
    let start = State::new(
        Vec3::zeros(),
        Default::default(),
        Vec3::new(0.2, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.1),
    );
    let run = |report: bool, dt_s: f64| {
        let gait = Partial {
            report,
            robot: robot.clone(),
        };
        let options = RapierOptions {
            dt_s,
            ..RapierOptions::default()
        };
        let mut sim = RapierSimulator::new(&robot, &model, &gait, options, &start).unwrap();
        for _ in 0..(4.0 / dt_s).round() as usize {
            sim.step().unwrap();
        }
        assert!(sim.state().position().norm() > 0.5, "it swam");
        (sim.state(), sim.link_poses())
    };
    let gap = |dt: f64| {
        let (merged, merged_links) = run(true, dt);
        let (full, full_links) = run(false, dt);
        let links = merged_links
            .iter()
            .zip(&full_links)
            .map(|(a, b)| (a.translation.vector - b.translation.vector).norm())
            .fold(0.0, f64::max);
        ((merged.0 - full.0).abs().max(), links)
    };
    let (coarse, coarse_links) = gap(1e-3);
    let (fine, fine_links) = gap(0.5e-3);
    assert!(
        coarse < 1e-4 && coarse_links < 1e-4,
        "{coarse:e}, {coarse_links:e}"
    );
    let order = coarse / fine;
    assert!((1.6..2.4).contains(&order), "{coarse:e} -> {fine:e}");
    assert!(
        fine_links < 0.7 * coarse_links,
        "{coarse_links:e} -> {fine_links:e}"
    );
}

/// The head yaw angle `Partial` holds.
const HEAD: f64 = 0.2;
