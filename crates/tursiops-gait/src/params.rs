//! The parameters of a pattern gait and the joints it drives.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;
use std::sync::OnceLock;

use crate::error::GaitError;
use crate::pattern::{Direction, Pattern};
use crate::spec::GaitSpec;

/// Parameters of a [`PatternGait`](crate::PatternGait). Angles in rad, frequencies in Hz, times in s.
///
/// The defaults are the gait the default force model was calibrated with (its
/// `[gait_defaults]`; the paper does not give the amplitudes, see `docs/CALIBRATION.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitParams {
    /// Which pattern.
    pub pattern: Pattern,
    /// Turn direction of the fin asymmetry; `Right` mirrors the whole gait.
    pub direction: Direction,
    /// Caudal beat frequency, Hz. Default: the default model's, 1.0 (assumed).
    pub caudal_frequency_hz: f64,
    /// Caudal beat amplitude, rad. Default: the default model's (calibrated).
    pub caudal_amplitude_rad: f64,
    /// Pectoral fin frequency, Hz (the paper's swept parameter). Default 1.0.
    pub pectoral_frequency_hz: f64,
    /// Flap amplitude of the inner fin (Patterns I, IV), rad. Default: the default model's
    /// (calibrated).
    pub flap_amplitude_rad: f64,
    /// Swing amplitude of the inner fin (Pattern II), rad. Default: the default model's
    /// (calibrated).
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
    /// Posture of the outer pectoral fin in the fin patterns, rad, where it differs from
    /// the inner fin's (`None`, the default: both hold `pectoral_posture_rad`). With the
    /// outer fin still (`outer_amplitude_ratio` 0) this is the passive fin's posture:
    /// upright (pi/2, eq. 22) it brakes the outer side, level (0, as Pattern III holds
    /// both fins) it is feathered.
    pub outer_posture_rad: Option<f64>,
    /// Head yaw offset, rad, positive to the left (Patterns III, IV). Default 0.
    pub head_offset_rad: f64,
    /// Duration of the smooth ramp-in of every amplitude and offset, s. Default 2.
    pub ramp_s: f64,
}

/// The highest caudal beat frequency a gait may ask for, Hz.
pub const MAX_CAUDAL_FREQUENCY_HZ: f64 = 20.0;

/// The highest pectoral fin frequency a gait may ask for, Hz.
pub const MAX_PECTORAL_FREQUENCY_HZ: f64 = 10.0;

/// The default force model, whose `[gait_defaults]` hold the gait it was calibrated with
/// (the amplitudes the paper does not give): [`GaitParams::default`] reads them from here.
const DEFAULT_MODEL: &str = include_str!("../../../models/paper-quasi-steady.toml");

impl GaitParams {
    /// The values of the keys the default model's `[gait_defaults]` leaves out (and of all
    /// of them should the embedded file not parse, which a test rules out): straight
    /// swimming to the left at 1 Hz, no offsets, a 2 s ramp, fins upright and in
    /// antiphase, no beat.
    const BASE: GaitParams = GaitParams {
        pattern: Pattern::Straight,
        direction: Direction::Left,
        caudal_frequency_hz: 1.0,
        caudal_amplitude_rad: 0.0,
        pectoral_frequency_hz: 1.0,
        flap_amplitude_rad: 0.0,
        swing_amplitude_rad: 0.0,
        outer_amplitude_ratio: 0.0,
        pectoral_phase_rad: PI,
        caudal_bias_rad: 0.0,
        swing_bias_rad: 0.0,
        pectoral_posture_rad: FRAC_PI_2,
        outer_posture_rad: None,
        head_offset_rad: 0.0,
        ramp_s: 2.0,
    };
}

/// The default model's `[gait_defaults]` over [`GaitParams::BASE`].
fn model_defaults() -> Result<GaitParams, GaitError> {
    let path = Path::new("models/paper-quasi-steady.toml");
    let bad = |message: String| GaitError::File {
        path: path.display().to_string(),
        message,
    };
    let table: toml::Table = toml::from_str(DEFAULT_MODEL)
        .map_err(|e| bad(tursiops_robot::toml_message(Some(DEFAULT_MODEL), &e)))?;
    let gait = table
        .get("gait_defaults")
        .and_then(|g| g.as_table())
        .ok_or_else(|| bad("no [gait_defaults] table".into()))?;
    Ok(GaitSpec::from_table(gait, path, GaitParams::BASE)?.params)
}

impl Default for GaitParams {
    /// The gait the default force model was calibrated with: its `[gait_defaults]`
    /// (`models/paper-quasi-steady.toml`), straight swimming, parsed once.
    fn default() -> Self {
        static DEFAULT: OnceLock<GaitParams> = OnceLock::new();
        *DEFAULT.get_or_init(|| model_defaults().unwrap_or(GaitParams::BASE))
    }
}

/// Names of the joints a [`PatternGait`](crate::PatternGait) drives; a robot without some of them can still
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded default model parses, and its `[gait_defaults]` set what they say.
    #[test]
    fn defaults_come_from_the_default_model() {
        let d = model_defaults().expect("the default model's [gait_defaults] parse");
        assert_eq!(d, GaitParams::default());
        assert_ne!(d, GaitParams::BASE, "the model sets the amplitudes");
        let table: toml::Table = toml::from_str(DEFAULT_MODEL).expect("model parses");
        let g = table["gait_defaults"].as_table().expect("a table");
        let deg = |k: &str| g[k].as_float().expect("a number").to_radians();
        assert_eq!(d.caudal_amplitude_rad, deg("caudal_amplitude_deg"));
        assert_eq!(d.flap_amplitude_rad, deg("flap_amplitude_deg"));
        assert_eq!(d.swing_amplitude_rad, deg("swing_amplitude_deg"));
        assert_eq!(d.pectoral_posture_rad, deg("pectoral_posture_deg"));
    }
}
