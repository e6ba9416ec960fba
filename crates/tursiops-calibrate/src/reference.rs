//! Reported turning results (`reference/paper-turning.toml`) and measurement files, and
//! the comparison of a model against them.
//!
//! Reference files hold `[[series]]`: a pattern, fixed settings, the swept setting and its
//! values, and the reported `{min, max}` of the yaw rate and the radius over the series.
//! Measurement files hold `[[point]]`: a pattern, its settings and a measured `radius_m`
//! and/or `yaw_rate_rad_s`.

use std::path::Path;

use serde::Deserialize;

use tursiops::Error;

/// The paper's reported results, compiled in (a copy of `shared/reference/paper-turning.toml`).
pub const PAPER_REFERENCE: &str = include_str!("../../../reference/paper-turning.toml");

/// A reported `{min, max}` over a series.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Smallest reported value.
    pub min: f64,
    /// Largest reported value.
    pub max: f64,
}

/// One reported series.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Series {
    /// Name ("I", "II", ...).
    pub name: String,
    /// Pattern label.
    pub pattern: String,
    /// What the series is.
    #[serde(default)]
    pub description: String,
    /// Fixed pectoral frequency, Hz, when not swept.
    pub pectoral_frequency_hz: Option<f64>,
    /// Fixed head offset, deg, when not swept.
    pub head_offset_deg: Option<f64>,
    /// The swept setting: `pectoral_frequency_hz` or `head_offset_deg`.
    pub sweep: String,
    /// Its values.
    pub values: Vec<f64>,
    /// Reported yaw rate range, rad/s.
    pub yaw_rate_rad_s: Range,
    /// Reported radius range, m.
    pub radius_m: Range,
}

/// A measured point.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Point {
    /// Pattern label.
    pub pattern: String,
    /// Pectoral frequency, Hz.
    #[serde(default = "one")]
    pub pectoral_frequency_hz: f64,
    /// Head offset, deg.
    #[serde(default)]
    pub head_offset_deg: f64,
    /// Measured radius, m.
    pub radius_m: Option<f64>,
    /// Measured yaw rate, rad/s.
    pub yaw_rate_rad_s: Option<f64>,
}

fn one() -> f64 {
    1.0
}

/// A reference or measurement file.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// Robot facts (informational).
    #[serde(default)]
    pub robot: Option<toml::Table>,
    /// Reported series.
    #[serde(default)]
    pub series: Vec<Series>,
    /// Measured points.
    #[serde(default)]
    pub point: Vec<Point>,
    /// Other robots' results (informational).
    #[serde(default)]
    pub peers: Vec<toml::Table>,
}

impl Reference {
    /// Parses a reference or measurement file's text; `path` labels errors. A file with
    /// neither series nor points, or a series with no values, is an error.
    pub fn from_toml(text: &str, path: &Path) -> Result<Reference, Error> {
        let bad = |key: String, value: String, reason: &str| Error::InvalidValue {
            key: format!("{}: {key}", path.display()),
            value,
            reason: reason.into(),
        };
        let r: Reference = toml::from_str(text).map_err(|e| Error::InvalidValue {
            key: path.display().to_string(),
            value: "(file)".into(),
            reason: e.to_string().replace('\n', " ").trim().to_string(),
        })?;
        if r.series.is_empty() && r.point.is_empty() {
            return Err(bad(
                "series/point".into(),
                "none".into(),
                "the file holds no [[series]] and no [[point]]",
            ));
        }
        for (i, s) in r.series.iter().enumerate() {
            if s.values.is_empty() {
                return Err(bad(
                    format!("series[{i}].values"),
                    "[]".into(),
                    "a series needs at least one value",
                ));
            }
            if s.sweep != "pectoral_frequency_hz" && s.sweep != "head_offset_deg" {
                return Err(bad(
                    format!("series[{i}].sweep"),
                    s.sweep.clone(),
                    "must be pectoral_frequency_hz or head_offset_deg",
                ));
            }
            for (k, v) in [
                ("yaw_rate_rad_s.min", s.yaw_rate_rad_s.min),
                ("yaw_rate_rad_s.max", s.yaw_rate_rad_s.max),
                ("radius_m.min", s.radius_m.min),
                ("radius_m.max", s.radius_m.max),
            ] {
                if !v.is_finite() {
                    return Err(bad(
                        format!("series[{i}].{k}"),
                        format!("{v}"),
                        "must be finite",
                    ));
                }
            }
            if s.values.iter().any(|v| !v.is_finite()) {
                return Err(bad(
                    format!("series[{i}].values"),
                    format!("{:?}", s.values),
                    "must be finite",
                ));
            }
        }
        for (i, p) in r.point.iter().enumerate() {
            if p.radius_m.is_none() && p.yaw_rate_rad_s.is_none() {
                return Err(bad(
                    format!("point[{i}]"),
                    "-".into(),
                    "a point needs radius_m or yaw_rate_rad_s",
                ));
            }
        }
        Ok(r)
    }

    /// Reads and parses a file.
    pub fn load(path: impl AsRef<Path>) -> Result<Reference, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::InvalidValue {
            key: path.display().to_string(),
            value: "(file)".into(),
            reason: format!("cannot read: {e}"),
        })?;
        Reference::from_toml(&text, path)
    }

    /// The paper's reported results.
    pub fn paper() -> Result<Reference, Error> {
        Reference::from_toml(PAPER_REFERENCE, Path::new("reference/paper-turning.toml"))
    }
}

impl Series {
    /// The (pectoral frequency Hz, head offset deg) of each case of the series.
    #[must_use]
    pub fn cases(&self) -> Vec<(f64, f64)> {
        self.values
            .iter()
            .map(|&v| {
                if self.sweep == "head_offset_deg" {
                    (self.pectoral_frequency_hz.unwrap_or(1.0), v)
                } else {
                    (v, self.head_offset_deg.unwrap_or(0.0))
                }
            })
            .collect()
    }
}
