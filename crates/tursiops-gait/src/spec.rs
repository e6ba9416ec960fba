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

use serde::{Deserialize, Serialize};

use crate::error::GaitError;
use crate::params::{GaitParams, JointNames, MAX_CAUDAL_FREQUENCY_HZ, MAX_PECTORAL_FREQUENCY_HZ};
use crate::pattern::{Direction, Pattern};

/// One layer of a gait: the keys of a gait file (or of a model's `[gait_defaults]`), each
/// optional, in the file's units (degrees where the key says so). A gait is built as
/// layers over a base ([`GaitOverrides::apply`]): the built-in defaults, the model's
/// `[gait_defaults]`, a gait file, then a program's or the command line's own settings.
/// This type is the only reader of those keys; every value present is checked, whether
/// or not the pattern uses it.
///
/// ```
/// use std::path::Path;
/// use tursiops_gait::{GaitOverrides, GaitSpec, Pattern};
/// let file = GaitOverrides::from_toml("pattern = \"III\"\nhead_offset_deg = 20\n", Path::new("g.toml"))?;
/// let gait = file.apply(GaitSpec::default(), Some(Path::new("g.toml")))?;
/// assert_eq!(gait.params.pattern, Pattern::HeadOffset);
/// assert!((gait.params.head_offset_rad - 20f64.to_radians()).abs() < 1e-15);
/// let bad = GaitOverrides { ramp_s: Some(-1.0), ..GaitOverrides::default() };
/// assert!(bad.apply(GaitSpec::default(), None).is_err());
/// # Ok::<(), tursiops_gait::GaitError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // each field is the gait-file key of the same name (module docs)
pub struct GaitOverrides {
    pub pattern: Option<Pattern>,
    pub direction: Option<Direction>,
    pub caudal_frequency_hz: Option<f64>,
    pub caudal_amplitude_deg: Option<f64>,
    pub caudal_bias_deg: Option<f64>,
    pub pectoral_frequency_hz: Option<f64>,
    pub flap_amplitude_deg: Option<f64>,
    pub swing_amplitude_deg: Option<f64>,
    pub outer_amplitude_ratio: Option<f64>,
    pub pectoral_phase_deg: Option<f64>,
    pub swing_bias_deg: Option<f64>,
    pub pectoral_posture_deg: Option<f64>,
    pub outer_posture_deg: Option<f64>,
    pub head_offset_deg: Option<f64>,
    pub ramp_s: Option<f64>,
    /// Joint names for another robot.
    pub joints: Option<JointOverrides>,
}

/// The `[joints]` table of a gait file: the names of the joints a pattern drives.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointOverrides {
    /// The caudal joint.
    pub caudal: Option<String>,
    /// The head-yaw joint.
    pub head_yaw: Option<String>,
    /// The left and right swing joints.
    pub swing: Option<[String; 2]>,
    /// The left and right flap joints.
    pub flap: Option<[String; 2]>,
}

/// What a numeric gait key may hold.
#[derive(Clone, Copy)]
enum Rule {
    /// Any finite value.
    Finite,
    /// Finite and not negative (amplitudes, ratios, durations).
    NotNegative,
    /// Positive and at most this (frequencies).
    Positive(f64),
}

impl GaitOverrides {
    /// Parses a gait file's text; `path` labels errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<GaitOverrides, GaitError> {
        toml::from_str(text).map_err(|e| GaitError::File {
            path: path.display().to_string(),
            message: tursiops_robot::toml_message(Some(text), &e),
        })
    }

    /// A gait table already parsed (a model file's `[gait_defaults]`); `path` labels errors.
    pub fn from_table(table: &toml::Table, path: &Path) -> Result<GaitOverrides, GaitError> {
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| GaitError::File {
                path: path.display().to_string(),
                message: tursiops_robot::toml_message(None, &e),
            })
    }

    /// Reads and parses a gait file.
    pub fn load(path: impl AsRef<Path>) -> Result<GaitOverrides, GaitError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| GaitError::File {
            path: path.display().to_string(),
            message: format!("cannot read: {e}"),
        })?;
        GaitOverrides::from_toml(&text, path)
    }

    /// The numeric keys, each with its field and rule, in the file's order of keys: the
    /// one table of them.
    fn numbers_mut(&mut self) -> [(&'static str, &mut Option<f64>, Rule); 13] {
        use Rule::{Finite, NotNegative, Positive};
        [
            (
                "caudal_frequency_hz",
                &mut self.caudal_frequency_hz,
                Positive(MAX_CAUDAL_FREQUENCY_HZ),
            ),
            (
                "caudal_amplitude_deg",
                &mut self.caudal_amplitude_deg,
                NotNegative,
            ),
            ("caudal_bias_deg", &mut self.caudal_bias_deg, Finite),
            (
                "pectoral_frequency_hz",
                &mut self.pectoral_frequency_hz,
                Positive(MAX_PECTORAL_FREQUENCY_HZ),
            ),
            (
                "flap_amplitude_deg",
                &mut self.flap_amplitude_deg,
                NotNegative,
            ),
            (
                "swing_amplitude_deg",
                &mut self.swing_amplitude_deg,
                NotNegative,
            ),
            (
                "outer_amplitude_ratio",
                &mut self.outer_amplitude_ratio,
                NotNegative,
            ),
            ("pectoral_phase_deg", &mut self.pectoral_phase_deg, Finite),
            ("swing_bias_deg", &mut self.swing_bias_deg, Finite),
            (
                "pectoral_posture_deg",
                &mut self.pectoral_posture_deg,
                Finite,
            ),
            ("outer_posture_deg", &mut self.outer_posture_deg, Finite),
            ("head_offset_deg", &mut self.head_offset_deg, Finite),
            ("ramp_s", &mut self.ramp_s, NotNegative),
        ]
    }

    /// The numeric keys with their values and rules ([`numbers_mut`](Self::numbers_mut)).
    fn numbers(&self) -> [(&'static str, Option<f64>, Rule); 13] {
        let mut copy = self.clone();
        copy.numbers_mut().map(|(k, v, rule)| (k, *v, rule))
    }

    /// The numeric gait keys, in the file's order.
    #[must_use]
    pub fn numeric_keys() -> [&'static str; 13] {
        GaitOverrides::default().numbers().map(|(k, _, _)| k)
    }

    /// The field of numeric key `key`, to set or read; `None` for another key.
    pub fn number_mut(&mut self, key: &str) -> Option<&mut Option<f64>> {
        self.numbers_mut()
            .into_iter()
            .find(|(k, _, _)| *k == key)
            .map(|(_, v, _)| v)
    }

    /// The value of numeric key `key` in this layer, if the layer sets it.
    #[must_use]
    pub fn value(&self, key: &str) -> Option<f64> {
        self.numbers()
            .iter()
            .find(|(k, _, _)| *k == key)
            .and_then(|(_, v, _)| *v)
    }

    /// Checks every value present against its key's range (whether or not a pattern uses
    /// it). With `source`, an error is a [`GaitError::File`] naming it; without, a
    /// [`GaitError::InvalidValue`] whose key is the gait-file key (a program maps it to
    /// its own name for the setting).
    ///
    /// # Errors
    /// The first value out of its range.
    pub fn check(&self, source: Option<&Path>) -> Result<(), GaitError> {
        for (key, v, rule) in self.numbers() {
            let Some(v) = v else { continue };
            let reason = match rule {
                Rule::Finite if !v.is_finite() => "must be finite".to_string(),
                Rule::NotNegative if !(v.is_finite() && v >= 0.0) => {
                    "must be finite and not negative".to_string()
                }
                Rule::Positive(max) if !(v.is_finite() && v > 0.0 && v <= max) => {
                    format!("must be positive and at most {max}")
                }
                _ => continue,
            };
            let value = tursiops_robot::shown_number(v);
            return Err(match source {
                Some(path) => GaitError::File {
                    path: path.display().to_string(),
                    message: format!("`{key}` = {value}: {reason}"),
                },
                None => GaitError::InvalidValue {
                    key: key.into(),
                    value,
                    reason,
                },
            });
        }
        Ok(())
    }

    /// This layer over `base`: every key present replaces the base's value, after
    /// [`check`](GaitOverrides::check) (`source` labels its errors).
    ///
    /// # Errors
    /// As [`check`](GaitOverrides::check).
    pub fn apply(&self, base: GaitSpec, source: Option<&Path>) -> Result<GaitSpec, GaitError> {
        self.check(source)?;
        let GaitSpec {
            params: mut p,
            mut joints,
        } = base;
        if let Some(v) = self.pattern {
            p.pattern = v;
        }
        if let Some(v) = self.direction {
            p.direction = v;
        }
        let deg = f64::to_radians;
        macro_rules! set {
            ($field:ident, $key:ident) => {
                if let Some(v) = self.$key {
                    p.$field = v;
                }
            };
            ($field:ident, $key:ident, deg) => {
                if let Some(v) = self.$key {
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
        if let Some(v) = self.outer_posture_deg {
            p.outer_posture_rad = Some(deg(v));
        }
        set!(head_offset_rad, head_offset_deg, deg);
        set!(ramp_s, ramp_s);
        if let Some(j) = &self.joints {
            if let Some(v) = &j.caudal {
                joints.caudal.clone_from(v);
            }
            if let Some(v) = &j.head_yaw {
                joints.head_yaw.clone_from(v);
            }
            if let Some(v) = &j.swing {
                joints.swing.clone_from(v);
            }
            if let Some(v) = &j.flap {
                joints.flap.clone_from(v);
            }
        }
        Ok(GaitSpec { params: p, joints })
    }
}

/// A gait: parameters and joint names.
#[derive(Clone, Debug, PartialEq, Default)]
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
        GaitOverrides::from_toml(text, path)?.apply(GaitSpec::over(base), Some(path))
    }

    /// A gait table already parsed (a model file's `[gait_defaults]`) over `base`; `path`
    /// labels errors.
    pub fn from_table(
        table: &toml::Table,
        path: &Path,
        base: GaitParams,
    ) -> Result<GaitSpec, GaitError> {
        GaitOverrides::from_table(table, path)?.apply(GaitSpec::over(base), Some(path))
    }

    /// `params` with the default joint names.
    #[must_use]
    pub fn over(params: GaitParams) -> GaitSpec {
        GaitSpec {
            params,
            joints: JointNames::default(),
        }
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
        GaitOverrides::load(path)?.apply(GaitSpec::over(base), Some(path))
    }
}
