//! Gait files: the parameters of a [`PatternGait`](crate::PatternGait) in TOML, angles in
//! degrees (keys say so). Every key is optional; missing keys take the defaults of
//! [`GaitParams`]. Unknown keys are errors.
//!
//! ```toml
//! pattern = "IV"
//! direction = "left"
//! pectoral_frequency_hz = 1.0
//! head_offset_deg = 30.0
//! caudal_frequency_hz = 1.0
//! caudal_amplitude_deg = 12.0
//!
//! [joints]            # optional: joint names for another robot
//! caudal = "tail"
//! ```

use std::path::Path;

use serde::Deserialize;

use crate::error::GaitError;
use crate::params::{GaitParams, JointNames};

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct GaitFile {
    pattern: Option<String>,
    direction: Option<String>,
    caudal_frequency_hz: Option<f64>,
    caudal_amplitude_deg: Option<f64>,
    caudal_bias_deg: Option<f64>,
    pectoral_frequency_hz: Option<f64>,
    flap_amplitude_deg: Option<f64>,
    swing_amplitude_deg: Option<f64>,
    outer_amplitude_ratio: Option<f64>,
    pectoral_phase_deg: Option<f64>,
    swing_bias_deg: Option<f64>,
    pectoral_posture_deg: Option<f64>,
    outer_posture_deg: Option<f64>,
    head_offset_deg: Option<f64>,
    ramp_s: Option<f64>,
    joints: Option<JointsFile>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct JointsFile {
    caudal: Option<String>,
    head_yaw: Option<String>,
    swing: Option<[String; 2]>,
    flap: Option<[String; 2]>,
}

/// A parsed gait file: parameters and joint names.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitSpec {
    /// The parameters (SI units).
    pub params: GaitParams,
    /// The joint names.
    pub joints: JointNames,
}

impl GaitSpec {
    /// Parses a gait file's text; `path` labels errors. Missing keys take the defaults of
    /// [`GaitParams`].
    pub fn from_toml(text: &str, path: &Path) -> Result<GaitSpec, GaitError> {
        GaitSpec::from_toml_over(text, path, GaitParams::default())
    }

    /// Parses a gait file's text over `base`: keys present replace base values.
    pub fn from_toml_over(
        text: &str,
        path: &Path,
        base: GaitParams,
    ) -> Result<GaitSpec, GaitError> {
        let file: GaitFile = toml::from_str(text).map_err(|e| GaitError::File {
            path: path.display().to_string(),
            message: tursiops_robot::toml_message(Some(text), &e),
        })?;
        GaitSpec::from_file(file, path, base)
    }

    /// A gait table already parsed (a model file's `[gait_defaults]`) over `base`; `path`
    /// labels errors.
    pub fn from_table(
        table: &toml::Table,
        path: &Path,
        base: GaitParams,
    ) -> Result<GaitSpec, GaitError> {
        let file: GaitFile =
            toml::Value::Table(table.clone())
                .try_into()
                .map_err(|e: toml::de::Error| GaitError::File {
                    path: path.display().to_string(),
                    message: tursiops_robot::toml_message(None, &e),
                })?;
        GaitSpec::from_file(file, path, base)
    }

    fn from_file(file: GaitFile, path: &Path, base: GaitParams) -> Result<GaitSpec, GaitError> {
        let mut p = base;
        // The same names as the flags take, the file named in the message.
        let in_file = |e: GaitError| match e {
            GaitError::InvalidValue { key, value, reason } => GaitError::File {
                path: path.display().to_string(),
                message: format!("`{key}` = {value}: {reason}"),
            },
            e => e,
        };
        if let Some(s) = &file.pattern {
            p.pattern = s.parse().map_err(in_file)?;
        }
        if let Some(s) = &file.direction {
            p.direction = s.parse().map_err(in_file)?;
        }
        let deg = f64::to_radians;
        macro_rules! set {
            ($field:ident, $key:ident) => {
                if let Some(v) = file.$key {
                    p.$field = v;
                }
            };
            ($field:ident, $key:ident, deg) => {
                if let Some(v) = file.$key {
                    p.$field = deg(v);
                }
            };
        }
        set!(caudal_frequency_hz, caudal_frequency_hz);
        set!(caudal_amplitude_rad, caudal_amplitude_deg, deg);
        set!(caudal_bias_rad, caudal_bias_deg, deg);
        set!(pectoral_frequency_hz, pectoral_frequency_hz);
        set!(flap_amplitude_rad, flap_amplitude_deg, deg);
        set!(swing_amplitude_rad, swing_amplitude_deg, deg);
        set!(outer_amplitude_ratio, outer_amplitude_ratio);
        set!(pectoral_phase_rad, pectoral_phase_deg, deg);
        set!(swing_bias_rad, swing_bias_deg, deg);
        set!(pectoral_posture_rad, pectoral_posture_deg, deg);
        if let Some(v) = file.outer_posture_deg {
            p.outer_posture_rad = Some(deg(v));
        }
        set!(head_offset_rad, head_offset_deg, deg);
        set!(ramp_s, ramp_s);
        let mut joints = JointNames::default();
        if let Some(j) = file.joints {
            if let Some(v) = j.caudal {
                joints.caudal = v;
            }
            if let Some(v) = j.head_yaw {
                joints.head_yaw = v;
            }
            if let Some(v) = j.swing {
                joints.swing = v;
            }
            if let Some(v) = j.flap {
                joints.flap = v;
            }
        }
        Ok(GaitSpec { params: p, joints })
    }

    /// The value of the numeric gait-file key `key` in `params`, in the file's units
    /// (degrees for the `_deg` keys): the inverse of the parser's mapping. `None` for an
    /// unknown or non-numeric key.
    #[must_use]
    pub fn value(params: &GaitParams, key: &str) -> Option<f64> {
        Some(match key {
            "caudal_frequency_hz" => params.caudal_frequency_hz,
            "caudal_amplitude_deg" => params.caudal_amplitude_rad.to_degrees(),
            "caudal_bias_deg" => params.caudal_bias_rad.to_degrees(),
            "pectoral_frequency_hz" => params.pectoral_frequency_hz,
            "flap_amplitude_deg" => params.flap_amplitude_rad.to_degrees(),
            "swing_amplitude_deg" => params.swing_amplitude_rad.to_degrees(),
            "outer_amplitude_ratio" => params.outer_amplitude_ratio,
            "pectoral_phase_deg" => params.pectoral_phase_rad.to_degrees(),
            "swing_bias_deg" => params.swing_bias_rad.to_degrees(),
            "pectoral_posture_deg" => params.pectoral_posture_rad.to_degrees(),
            "outer_posture_deg" => params
                .outer_posture_rad
                .unwrap_or(params.pectoral_posture_rad)
                .to_degrees(),
            "head_offset_deg" => params.head_offset_rad.to_degrees(),
            "ramp_s" => params.ramp_s,
            _ => return None,
        })
    }

    /// Reads and parses a gait file.
    pub fn load(path: impl AsRef<Path>) -> Result<GaitSpec, GaitError> {
        GaitSpec::load_over(path, GaitParams::default())
    }

    /// Reads and parses a gait file over `base`.
    pub fn load_over(path: impl AsRef<Path>, base: GaitParams) -> Result<GaitSpec, GaitError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| GaitError::File {
            path: path.display().to_string(),
            message: format!("cannot read: {e}"),
        })?;
        GaitSpec::from_toml_over(&text, path, base)
    }
}
