//! Closed-loop control: joint commands, the [`Controller`] trait, and controllers that use
//! the paper's turning patterns as actuators.
//!
//! A controlled simulation is a [`Stepper`](crate::Stepper): it advances one control
//! interval per [`step`](crate::Stepper::step), and between steps a controller (or your
//! own code) reads the state and commands joints. A joint without a command follows the
//! simulation's gait; a commanded joint follows its servo (the URDF's angle and velocity
//! limits, the hydro file's `[[servo]]` lag) towards the command until the next one.
//!
//! ```
//! use tursiops::control::{ControlInput, Commands, Controller, JointCommand};
//! use tursiops::{GaitParams, Pattern, Simulation};
//!
//! /// Turns the head against the yaw rate: a yaw damper with one joint.
//! struct HeadDamper { head: tursiops::robot::JointId, gain_s: f64 }
//! impl Controller for HeadDamper {
//!     fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
//!         let r = input.state.angular_velocity().z;
//!         commands.set(self.head, JointCommand::hold(-self.gain_s * r));
//!     }
//! }
//!
//! let sim = Simulation::dolphin()?
//!     .gait(GaitParams { pattern: Pattern::Straight, ..GaitParams::default() })
//!     .duration_s(10.0)
//!     .control_rate_hz(20.0);
//! let head = sim.robot().joint_id("head_yaw")?;
//! let result = sim.run_controlled(&mut HeadDamper { head, gain_s: 0.5 })?;
//! assert!(result.metrics.surge_m_s > 0.0);
//! # Ok::<(), tursiops::Error>(())
//! ```

mod drive;
mod heading;
mod servo;
mod waypoints;
pub use heading::{HeadingController, HeadingGains};
pub use waypoints::{WaypointController, WaypointStatus};

pub(crate) use drive::{Base, Drive};

use tursiops_dynamics::State;
use tursiops_robot::{JointId, JointMotion, JointTrajectory, Robot};

/// A command to one joint's servo: reach `angle_rad` and move on at `rate_rad_s` (the
/// reference `angle + rate (t - t_command)`, held until the next command). The servo
/// clips the target to the joint's angle limits and the rate to its velocity limit, and
/// the simulation counts every clip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointCommand {
    /// Target angle, rad.
    pub angle_rad: f64,
    /// Feed-forward rate, rad/s (0 to hold the target).
    pub rate_rad_s: f64,
}

impl JointCommand {
    /// Go to `angle_rad` and hold it.
    #[must_use]
    pub fn hold(angle_rad: f64) -> JointCommand {
        JointCommand {
            angle_rad,
            rate_rad_s: 0.0,
        }
    }

    /// Track a moving reference: at `angle_rad` now, moving at `rate_rad_s`.
    #[must_use]
    pub fn track(angle_rad: f64, rate_rad_s: f64) -> JointCommand {
        JointCommand {
            angle_rad,
            rate_rad_s,
        }
    }
}

/// What is to change at this control tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Pending {
    Keep,
    Set(JointCommand),
    Release,
}

/// The joint commands of one control tick, indexed by [`JointId`]. A joint not set keeps
/// what it had: its last command, or the gait.
#[derive(Clone, Debug)]
pub struct Commands {
    pub(crate) pending: Vec<Pending>,
}

impl Commands {
    pub(crate) fn new(joints: usize) -> Commands {
        Commands {
            pending: vec![Pending::Keep; joints],
        }
    }

    /// Commands `joint` from this tick on. An id beyond the robot's joints is ignored
    /// (ids come from [`Robot::joint_id`]).
    pub fn set(&mut self, joint: JointId, command: JointCommand) {
        if let Some(p) = self.pending.get_mut(joint.0) {
            *p = Pending::Set(command);
        }
    }

    /// Gives `joint` back to the gait from this tick on.
    pub fn release(&mut self, joint: JointId) {
        if let Some(p) = self.pending.get_mut(joint.0) {
            *p = Pending::Release;
        }
    }

    /// The command set for `joint` at this tick, if one is.
    #[must_use]
    pub fn get(&self, joint: JointId) -> Option<JointCommand> {
        match self.pending.get(joint.0) {
            Some(Pending::Set(c)) => Some(*c),
            _ => None,
        }
    }
}

/// What a controller sees at a control tick.
#[derive(Clone, Copy, Debug)]
pub struct ControlInput<'a> {
    /// Simulation time, s.
    pub time_s: f64,
    /// The body's pose and twist.
    pub state: State,
    /// Every joint's angle and rate (indexed by [`JointId`]).
    pub joints: &'a [JointMotion],
    /// The robot.
    pub robot: &'a Robot,
}

impl ControlInput<'_> {
    /// World position of the centre of mass in the horizontal plane, m.
    #[must_use]
    pub fn position_xy_m(&self) -> [f64; 2] {
        let p = self.state.position();
        [p.x, p.y]
    }

    /// Heading (yaw), rad, in (-pi, pi].
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        self.state.yaw()
    }
}

/// Decides the joint commands from the state, once per control interval. Object-safe;
/// `()` commands nothing (every joint follows the gait).
pub trait Controller: Send {
    /// Writes this tick's commands into `commands` (joints left alone keep theirs).
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands);

    /// Returns to the state before the first tick (a [`Stepper`](crate::Stepper) reset
    /// calls it). Default: nothing to reset.
    fn reset(&mut self) {}
}

impl Controller for () {
    fn command(&mut self, _input: &ControlInput<'_>, _commands: &mut Commands) {}
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
        (**self).command(input, commands);
    }
    fn reset(&mut self) {
        (**self).reset();
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
        (**self).command(input, commands);
    }
    fn reset(&mut self) {
        (**self).reset();
    }
}

/// A gait as an open-loop controller: at every tick each moving joint is commanded to the
/// gait's angle and rate, so the gait reaches the joints through their servos (sampled at
/// the control rate, clipped to the limits), as it would on the robot.
pub struct OpenLoop<G: JointTrajectory> {
    gait: G,
    motions: Vec<JointMotion>,
    joints: Vec<JointId>,
}

impl<G: JointTrajectory> OpenLoop<G> {
    /// `gait` driving the non-fixed joints of `robot`.
    #[must_use]
    pub fn new(robot: &Robot, gait: G) -> OpenLoop<G> {
        let joints = robot
            .joints()
            .iter()
            .enumerate()
            .filter(|(_, j)| j.kind != tursiops_robot::JointKind::Fixed)
            .map(|(i, _)| JointId(i))
            .collect();
        OpenLoop {
            gait,
            motions: vec![JointMotion::default(); robot.joints().len()],
            joints,
        }
    }
}

impl<G: JointTrajectory> Controller for OpenLoop<G> {
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
        self.gait.sample(input.time_s, &mut self.motions);
        for &j in &self.joints {
            let m = self.motions[j.0];
            commands.set(j, JointCommand::track(m.angle_rad, m.rate_rad_s));
        }
    }
}

/// The smallest signed angle from `from` to `to`, rad, in [-pi, pi).
#[must_use]
pub fn angle_difference(to: f64, from: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    (to - from + PI).rem_euclid(TAU) - PI
}
