//! The pattern gait: the paper's patterns on a concrete robot, as a joint trajectory.

mod drive;

use tursiops_robot::{JointId, JointMotion, JointTrajectory, Robot};

use crate::error::GaitError;
use crate::params::{GaitParams, JointNames};
use crate::pattern::{Direction, Pattern};
use crate::waveform::*;
use drive::Drive;

/// A gait of the paper's patterns on a concrete robot, with joint handles resolved; it is
/// the robot's [`JointTrajectory`].
///
/// ```
/// use tursiops_gait::{Direction, GaitParams, Pattern, PatternGait};
/// use tursiops_robot::{JointTrajectory, Robot};
/// let robot = Robot::dolphin()?;
/// let params = GaitParams {
///     pattern: Pattern::HeadAndFins,
///     direction: Direction::Right,
///     head_offset_rad: 20f64.to_radians(),
///     ..GaitParams::default()
/// };
/// let gait = PatternGait::new(&robot, params)?; // checked against the joint limits
/// assert!(gait.period_s() > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct PatternGait {
    params: GaitParams,
    caudal: Option<JointId>,
    head_yaw: Option<JointId>,
    /// [inner, outer] swing and flap joints for the chosen direction.
    swing: [Option<JointId>; 2],
    flap: [Option<JointId>; 2],
    /// +1 for a left turn, -1 for a right turn (sign of the head offset).
    mirror: f64,
    /// Signed caudal offset for the chosen direction, rad.
    caudal_bias: f64,
    period_s: f64,
    /// [`PatternGait::drives`] without the labels, computed once: what `sample` follows.
    /// The flag marks an oscillation whose frequency and phase are those of the last
    /// oscillation before it (the caudal and inner pectoral fins of Patterns I and IV at
    /// the default frequencies): it takes that one's sine and cosine, bit for bit the
    /// same, instead of evaluating them again.
    table: [(Option<JointId>, Drive, bool); 6],
}

fn check_finite(key: &str, v: f64) -> Result<f64, GaitError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(GaitError::InvalidValue {
            key: key.into(),
            value: tursiops_robot::shown_number(v),
            reason: "must be finite".into(),
        })
    }
}

fn check_positive(key: &str, v: f64, max: f64) -> Result<f64, GaitError> {
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(v)
    } else {
        Err(GaitError::InvalidValue {
            key: key.into(),
            value: tursiops_robot::shown_number(v),
            reason: format!("must be positive and at most {max}"),
        })
    }
}

fn check_non_negative(key: &str, v: f64) -> Result<f64, GaitError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(GaitError::InvalidValue {
            key: key.into(),
            value: tursiops_robot::shown_number(v),
            reason: "must be finite and not negative".into(),
        })
    }
}

impl PatternGait {
    /// Resolves the default joint names (the dolphin's) on `robot` and validates `params`
    /// against its joint limits.
    pub fn new(robot: &Robot, params: GaitParams) -> Result<PatternGait, GaitError> {
        PatternGait::with_joints(robot, params, &JointNames::default())
    }

    /// As [`PatternGait::new`] with explicit joint names.
    pub fn with_joints(
        robot: &Robot,
        params: GaitParams,
        names: &JointNames,
    ) -> Result<PatternGait, GaitError> {
        let p = params;
        check_positive(
            "caudal_frequency_hz",
            p.caudal_frequency_hz,
            crate::MAX_CAUDAL_FREQUENCY_HZ,
        )?;
        check_non_negative("caudal_amplitude_rad", p.caudal_amplitude_rad)?;
        check_non_negative("flap_amplitude_rad", p.flap_amplitude_rad)?;
        check_non_negative("swing_amplitude_rad", p.swing_amplitude_rad)?;
        check_non_negative("outer_amplitude_ratio", p.outer_amplitude_ratio)?;
        check_non_negative("ramp_s", p.ramp_s)?;
        check_finite("pectoral_phase_rad", p.pectoral_phase_rad)?;
        check_finite("swing_bias_rad", p.swing_bias_rad)?;
        check_finite("pectoral_posture_rad", p.pectoral_posture_rad)?;
        if let Some(v) = p.outer_posture_rad {
            check_finite("outer_posture_rad", v)?;
        }
        check_finite("caudal_bias_rad", p.caudal_bias_rad)?;
        check_finite("head_offset_rad", p.head_offset_rad)?;
        if p.pattern.uses_fins() {
            check_positive(
                "pectoral_frequency_hz",
                p.pectoral_frequency_hz,
                crate::MAX_PECTORAL_FREQUENCY_HZ,
            )?;
        }
        let find = |name: &str| {
            robot
                .joints()
                .iter()
                .position(|j| j.name == name)
                .map(JointId)
        };
        let need = |id: Option<JointId>, name: &str| {
            id.ok_or_else(|| GaitError::MissingJoint {
                pattern: p.pattern.to_string(),
                joint: name.to_string(),
                robot: robot.name().to_string(),
            })
        };
        let caudal = find(&names.caudal);
        let head_yaw = find(&names.head_yaw);
        let left_right_swing = [find(&names.swing[0]), find(&names.swing[1])];
        let left_right_flap = [find(&names.flap[0]), find(&names.flap[1])];
        let mirror = match p.direction {
            Direction::Left => 1.0,
            Direction::Right => -1.0,
        };
        let (inner, outer) = match p.direction {
            Direction::Left => (0, 1),
            Direction::Right => (1, 0),
        };
        let swing = [left_right_swing[inner], left_right_swing[outer]];
        let flap = [left_right_flap[inner], left_right_flap[outer]];
        let c = need(caudal, &names.caudal)?;
        // A right turn mirrors the caudal offset only when the joint yaws (its axis is not
        // along y, the normal of the mirror plane).
        let caudal_axis = {
            let joint = &robot.joints()[c.0];
            let parent = robot.link_poses(&[])[joint.parent.0];
            parent.rotation * joint.origin.rotation * joint.axis.into_inner()
        };
        let caudal_sign = if p.direction == Direction::Right && caudal_axis.y.abs() < 0.5 {
            -1.0
        } else {
            1.0
        };
        // The joints the pattern needs: the head in III and IV; both flap joints in I and
        // IV, the swing joints there only when they hold a non-zero posture; both swing
        // joints in II.
        if p.pattern.uses_head() {
            need(head_yaw, &names.head_yaw)?;
        }
        let side = |k: usize| if k == 0 { inner } else { outer };
        match p.pattern {
            Pattern::Flapping | Pattern::HeadAndFins => {
                for (k, id) in flap.iter().enumerate() {
                    need(*id, &names.flap[side(k)])?;
                }
                for (k, id) in swing.iter().enumerate() {
                    let b = if k == 0 {
                        p.pectoral_posture_rad + p.swing_bias_rad
                    } else {
                        p.outer_posture_rad.unwrap_or(p.pectoral_posture_rad)
                    };
                    if b != 0.0 {
                        need(*id, &names.swing[side(k)])?;
                    }
                }
            }
            Pattern::Swinging => {
                for (k, id) in swing.iter().enumerate() {
                    need(*id, &names.swing[side(k)])?;
                }
            }
            Pattern::Straight | Pattern::HeadOffset => {}
        }
        let period_s = if p.pattern.uses_fins() {
            common_period_s(&[p.caudal_frequency_hz, p.pectoral_frequency_hz])
        } else {
            1.0 / p.caudal_frequency_hz
        };
        let mut gait = PatternGait {
            params: p,
            caudal,
            head_yaw,
            swing,
            flap,
            mirror,
            caudal_bias: caudal_sign * p.caudal_bias_rad,
            period_s,
            table: [(None, Drive::Offset { angle: 0.0 }, false); 6],
        };
        let drives = gait.drives();
        // The (frequency, phase) of the last oscillation, in bits: equal bits give the
        // same phase at every time, hence the same sine.
        let mut last: Option<(u64, u64)> = None;
        gait.table = drives.map(|(id, drive, _)| {
            let mut shares = false;
            if let Drive::Oscillate {
                amplitude,
                frequency_hz,
                phase_rad,
                ..
            } = drive
                && amplitude != 0.0
            {
                let key = (frequency_hz.to_bits(), phase_rad.to_bits());
                shares = last == Some(key);
                last = Some(key);
            }
            (id, drive, shares)
        });
        // Every commanded angle within its joint's limits, read from the same list of
        // drives that `sample` follows.
        for (id, drive, what) in drives {
            let Some(id) = id else { continue };
            let range = match drive {
                Drive::Oscillate {
                    amplitude, bias, ..
                } => [bias + amplitude, bias - amplitude],
                Drive::Offset { angle } => [angle, angle],
            };
            check_limits(&robot.joints()[id.0], what, range)?;
        }
        Ok(gait)
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &GaitParams {
        &self.params
    }
}

impl JointTrajectory for PatternGait {
    #[inline]
    fn sample(&self, t: f64, out: &mut [JointMotion]) {
        for m in out.iter_mut() {
            *m = JointMotion::default();
        }
        let r = ramp(t, self.params.ramp_s);
        let (s, ds, dds) = r;
        // The sine and cosine of the last oscillation's phase (see `table`).
        let mut sin_cos = (0.0, 1.0);
        for &(id, drive, shares_phase) in &self.table {
            let motion = match drive {
                // A held joint (amplitude 0, either sign): no sine.
                Drive::Oscillate {
                    amplitude: 0.0,
                    bias,
                    ..
                } => held(r, bias),
                Drive::Oscillate {
                    amplitude,
                    bias,
                    frequency_hz,
                    phase_rad,
                } => {
                    let (omega, phase) = phase_at(t, frequency_hz, phase_rad);
                    if !shares_phase {
                        sin_cos = tursiops_fastmath::sin_cos(phase);
                    }
                    swinging(r, amplitude, bias, omega, phase, sin_cos)
                }
                Drive::Offset { angle } => JointMotion {
                    angle_rad: s * angle,
                    rate_rad_s: ds * angle,
                    acceleration_rad_s2: dds * angle,
                    frequency_hz: 0.0,
                    stroke_time_s: if ds != 0.0 { t } else { f64::INFINITY },
                },
            };
            // Computed before the slot is looked up, so that a drive sharing this phase
            // finds its sine even where the slot is missing.
            if let Some(slot) = id.and_then(|id| out.get_mut(id.0)) {
                *slot = motion;
            }
        }
    }

    fn held_from(&self, joint: JointId) -> Option<(f64, f64)> {
        let ramp = self.params.ramp_s.max(0.0);
        let mut held = Some((0.0, 0.0));
        for &(id, drive, _) in &self.table {
            if id != Some(joint) {
                continue;
            }
            let angle = match drive {
                Drive::Oscillate {
                    amplitude, bias, ..
                } => {
                    if amplitude != 0.0 {
                        return None;
                    }
                    bias
                }
                Drive::Offset { angle } => angle,
            };
            // Ramped in: still once the ramp is over (its rate vanishes there).
            held = Some((if angle == 0.0 { 0.0 } else { ramp }, angle));
        }
        held
    }

    fn constant_angle(&self, joint: JointId) -> Option<f64> {
        self.held_from(joint)
            .and_then(|(t, angle)| (t == 0.0).then_some(angle))
    }

    fn period_s(&self) -> f64 {
        self.period_s
    }

    /// The caudal beat's period, or the pectoral fins' where they are faster.
    fn fastest_period_s(&self) -> f64 {
        let p = &self.params;
        let mut fastest = p.caudal_frequency_hz;
        if p.pattern.uses_fins() {
            fastest = fastest.max(p.pectoral_frequency_hz);
        }
        1.0 / fastest
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A drive that shares the previous oscillation's sine gets exactly what evaluating
    /// its own gives, and only drives of the same frequency and phase share: Pattern IV
    /// at the default frequencies (caudal and inner flap both at 1 Hz, phase 0), at
    /// different frequencies, and with the outer fin flapping half a cycle behind.
    #[test]
    fn shared_phases_are_the_drives_own() {
        let robot = Robot::dolphin().expect("embedded dolphin");
        let cases = [(1.0, 1.0, 0.0, 1), (1.0, 1.7, 0.0, 0), (1.0, 1.0, 0.5, 1)];
        for (caudal_hz, pectoral_hz, ratio, sharing) in cases {
            let params = GaitParams {
                pattern: Pattern::HeadAndFins,
                caudal_frequency_hz: caudal_hz,
                pectoral_frequency_hz: pectoral_hz,
                outer_amplitude_ratio: ratio,
                head_offset_rad: 0.3,
                ramp_s: 2.0,
                ..GaitParams::default()
            };
            let gait = PatternGait::new(&robot, params).expect("valid gait");
            let flagged = gait.table.iter().filter(|(_, _, shares)| *shares).count();
            assert_eq!(
                flagged, sharing,
                "{caudal_hz} Hz, {pectoral_hz} Hz, ratio {ratio}"
            );
            let mut out = vec![JointMotion::default(); robot.joints().len()];
            for t in [0.0, 0.37, 1.5, 2.0, 7.25, 130.9] {
                gait.sample(t, &mut out);
                let r = ramp(t, params.ramp_s);
                for &(id, drive, _) in &gait.table {
                    let (
                        Some(id),
                        Drive::Oscillate {
                            amplitude,
                            bias,
                            frequency_hz,
                            phase_rad,
                        },
                    ) = (id, drive)
                    else {
                        continue;
                    };
                    let own = oscillation(t, r, amplitude, bias, frequency_hz, phase_rad);
                    let got = out[id.0];
                    assert_eq!(got.angle_rad.to_bits(), own.angle_rad.to_bits(), "t = {t}");
                    assert_eq!(
                        got.rate_rad_s.to_bits(),
                        own.rate_rad_s.to_bits(),
                        "t = {t}"
                    );
                    assert_eq!(got.stroke_time_s, own.stroke_time_s, "t = {t}");
                    assert_eq!(
                        got.acceleration_rad_s2.to_bits(),
                        own.acceleration_rad_s2.to_bits(),
                        "t = {t}"
                    );
                }
            }
        }
    }
}
