//! The parameters of a pattern gait and the joints it drives.

use std::f64::consts::PI;

use crate::pattern::{Direction, Pattern};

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
