//! A heading controller written outside the crates against the `Controller` trait: a PI
//! law on the heading error with the head alone (the paper's Pattern III as the
//! actuator), stepped by hand so that the target can change mid-run, against the
//! built-in `HeadingController`, which adds Pattern IV's fins in hard turns.
//!
//! Run with `cargo run --release --example heading_control`.

use tursiops::Simulation;
use tursiops::control::{
    Commands, ControlInput, Controller, HeadingController, HeadingGains, JointCommand,
    angle_difference,
};
use tursiops::metrics::heading_response;
use tursiops::robot::JointId;

/// Head offset = kp e + ki integral(e) - kd r, clamped to the joint's range; the integral
/// stops growing while the head is against its clamp (anti-windup).
struct HeadPi {
    head: JointId,
    target_rad: f64,
    kp: f64,
    ki_per_s: f64,
    kd_s: f64,
    max_rad: f64,
    integral: f64,
    dt_s: f64,
}

impl Controller for HeadPi {
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
        let e = angle_difference(self.target_rad, input.heading_rad());
        let r = input.state.angular_velocity().z;
        let raw = self.kp * e + self.ki_per_s * self.integral - self.kd_s * r;
        let head = raw.clamp(-self.max_rad, self.max_rad);
        if head == raw {
            self.integral += e * self.dt_s;
        }
        commands.set(self.head, JointCommand::hold(head));
    }

    fn reset(&mut self) {
        self.integral = 0.0;
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rate_hz = 25.0;
    let sim = Simulation::dolphin()?
        .duration_s(160.0)
        .control_rate_hz(rate_hz);
    let head = sim.robot().joint_id("head_yaw")?;
    let band = 3f64.to_radians();

    // Your own controller, stepped by hand: 60 deg to the left, then 30 deg to the right
    // of the start from t = 80 s.
    let mut pi = HeadPi {
        head,
        target_rad: 60f64.to_radians(),
        kp: 1.5,
        ki_per_s: 0.02,
        kd_s: 3.0,
        max_rad: 35f64.to_radians(),
        integral: 0.0,
        dt_s: 1.0 / rate_hz,
    };
    let mut run = sim.start()?;
    while !run.is_finished() {
        if run.time_s() >= 80.0 {
            pi.target_rad = -30f64.to_radians();
        }
        run.control(&mut pi)?;
        run.step()?;
    }
    let t = run.trajectory();
    let half = t.t_s.iter().position(|s| *s >= 80.0).unwrap_or(t.len());
    let first = heading_response(&t.t_s[..half], &t.yaw_rad[..half], 60f64.to_radians(), band);
    let second = heading_response(
        &t.t_s[half..],
        &t.yaw_rad[half..],
        -30f64.to_radians(),
        band,
    );
    println!(
        "head-only PI, 0 -> 60 deg:   settles in {:?} s, overshoot {:.1} deg, error {:.2} deg",
        first.settling_time_s,
        first.overshoot_rad.to_degrees(),
        first.final_error_rad.to_degrees()
    );
    println!(
        "head-only PI, 60 -> -30 deg: settles {:?} s after the change, overshoot {:.1} deg, error {:.2} deg",
        second.settling_time_s.map(|s| s - 80.0),
        second.overshoot_rad.to_degrees(),
        second.final_error_rad.to_degrees()
    );

    // The built-in controller on the first change, for comparison.
    let mut builtin =
        HeadingController::new(sim.robot(), 60f64.to_radians(), HeadingGains::default())?;
    let r = Simulation::dolphin()?
        .duration_s(80.0)
        .control_rate_hz(rate_hz)
        .run_controlled(&mut builtin)?;
    let b = heading_response(
        &r.trajectory.t_s,
        &r.trajectory.yaw_rad,
        60f64.to_radians(),
        band,
    );
    println!(
        "built-in (head + fins), 0 -> 60 deg: settles in {:?} s, overshoot {:.1} deg, error {:.2} deg",
        b.settling_time_s,
        b.overshoot_rad.to_degrees(),
        b.final_error_rad.to_degrees()
    );
    Ok(())
}
