//! Heading hold and heading change with the paper's turning patterns as actuators.

use tursiops_gait::{Direction, GaitError, GaitParams, JointNames, Pattern, PatternGait};
use tursiops_robot::{JointId, JointMotion, JointTrajectory, Robot};

use super::{Commands, ControlInput, Controller, JointCommand, angle_difference};

/// The gains of a [`HeadingController`]. The defaults were tuned on the dolphin under the
/// default model, swimming straight from rest: changes of 20-175 deg settle within 3 deg
/// in 18-31 s, overshooting by at most 11.4 deg (docs/GUIDE.md, "Closed-loop control");
/// `tests/control.rs` checks headings all round.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingGains {
    /// Head offset per radian of heading error (rad/rad). Default 2.0.
    pub heading: f64,
    /// Head offset against the yaw rate, rad per rad/s (s): the damping. Default 3.0 s.
    pub yaw_rate_s: f64,
    /// The largest head offset commanded, rad. Default 35 deg (the joint's limit is 40).
    pub max_head_rad: f64,
    /// Heading error beyond which the pectoral fins flap as in Pattern IV, on the side
    /// of the turn, rad. Default 50 deg; infinite to turn with the head alone (Pattern
    /// III).
    pub fins_on_rad: f64,
    /// Heading error below which the fins stop again (level fins), rad. Default 35 deg.
    pub fins_off_rad: f64,
}

impl Default for HeadingGains {
    fn default() -> Self {
        HeadingGains {
            heading: 2.0,
            yaw_rate_s: 3.0,
            max_head_rad: 35f64.to_radians(),
            fins_on_rad: 50f64.to_radians(),
            fins_off_rad: 35f64.to_radians(),
        }
    }
}

/// Turns to a heading and holds it: the head yaws towards the target heading as a PD law
/// on the heading error and the yaw rate (the paper's Pattern III as the actuator), and
/// while the error is large the inner pectoral fin flaps as well (Pattern IV, the strong
/// turn). Left and right are mirror images: a target to the right gives the same motion
/// mirrored. The caudal fin keeps the simulation's gait (its beat drives the robot); the
/// controller owns the head-yaw and pectoral joints, holding the fins level when they
/// are not turning.
///
/// ```
/// use tursiops::control::{HeadingController, HeadingGains};
/// use tursiops::Simulation;
/// let sim = Simulation::dolphin()?.duration_s(60.0);
/// let mut control =
///     HeadingController::new(sim.robot(), 90f64.to_radians(), HeadingGains::default())?;
/// let result = sim.run_controlled(&mut control)?;
/// let heading = *result.trajectory.yaw_rad.last().unwrap();
/// assert!((heading.to_degrees() - 90.0).abs() < 3.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct HeadingController {
    target_rad: f64,
    gains: HeadingGains,
    head: JointId,
    /// Flap and swing joints, left then right.
    fins: [JointId; 4],
    /// Pattern I's fin motion for a left and a right turn.
    strokes: [PatternGait; 2],
    motions: Vec<JointMotion>,
    /// The side the fins are turning to, if they are.
    turning: Option<Direction>,
}

impl HeadingController {
    /// A controller for `robot` (the dolphin's joint names) turning to `target_rad`
    /// (world heading, rad, counter-clockwise from x). The fins flap at the default
    /// gait's pectoral frequency and amplitude.
    ///
    /// # Errors
    /// [`GaitError`] when the robot lacks the head-yaw or pectoral joints, or a gain is
    /// not finite.
    pub fn new(
        robot: &Robot,
        target_rad: f64,
        gains: HeadingGains,
    ) -> Result<HeadingController, GaitError> {
        Self::with_joints(
            robot,
            target_rad,
            gains,
            &JointNames::default(),
            GaitParams::default(),
        )
    }

    /// As [`new`](HeadingController::new), with the robot's own joint names and the fin
    /// stroke of `fins` (its pectoral frequency, flap amplitude and posture; the
    /// pattern and direction are the controller's).
    ///
    /// # Errors
    /// As [`new`](HeadingController::new).
    pub fn with_joints(
        robot: &Robot,
        target_rad: f64,
        gains: HeadingGains,
        names: &JointNames,
        fins: GaitParams,
    ) -> Result<HeadingController, GaitError> {
        // Every gain finite, but `fins_on_rad`, which may be infinite (head alone).
        for (key, v, inf_ok) in [
            ("target_rad", target_rad, false),
            ("heading", gains.heading, false),
            ("yaw_rate_s", gains.yaw_rate_s, false),
            ("max_head_rad", gains.max_head_rad, false),
            ("fins_on_rad", gains.fins_on_rad, true),
            ("fins_off_rad", gains.fins_off_rad, false),
        ] {
            if !(v.is_finite() || inf_ok && v == f64::INFINITY) {
                return Err(GaitError::InvalidValue {
                    key: key.into(),
                    value: tursiops_robot::shown_number(v),
                    reason: "must be finite".into(),
                });
            }
        }
        let joint = |name: &str| {
            robot.joint_id(name).map_err(|_| GaitError::MissingJoint {
                pattern: "heading control".into(),
                joint: name.into(),
                robot: robot.name().into(),
            })
        };
        let stroke = |direction| {
            PatternGait::with_joints(
                robot,
                GaitParams {
                    pattern: Pattern::Flapping,
                    direction,
                    ramp_s: 0.0,
                    ..fins
                },
                names,
            )
        };
        Ok(HeadingController {
            target_rad,
            gains,
            head: joint(&names.head_yaw)?,
            fins: [
                joint(&names.flap[0])?,
                joint(&names.swing[0])?,
                joint(&names.flap[1])?,
                joint(&names.swing[1])?,
            ],
            strokes: [stroke(Direction::Left)?, stroke(Direction::Right)?],
            motions: vec![JointMotion::default(); robot.joints().len()],
            turning: None,
        })
    }

    /// The target heading, rad.
    #[must_use]
    pub fn target_rad(&self) -> f64 {
        self.target_rad
    }

    /// Changes the target heading (rad), from the next tick on.
    pub fn set_target_rad(&mut self, target_rad: f64) {
        if target_rad.is_finite() {
            self.target_rad = target_rad;
        }
    }

    /// The side the fins are turning to, if they are flapping.
    #[must_use]
    pub fn fins_turning(&self) -> Option<Direction> {
        self.turning
    }
}

impl Controller for HeadingController {
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
        let g = self.gains;
        let error = angle_difference(self.target_rad, input.heading_rad());
        let r = input.state.angular_velocity().z;
        // Pattern III: the head towards the target, damped by the yaw rate.
        let head = (g.heading * error - g.yaw_rate_s * r).clamp(-g.max_head_rad, g.max_head_rad);
        commands.set(self.head, JointCommand::hold(head));
        // Pattern IV while the error is large: the inner fin flaps on the side of the turn.
        let side = if error > 0.0 {
            Direction::Left
        } else {
            Direction::Right
        };
        self.turning = match self.turning {
            _ if error.abs() > g.fins_on_rad => Some(side),
            Some(d) if error.abs() > g.fins_off_rad && d == side => Some(d),
            _ => None,
        };
        match self.turning {
            Some(d) => {
                let stroke = &self.strokes[usize::from(d == Direction::Right)];
                stroke.sample(input.time_s, &mut self.motions);
                for j in self.fins {
                    let m = self.motions[j.0];
                    commands.set(j, JointCommand::track(m.angle_rad, m.rate_rad_s));
                }
            }
            None => {
                for j in self.fins {
                    commands.set(j, JointCommand::hold(0.0));
                }
            }
        }
    }

    fn reset(&mut self) {
        self.turning = None;
    }
}
