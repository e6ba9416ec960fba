//! A generic sinusoidal gait for any robot: each named joint follows
//! `ramp(t) (A sin(2 pi f t + phi) + b)`.

use tursiops_robot::{JointId, JointMotion, JointTrajectory, Robot};

use crate::error::GaitError;
use crate::waveform::{check_limits, common_period_s, oscillation, ramp};

#[derive(Clone, Copy, Debug, PartialEq)]
struct Oscillator {
    joint: JointId,
    amplitude_rad: f64,
    frequency_hz: f64,
    phase_rad: f64,
    bias_rad: f64,
}

/// Builder of a [`SinusoidalGait`].
///
/// ```
/// use tursiops_gait::SinusoidalGait;
/// use tursiops_robot::Robot;
/// let robot = Robot::dolphin()?;
/// let gait = SinusoidalGait::builder(&robot)
///     .joint("caudal", 0.2, 1.0, 0.0, 0.0)?
///     .joint("pectoral_left_flap", 0.4, 1.5, 0.0, 0.0)?
///     .ramp_s(1.0)
///     .build()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
#[must_use]
pub struct SinusoidalGaitBuilder<'r> {
    robot: &'r Robot,
    oscillators: Vec<Oscillator>,
    ramp_s: f64,
}

/// Independent sinusoids on any joints, with the same smooth ramp-in as the patterns.
#[derive(Clone, Debug, PartialEq)]
pub struct SinusoidalGait {
    oscillators: Vec<Oscillator>,
    ramp_s: f64,
    period_s: f64,
}

impl SinusoidalGait {
    /// Starts a gait on `robot` with no joint moving and a 2 s ramp.
    pub fn builder(robot: &Robot) -> SinusoidalGaitBuilder<'_> {
        SinusoidalGaitBuilder {
            robot,
            oscillators: Vec::new(),
            ramp_s: 2.0,
        }
    }
}

impl SinusoidalGaitBuilder<'_> {
    /// Drives joint `name` with amplitude (rad), frequency (Hz), phase (rad) and bias
    /// (rad); checks the extremes against the URDF limits.
    pub fn joint(
        mut self,
        name: &str,
        amplitude_rad: f64,
        frequency_hz: f64,
        phase_rad: f64,
        bias_rad: f64,
    ) -> Result<Self, GaitError> {
        let joint = self
            .robot
            .joint_id(name)
            .map_err(|_| GaitError::MissingJoint {
                pattern: "sinusoidal".into(),
                joint: name.into(),
                robot: self.robot.name().into(),
            })?;
        for (key, v) in [
            ("amplitude_rad", amplitude_rad),
            ("phase_rad", phase_rad),
            ("bias_rad", bias_rad),
        ] {
            if !v.is_finite() {
                return Err(GaitError::InvalidValue {
                    key: format!("{name}.{key}"),
                    value: tursiops_robot::shown_number(v),
                    reason: "must be finite".into(),
                });
            }
        }
        if amplitude_rad < 0.0 {
            return Err(GaitError::InvalidValue {
                key: format!("{name}.amplitude_rad"),
                value: tursiops_robot::shown_number(amplitude_rad),
                reason: "must not be negative".into(),
            });
        }
        if !(frequency_hz.is_finite() && frequency_hz > 0.0) {
            return Err(GaitError::InvalidValue {
                key: format!("{name}.frequency_hz"),
                value: tursiops_robot::shown_number(frequency_hz),
                reason: "must be finite and positive".into(),
            });
        }
        check_limits(
            &self.robot.joints()[joint.0],
            "amplitude + bias",
            [bias_rad + amplitude_rad, bias_rad - amplitude_rad],
        )?;
        self.oscillators.push(Oscillator {
            joint,
            amplitude_rad,
            frequency_hz,
            phase_rad,
            bias_rad,
        });
        Ok(self)
    }

    /// Ramp-in duration, s.
    pub fn ramp_s(mut self, ramp_s: f64) -> Self {
        self.ramp_s = ramp_s;
        self
    }

    /// The gait.
    pub fn build(self) -> Result<SinusoidalGait, GaitError> {
        if !(self.ramp_s.is_finite() && self.ramp_s >= 0.0) {
            return Err(GaitError::InvalidValue {
                key: "ramp_s".into(),
                value: tursiops_robot::shown_number(self.ramp_s),
                reason: "must be finite and not negative".into(),
            });
        }
        let freqs: Vec<f64> = self.oscillators.iter().map(|o| o.frequency_hz).collect();
        Ok(SinusoidalGait {
            period_s: common_period_s(&freqs),
            oscillators: self.oscillators,
            ramp_s: self.ramp_s,
        })
    }
}

impl JointTrajectory for SinusoidalGait {
    fn sample(&self, t: f64, out: &mut [JointMotion]) {
        for m in out.iter_mut() {
            *m = JointMotion::default();
        }
        let r = ramp(t, self.ramp_s);
        for o in &self.oscillators {
            if let Some(slot) = out.get_mut(o.joint.0) {
                *slot = oscillation(
                    t,
                    r,
                    o.amplitude_rad,
                    o.bias_rad,
                    o.frequency_hz,
                    o.phase_rad,
                );
            }
        }
    }

    fn period_s(&self) -> f64 {
        self.period_s
    }

    fn fastest_period_s(&self) -> f64 {
        let fastest = self
            .oscillators
            .iter()
            .filter(|o| o.amplitude_rad != 0.0)
            .map(|o| o.frequency_hz)
            .fold(0.0, f64::max);
        if fastest > 0.0 {
            1.0 / fastest
        } else {
            self.period_s
        }
    }

    fn held_from(&self, joint: JointId) -> Option<(f64, f64)> {
        let mut held = Some((0.0, 0.0));
        for o in self.oscillators.iter().filter(|o| o.joint == joint) {
            // Still only without amplitude; a ramped bias is still once the ramp is over.
            if o.amplitude_rad != 0.0 {
                return None;
            }
            let from = if o.bias_rad == 0.0 {
                0.0
            } else {
                self.ramp_s.max(0.0)
            };
            held = Some((from, o.bias_rad));
        }
        held
    }

    fn constant_angle(&self, joint: JointId) -> Option<f64> {
        self.held_from(joint)
            .and_then(|(t, angle)| (t == 0.0).then_some(angle))
    }
}
