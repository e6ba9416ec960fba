//! The turning patterns of the paper (Section II.B) as joint trajectories.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::str::FromStr;

use tursiops_robot::{Joint, JointId, JointMotion, JointTrajectory, Robot};

use crate::error::GaitError;

/// The paper's turning patterns, plus straight swimming.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pattern {
    /// Caudal beat only, fins level and still, head straight.
    Straight,
    /// Pattern I, flapping-wing: the flap joints sweep the fins front and back, the swing
    /// joints stay still.
    Flapping,
    /// Pattern II, swinging-wing: the swing joints feather the fins differentially, the
    /// flap joints stay still.
    Swinging,
    /// Pattern III, head offset: fins still and level, head yawed to a fixed offset.
    HeadOffset,
    /// Pattern IV: head offset and flapping pectoral fins together.
    HeadAndFins,
}

impl Pattern {
    /// The paper's label: "straight", "I", "II", "III", "IV".
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Pattern::Straight => "straight",
            Pattern::Flapping => "I",
            Pattern::Swinging => "II",
            Pattern::HeadOffset => "III",
            Pattern::HeadAndFins => "IV",
        }
    }

    /// Whether the pectoral fins oscillate in this pattern.
    #[must_use]
    pub fn uses_fins(self) -> bool {
        matches!(
            self,
            Pattern::Flapping | Pattern::Swinging | Pattern::HeadAndFins
        )
    }

    /// Whether the head is offset in this pattern.
    #[must_use]
    pub fn uses_head(self) -> bool {
        matches!(self, Pattern::HeadOffset | Pattern::HeadAndFins)
    }
}

impl std::fmt::Display for Pattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

impl FromStr for Pattern {
    type Err = GaitError;
    fn from_str(s: &str) -> Result<Pattern, GaitError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "straight" | "s" => Ok(Pattern::Straight),
            "i" | "1" | "flapping" => Ok(Pattern::Flapping),
            "ii" | "2" | "swinging" => Ok(Pattern::Swinging),
            "iii" | "3" | "head" | "head-offset" => Ok(Pattern::HeadOffset),
            "iv" | "4" | "head-and-fins" => Ok(Pattern::HeadAndFins),
            _ => Err(GaitError::InvalidValue {
                key: "pattern".into(),
                value: s.to_string(),
                reason: "expected one of straight, I, II, III, IV".into(),
            }),
        }
    }
}

/// Turn direction. A right turn is the mirror image of a left turn through the body's
/// x-z plane: head offset negated, left and right fins exchanged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Direction {
    /// Counter-clockwise seen from above (positive yaw rate).
    #[default]
    Left,
    /// Clockwise seen from above.
    Right,
}

impl FromStr for Direction {
    type Err = GaitError;
    fn from_str(s: &str) -> Result<Direction, GaitError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "left" | "l" => Ok(Direction::Left),
            "right" | "r" => Ok(Direction::Right),
            _ => Err(GaitError::InvalidValue {
                key: "direction".into(),
                value: s.to_string(),
                reason: "expected left or right".into(),
            }),
        }
    }
}

/// Parameters of a [`PatternGait`]. Angles in rad, frequencies in Hz, times in s.
///
/// Defaults marked *calibrated* are not given by the paper (see `docs/MODEL.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitParams {
    /// Which pattern.
    pub pattern: Pattern,
    /// Turn direction of the fin asymmetry; `Right` mirrors the whole gait.
    pub direction: Direction,
    /// Caudal beat frequency, Hz. Default 1.0 (calibrated).
    pub caudal_frequency_hz: f64,
    /// Caudal beat amplitude, rad. Default 10.609 deg (calibrated: the default model's
    /// `[gait_defaults]`, `models/paper-quasi-steady.toml`, as every calibrated default here).
    pub caudal_amplitude_rad: f64,
    /// Pectoral fin frequency, Hz (the paper's swept parameter). Default 1.0.
    pub pectoral_frequency_hz: f64,
    /// Flap amplitude of the inner fin (Patterns I, IV), rad. Default 19.313 deg (calibrated).
    pub flap_amplitude_rad: f64,
    /// Swing amplitude of the inner fin (Pattern II), rad. Default 15.996 deg (calibrated).
    pub swing_amplitude_rad: f64,
    /// Outer-fin amplitude as a fraction of the inner fin's. 0 moves the inner fin alone
    /// (the paper's "swing of the unilateral pectoral fin"); 1 is symmetric, which gives
    /// no mean yaw moment. Default 0.
    pub outer_amplitude_ratio: f64,
    /// Phase of the outer fin behind the inner fin, rad. Default pi.
    pub pectoral_phase_rad: f64,
    /// Constant offset of the caudal joint, rad: how a fish with a yawing tail turns
    /// (mirrored for a right turn when the joint yaws). Default 0.
    pub caudal_bias_rad: f64,
    /// Constant swing (feathering) angle of the inner fin in the fin patterns, rad, on
    /// top of the posture. Default 0.
    pub swing_bias_rad: f64,
    /// Posture of both pectoral fins in the fin patterns (I, II, IV): the swing angle they
    /// hold (I, IV) or oscillate about (II), rad. 0 keeps them level, as Pattern III's
    /// fins are; pi/2 (default) is the paper's eq. 22, whose normal at zero joint angles
    /// points forward (fin upright, broadside to the flow). Pattern III holds the fins
    /// level whatever this is (the paper says so).
    pub pectoral_posture_rad: f64,
    /// Head yaw offset, rad, positive to the left (Patterns III, IV). Default 0.
    pub head_offset_rad: f64,
    /// Duration of the smooth ramp-in of every amplitude and offset, s. Default 2.
    pub ramp_s: f64,
}

impl Default for GaitParams {
    fn default() -> Self {
        GaitParams {
            pattern: Pattern::Straight,
            direction: Direction::Left,
            caudal_frequency_hz: 1.0,
            caudal_amplitude_rad: 8.110418687805756f64.to_radians(),
            pectoral_frequency_hz: 1.0,
            flap_amplitude_rad: 60.0f64.to_radians(),
            swing_amplitude_rad: 33.76031611608968f64.to_radians(),
            outer_amplitude_ratio: 0.0,
            pectoral_phase_rad: PI,
            caudal_bias_rad: 0.0,
            swing_bias_rad: 0.0,
            pectoral_posture_rad: std::f64::consts::FRAC_PI_2,
            head_offset_rad: 0.0,
            ramp_s: 2.0,
        }
    }
}

/// Names of the joints a [`PatternGait`] drives; a robot without some of them can still
/// run the patterns that do not need them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JointNames {
    /// Caudal beat joint.
    pub caudal: String,
    /// Head yaw joint.
    pub head_yaw: String,
    /// Left and right swing joints.
    pub swing: [String; 2],
    /// Left and right flap joints.
    pub flap: [String; 2],
}

impl Default for JointNames {
    fn default() -> Self {
        JointNames {
            caudal: "caudal".into(),
            head_yaw: "head_yaw".into(),
            swing: ["pectoral_left_swing".into(), "pectoral_right_swing".into()],
            flap: ["pectoral_left_flap".into(), "pectoral_right_flap".into()],
        }
    }
}

/// A gait of the paper's patterns on a concrete robot, with joint handles resolved.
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

/// The smallest period over which oscillations of all `frequencies_hz` repeat, s: the
/// reciprocal of their greatest common divisor at 1 mHz resolution, or the longest single
/// period where that would exceed ten of them.
#[must_use]
pub fn common_period_s(frequencies_hz: &[f64]) -> f64 {
    fn gcd(a: u64, b: u64) -> u64 {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    let active: Vec<f64> = frequencies_hz
        .iter()
        .copied()
        .filter(|f| f.is_finite() && *f > 0.0)
        .collect();
    let Some(longest) = active.iter().map(|f| 1.0 / f).reduce(f64::max) else {
        return 1.0;
    };
    let exact = active
        .iter()
        .all(|f| ((f * 1000.0).round() - f * 1000.0).abs() < 1e-9);
    if exact {
        let g = active
            .iter()
            .map(|f| (f * 1000.0).round() as u64)
            .fold(0, gcd);
        if g > 0 {
            let p = 1000.0 / g as f64;
            if p <= 10.0 * longest {
                return p;
            }
        }
    }
    longest
}

/// Errors with [`GaitError::BeyondLimit`] when any of `values` (rad) lies outside the
/// joint's limits; `what` says what was commanded.
pub(crate) fn check_limits(
    joint: &Joint,
    what: &str,
    values: impl IntoIterator<Item = f64>,
) -> Result<(), GaitError> {
    if let Some((lo, hi)) = joint.limits_rad() {
        for v in values {
            if !joint.within_limits(v) {
                return Err(GaitError::BeyondLimit {
                    joint: joint.name.clone(),
                    what: what.into(),
                    value_deg: v.to_degrees(),
                    lower_deg: lo.to_degrees(),
                    upper_deg: hi.to_degrees(),
                });
            }
        }
    }
    Ok(())
}

/// Quintic smootherstep ramp and its time derivative: 0 at `t <= 0`, 1 at `t >= T`,
/// with zero first and second derivatives at both ends.
#[inline]
pub(crate) fn ramp(t: f64, duration: f64) -> (f64, f64) {
    if duration <= 0.0 || t >= duration {
        return (1.0, 0.0);
    }
    if t <= 0.0 {
        return (0.0, 0.0);
    }
    let x = t / duration;
    let s = x * x * x * (x * (6.0 * x - 15.0) + 10.0);
    let ds = 30.0 * x * x * (1.0 - x) * (1.0 - x) / duration;
    (s, ds)
}

/// `y.floor()` without the libm call it is on the baseline x86-64 target (no SSE4.1
/// `roundsd`): the nearest integer ([`tursiops_robot::round_small`]), less one where that
/// rounded up. Exact for |y| < 2^51; beyond, `f64::floor`.
#[inline]
fn floor(y: f64) -> f64 {
    if y.abs() >= 2_251_799_813_685_248.0 || y.is_nan() {
        return y.floor();
    }
    let r = tursiops_robot::round_small(y);
    if r > y { r - 1.0 } else { r }
}

/// Time since the last reversal of `sin(phase)`'s rate (its extrema at pi/2 + k pi).
#[inline]
pub(crate) fn stroke_time(phase: f64, omega: f64) -> f64 {
    // (phase - pi/2) mod pi by floor: `rem_euclid` goes through a bit-serial software
    // fmod, a third of a gait sample; this differs from it by rounding only.
    let x = phase - FRAC_PI_2;
    let mut r = x - PI * floor(x * (1.0 / PI));
    if r < 0.0 {
        r += PI;
    } else if r >= PI {
        r -= PI;
    }
    r / omega
}

/// The motion of a joint following `s(t) (A sin(2 pi f t + phi_0) + b)` with the ramp
/// `(s, ds/dt)`.
#[inline]
pub(crate) fn oscillation(
    t: f64,
    s: f64,
    ds: f64,
    amplitude: f64,
    bias: f64,
    freq: f64,
    phase0: f64,
) -> JointMotion {
    if amplitude == 0.0 {
        // A held joint (an outer fin at amplitude ratio 0, say): no sine to evaluate.
        return held(s, ds, bias);
    }
    let (omega, phase) = phase_at(t, freq, phase0);
    swinging(
        s,
        ds,
        amplitude,
        bias,
        omega,
        phase,
        tursiops_robot::sin_cos(phase),
    )
}

/// The angular frequency `2 pi f` and the phase `2 pi f t + phi_0` at time `t`.
#[inline]
fn phase_at(t: f64, freq: f64, phase0: f64) -> (f64, f64) {
    let omega = TAU * freq;
    (omega, omega * t + phase0)
}

/// A joint held at `s(t) b`.
#[inline]
fn held(s: f64, ds: f64, bias: f64) -> JointMotion {
    JointMotion {
        angle_rad: s * bias,
        rate_rad_s: ds * bias,
        stroke_time_s: f64::INFINITY,
    }
}

/// [`oscillation`] at angular frequency `omega` and `phase` (`omega t + phi_0`), given
/// the phase's sine and cosine.
#[inline]
fn swinging(
    s: f64,
    ds: f64,
    amplitude: f64,
    bias: f64,
    omega: f64,
    phase: f64,
    (sin, cos): (f64, f64),
) -> JointMotion {
    JointMotion {
        angle_rad: s * (amplitude * sin + bias),
        rate_rad_s: ds * (amplitude * sin + bias) + s * amplitude * omega * cos,
        stroke_time_s: stroke_time(phase, omega),
    }
}

fn check_finite(key: &str, v: f64) -> Result<f64, GaitError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(GaitError::InvalidValue {
            key: key.into(),
            value: format!("{v}"),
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
            value: format!("{v}"),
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
            value: format!("{v}"),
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
        check_positive("caudal_frequency_hz", p.caudal_frequency_hz, 20.0)?;
        check_non_negative("caudal_amplitude_rad", p.caudal_amplitude_rad)?;
        check_non_negative("flap_amplitude_rad", p.flap_amplitude_rad)?;
        check_non_negative("swing_amplitude_rad", p.swing_amplitude_rad)?;
        check_non_negative("outer_amplitude_ratio", p.outer_amplitude_ratio)?;
        check_non_negative("ramp_s", p.ramp_s)?;
        check_finite("pectoral_phase_rad", p.pectoral_phase_rad)?;
        check_finite("swing_bias_rad", p.swing_bias_rad)?;
        check_finite("pectoral_posture_rad", p.pectoral_posture_rad)?;
        check_finite("caudal_bias_rad", p.caudal_bias_rad)?;
        check_finite("head_offset_rad", p.head_offset_rad)?;
        if p.pattern.uses_fins() {
            check_positive("pectoral_frequency_hz", p.pectoral_frequency_hz, 10.0)?;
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
                    let b = p.pectoral_posture_rad + if k == 0 { p.swing_bias_rad } else { 0.0 };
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
                } => [bias - amplitude, bias + amplitude],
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

/// What the pattern does to one joint.
#[derive(Clone, Copy, Debug)]
enum Drive {
    /// `s(t) (A sin(2 pi f t + phi_0) + b)`.
    Oscillate {
        amplitude: f64,
        bias: f64,
        frequency_hz: f64,
        phase_rad: f64,
    },
    /// `s(t) angle`: ramped to a held offset (the head).
    Offset { angle: f64 },
}

impl PatternGait {
    /// Every joint the pattern drives and how (at most six; `None` ids are unused
    /// slots). Joints not listed stay at rest. Built once, in `new`: its limit check
    /// reads it with the labels (what each entry commands, in words, for the message),
    /// and [`JointTrajectory::sample`] and [`JointTrajectory::held_from`] read the same
    /// list without them (`table`).
    fn drives(&self) -> [(Option<JointId>, Drive, &'static str); 6] {
        let p = &self.params;
        let f = p.pectoral_frequency_hz;
        let ratio = p.outer_amplitude_ratio;
        let osc = |amplitude: f64, bias: f64, phase_rad: f64| Drive::Oscillate {
            amplitude,
            bias,
            frequency_hz: f,
            phase_rad,
        };
        let unused = (None, Drive::Offset { angle: 0.0 }, "");
        let caudal = (
            self.caudal,
            Drive::Oscillate {
                amplitude: p.caudal_amplitude_rad,
                bias: self.caudal_bias,
                frequency_hz: p.caudal_frequency_hz,
                phase_rad: 0.0,
            },
            "caudal amplitude + bias",
        );
        let head = if p.pattern.uses_head() {
            (
                self.head_yaw,
                Drive::Offset {
                    angle: self.mirror * p.head_offset_rad,
                },
                "head offset",
            )
        } else {
            unused
        };
        let posture = p.pectoral_posture_rad;
        let held = "pectoral posture + swing bias";
        let swung = "swing amplitude + posture + bias";
        let fins = match p.pattern {
            Pattern::Flapping | Pattern::HeadAndFins => [
                (
                    self.flap[0],
                    osc(p.flap_amplitude_rad, 0.0, 0.0),
                    "flap amplitude",
                ),
                (
                    self.flap[1],
                    osc(ratio * p.flap_amplitude_rad, 0.0, -p.pectoral_phase_rad),
                    "flap amplitude",
                ),
                (
                    self.swing[0],
                    osc(0.0, posture + p.swing_bias_rad, 0.0),
                    held,
                ),
                (self.swing[1], osc(0.0, posture, 0.0), held),
            ],
            Pattern::Swinging => [
                (
                    self.swing[0],
                    osc(p.swing_amplitude_rad, posture + p.swing_bias_rad, 0.0),
                    swung,
                ),
                (
                    self.swing[1],
                    osc(
                        ratio * p.swing_amplitude_rad,
                        posture,
                        -p.pectoral_phase_rad,
                    ),
                    swung,
                ),
                unused,
                unused,
            ],
            Pattern::Straight | Pattern::HeadOffset => [unused; 4],
        };
        [caudal, head, fins[0], fins[1], fins[2], fins[3]]
    }
}

impl JointTrajectory for PatternGait {
    #[inline]
    fn sample(&self, t: f64, out: &mut [JointMotion]) {
        for m in out.iter_mut() {
            *m = JointMotion::default();
        }
        let (s, ds) = ramp(t, self.params.ramp_s);
        // The sine and cosine of the last oscillation's phase (see `table`).
        let mut sin_cos = (0.0, 1.0);
        for &(id, drive, shares_phase) in &self.table {
            let motion = match drive {
                // A held joint (amplitude 0, either sign): no sine.
                Drive::Oscillate {
                    amplitude: 0.0,
                    bias,
                    ..
                } => held(s, ds, bias),
                Drive::Oscillate {
                    amplitude,
                    bias,
                    frequency_hz,
                    phase_rad,
                } => {
                    let (omega, phase) = phase_at(t, frequency_hz, phase_rad);
                    if !shares_phase {
                        sin_cos = tursiops_robot::sin_cos(phase);
                    }
                    swinging(s, ds, amplitude, bias, omega, phase, sin_cos)
                }
                Drive::Offset { angle } => JointMotion {
                    angle_rad: s * angle,
                    rate_rad_s: ds * angle,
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
                let (s, ds) = ramp(t, params.ramp_s);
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
                    let own = oscillation(t, s, ds, amplitude, bias, frequency_hz, phase_rad);
                    let got = out[id.0];
                    assert_eq!(got.angle_rad.to_bits(), own.angle_rad.to_bits(), "t = {t}");
                    assert_eq!(
                        got.rate_rad_s.to_bits(),
                        own.rate_rad_s.to_bits(),
                        "t = {t}"
                    );
                    assert_eq!(got.stroke_time_s, own.stroke_time_s, "t = {t}");
                }
            }
        }
    }

    /// The two-addition floor is `f64::floor` on integers, half-integers, their
    /// neighbours, both signs and the fallback range.
    #[test]
    fn floor_matches_the_standard_library() {
        for k in -3000..=3000 {
            let base = k as f64 * 0.5;
            for y in [
                base,
                base + 1e-12,
                base - 1e-12,
                f64::from_bits(base.to_bits() + 1),
                base + 0.25,
            ] {
                assert_eq!(floor(y), y.floor(), "{y}");
            }
        }
        for y in [0.0, -0.0, 4.5e15, -4.5e15, 1e300, -1e300, f64::INFINITY] {
            assert_eq!(floor(y), y.floor(), "{y}");
        }
        assert!(floor(f64::NAN).is_nan());
    }

    /// The floor-based stroke clock agrees with the Euclidean remainder it replaced, for
    /// phases over long runs and of either sign, and stays in `[0, pi / omega)`.
    #[test]
    fn stroke_time_matches_the_euclidean_remainder() {
        let omega = TAU * 1.3;
        let mut phase = -50.0;
        while phase < 5000.0 {
            let got = stroke_time(phase, omega);
            let want = (phase - FRAC_PI_2).rem_euclid(PI) / omega;
            assert!((0.0..PI / omega).contains(&got), "{phase}: {got}");
            // Away from the wrap-around the two agree to rounding.
            let wrap = want.min(PI / omega - want);
            if wrap > 1e-9 {
                assert!((got - want).abs() < 1e-12, "{phase}: {got} vs {want}");
            }
            phase += 0.377;
        }
    }
}
