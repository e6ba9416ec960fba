//! The joint motion of a controlled simulation: the gait, with the joints that have a
//! command taken over by their servos.

use tursiops_gait::PatternGait;
use tursiops_robot::{JointId, JointKind, JointMotion, JointTrajectory, Robot};

use super::JointCommand;
use super::servo::{Segment, ServoLimits};

/// The gait under the commands: a pattern the simulation built, or the user's trajectory.
#[derive(Clone)]
pub(crate) enum Base<'a> {
    Pattern(Box<PatternGait>),
    Custom(&'a dyn JointTrajectory),
}

impl Base<'_> {
    /// The trajectory behind the tag.
    pub(crate) fn trajectory(&self) -> &dyn JointTrajectory {
        self.get()
    }

    fn get(&self) -> &dyn JointTrajectory {
        match self {
            Base::Pattern(g) => g,
            Base::Custom(g) => *g,
        }
    }
}

/// A joint under a command: its servo's motion since the command.
#[derive(Clone, Copy, Debug)]
struct Active {
    /// The time of the command, s.
    t0: f64,
    segment: Segment,
    /// When the stroke under way at `t0` began (`-inf` for a joint at rest then).
    stroke_start_s: f64,
}

impl Active {
    /// The joint's motion at `t`, and when its stroke then began.
    #[inline]
    fn motion(&self, t: f64) -> (JointMotion, f64) {
        let s = t - self.t0;
        let (angle_rad, rate_rad_s) = self.segment.at(s);
        let start = self
            .segment
            .last_reversal(s)
            .map_or(self.stroke_start_s, |r| self.t0 + r);
        let stroke_time_s = if rate_rad_s == 0.0 {
            f64::INFINITY
        } else {
            t - start
        };
        // The servo's acceleration: a central difference of its rate (its segments are
        // smooth within an interval; at a limit both sides are at rest).
        let h = 1e-6;
        let acceleration_rad_s2 = (self.segment.at(s + h).1 - self.segment.at((s - h).max(0.0)).1)
            / (s + h - (s - h).max(0.0));
        let m = JointMotion {
            angle_rad,
            rate_rad_s,
            acceleration_rad_s2,
            frequency_hz: 0.0,
            stroke_time_s,
        };
        (m, start)
    }
}

/// The gait with some joints commanded (a [`JointTrajectory`] over one control interval:
/// the commands change only between steps).
#[derive(Clone)]
pub(crate) struct Drive<'a> {
    base: Base<'a>,
    limits: Vec<ServoLimits>,
    active: Vec<Option<Active>>,
    /// Whether any joint has been commanded since the start: the gait's promises of
    /// joints held still no longer hold then.
    commanded: bool,
    /// Whether each joint can move (not fixed).
    movable: Vec<bool>,
    /// Movable joints without a command: when none is left, the gait is not sampled.
    on_gait: usize,
    /// The gait's motions at a command's time (preallocated).
    scratch: Vec<JointMotion>,
}

/// How a command was clipped to the joint's limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Clipped {
    pub angle: bool,
    pub rate: bool,
}

impl<'a> Drive<'a> {
    pub(crate) fn new(robot: &Robot, base: Base<'a>) -> Drive<'a> {
        let limits = robot
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let (lower_rad, upper_rad) = match j.kind {
                    JointKind::Revolute {
                        lower_rad,
                        upper_rad,
                    } => (lower_rad, upper_rad),
                    _ => (f64::NEG_INFINITY, f64::INFINITY),
                };
                ServoLimits {
                    lower_rad,
                    upper_rad,
                    velocity_rad_s: j.velocity_limit_rad_s.unwrap_or(f64::INFINITY),
                    lag_s: robot.servo_lag_s(JointId(i)),
                }
            })
            .collect();
        let n = robot.joints().len();
        let movable: Vec<bool> = robot
            .joints()
            .iter()
            .map(|j| j.kind != JointKind::Fixed)
            .collect();
        Drive {
            base,
            limits,
            active: vec![None; n],
            commanded: false,
            on_gait: movable.iter().filter(|m| **m).count(),
            movable,
            scratch: vec![JointMotion::default(); n],
        }
    }

    /// Drops every command: the gait drives all joints again, as at the start.
    pub(crate) fn clear(&mut self) {
        self.active.iter_mut().for_each(|a| *a = None);
        self.commanded = false;
        self.on_gait = self.movable.iter().filter(|m| **m).count();
    }

    /// The motion of `joint` at `t` as it stands (before a command at `t`).
    fn current(&mut self, t: f64, joint: usize) -> (JointMotion, f64) {
        match &self.active[joint] {
            Some(a) => a.motion(t),
            None => {
                self.base.get().sample(t, &mut self.scratch);
                let m = self.scratch[joint];
                (m, t - m.stroke_time_s)
            }
        }
    }

    /// Hands `joint` to its servo from `t` on, with `command` clipped to the joint's
    /// limits (angle, velocity); says what was clipped.
    /// An ideal servo joins the commanded reference within `horizon_s` (the control
    /// interval) where its top speed allows.
    pub(crate) fn command(
        &mut self,
        t: f64,
        joint: JointId,
        command: JointCommand,
        horizon_s: f64,
    ) -> Clipped {
        let l = self.limits[joint.0];
        let target = command.angle_rad.clamp(l.lower_rad, l.upper_rad);
        let rate = command
            .rate_rad_s
            .clamp(-l.velocity_rad_s, l.velocity_rad_s);
        let clipped = Clipped {
            angle: target != command.angle_rad,
            rate: rate != command.rate_rad_s,
        };
        let (now, start) = self.current(t, joint.0);
        let theta0 = now.angle_rad.clamp(l.lower_rad, l.upper_rad);
        let segment = Segment::new(theta0, now.rate_rad_s, target, rate, l, horizon_s);
        let (_, next_rate) = segment.at(0.0);
        if self.active[joint.0].is_none() && self.movable[joint.0] {
            self.on_gait -= 1;
        }
        // A stroke begins where the rate starts from rest or changes sign.
        let continues = now.rate_rad_s * next_rate > 0.0 && start.is_finite();
        self.active[joint.0] = Some(Active {
            t0: t,
            segment,
            stroke_start_s: if continues { start } else { t },
        });
        self.commanded = true;
        clipped
    }

    /// Whether a joint has been commanded since the start (or the last
    /// [`clear`](Drive::clear)): the rapier world, built with the joints the gait held
    /// merged, is rebuilt at the first command.
    #[cfg(feature = "rapier")]
    pub(crate) fn commanded(&self) -> bool {
        self.commanded
    }

    /// Gives `joint` back to the gait.
    pub(crate) fn release(&mut self, joint: JointId) {
        if self.active[joint.0].take().is_some() && self.movable[joint.0] {
            self.on_gait += 1;
        }
    }
}

impl JointTrajectory for Drive<'_> {
    #[inline]
    fn sample(&self, t_s: f64, out: &mut [JointMotion]) {
        if !self.commanded {
            self.base.get().sample(t_s, out);
            return;
        }
        // Every joint that moves under a command: the gait has nothing left to say (the
        // fixed joints are at rest, as a gait leaves them).
        let gait = self.on_gait > 0;
        if gait {
            self.base.get().sample(t_s, out);
        }
        for (m, a) in out.iter_mut().zip(&self.active) {
            match a {
                Some(a) => *m = a.motion(t_s).0,
                None if !gait => *m = JointMotion::default(),
                None => {}
            }
        }
    }

    fn period_s(&self) -> f64 {
        self.base.get().period_s()
    }

    fn constant_angle(&self, joint: JointId) -> Option<f64> {
        if self.commanded {
            None
        } else {
            self.base.get().constant_angle(joint)
        }
    }

    fn held_from(&self, joint: JointId) -> Option<(f64, f64)> {
        if self.commanded {
            None
        } else {
            self.base.get().held_from(joint)
        }
    }
}
