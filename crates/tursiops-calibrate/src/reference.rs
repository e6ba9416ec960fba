//! Reported turning results (`reference/paper-turning.toml`) and measurement files, and
//! the comparison of a model against them.
//!
//! Reference files hold `[[series]]`: a pattern, fixed settings, the swept setting and its
//! values, and the reported `{min, max}` of the yaw rate and the radius over the series.
//! Measurement files hold `[[point]]`: a pattern, its settings and a measured `radius_m`
//! and/or `yaw_rate_rad_s`; the same points may come as CSV, one per row.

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

/// A pattern label a point or series may carry: `I`, `II`, `III` or `IV` (as the CLI's
/// `--pattern` spells them).
fn check_pattern(label: &str) -> Result<(), &'static str> {
    match label {
        "I" | "II" | "III" | "IV" => Ok(()),
        _ => Err("must be I, II, III or IV"),
    }
}

/// A measured or reported value: finite and, because a relative error divides by it, not
/// zero; a radius positive.
fn check_measured(key: &str, v: f64) -> Result<(), &'static str> {
    if !v.is_finite() {
        Err("must be finite")
    } else if key == "radius_m" && v <= 0.0 {
        Err("a radius must be positive")
    } else if v == 0.0 {
        Err("must not be zero: the relative error divides by it")
    } else {
        Ok(())
    }
}

/// A gait setting of a point or series: a frequency positive, a head offset within
/// +-90 deg, both finite.
fn check_setting(key: &str, v: f64) -> Result<(), &'static str> {
    if !v.is_finite() {
        Err("must be finite")
    } else if key == "pectoral_frequency_hz" && v <= 0.0 {
        Err("a frequency must be positive")
    } else if key == "head_offset_deg" && v.abs() > 90.0 {
        Err("a head offset must be within -90..90 deg")
    } else {
        Ok(())
    }
}

/// A point's checks; on failure the key (`.name`, empty for the point as a whole), the
/// value and the reason.
fn check_point(p: &Point) -> Result<(), (String, String, &'static str)> {
    check_pattern(&p.pattern).map_err(|r| (".pattern".to_string(), p.pattern.clone(), r))?;
    for (k, v) in [
        ("pectoral_frequency_hz", p.pectoral_frequency_hz),
        ("head_offset_deg", p.head_offset_deg),
    ] {
        check_setting(k, v).map_err(|r| (format!(".{k}"), format!("{v}"), r))?;
    }
    if p.radius_m.is_none() && p.yaw_rate_rad_s.is_none() {
        return Err((
            String::new(),
            "-".into(),
            "a point needs radius_m or yaw_rate_rad_s",
        ));
    }
    for (k, v) in [
        ("radius_m", p.radius_m),
        ("yaw_rate_rad_s", p.yaw_rate_rad_s),
    ] {
        if let Some(v) = v {
            check_measured(k, v).map_err(|r| (format!(".{k}"), format!("{v}"), r))?;
        }
    }
    Ok(())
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
            reason: tursiops::robot::toml_message(Some(text), &e),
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
            check_pattern(&s.pattern)
                .map_err(|reason| bad(format!("series[{i}].pattern"), s.pattern.clone(), reason))?;
            for (k, range) in [
                ("yaw_rate_rad_s", s.yaw_rate_rad_s),
                ("radius_m", s.radius_m),
            ] {
                if range.min > range.max {
                    return Err(bad(
                        format!("series[{i}].{k}"),
                        format!("min {} > max {}", range.min, range.max),
                        "min must not exceed max",
                    ));
                }
                for (end, v) in [("min", range.min), ("max", range.max)] {
                    check_measured(k, v).map_err(|reason| {
                        bad(format!("series[{i}].{k}.{end}"), format!("{v}"), reason)
                    })?;
                }
            }
            let setting = if s.sweep == "head_offset_deg" {
                "head_offset_deg"
            } else {
                "pectoral_frequency_hz"
            };
            for &v in &s.values {
                check_setting(setting, v)
                    .map_err(|reason| bad(format!("series[{i}].values"), format!("{v}"), reason))?;
            }
            for (k, v) in [
                ("pectoral_frequency_hz", s.pectoral_frequency_hz),
                ("head_offset_deg", s.head_offset_deg),
            ] {
                if let Some(v) = v {
                    check_setting(k, v).map_err(|reason| {
                        bad(format!("series[{i}].{k}"), format!("{v}"), reason)
                    })?;
                }
            }
        }
        for (i, p) in r.point.iter().enumerate() {
            check_point(p).map_err(|(k, v, reason)| bad(format!("point[{i}]{k}"), v, reason))?;
        }
        Ok(r)
    }

    /// Parses measured points from CSV: a header naming the columns (`pattern`, and any of
    /// `pectoral_frequency_hz`, `head_offset_deg`, `radius_m`, `yaw_rate_rad_s`), then one
    /// point per row; an empty cell is a value not measured (or the setting's default).
    /// `#` lines are comments; no quoting. `path` labels errors.
    ///
    /// ```
    /// use std::path::Path;
    /// use tursiops_calibrate::Reference;
    /// let csv = "pattern,head_offset_deg,radius_m,yaw_rate_rad_s\nIII,20,1.6,\nIII,30,,0.2\n";
    /// let r = Reference::from_csv(csv, Path::new("points.csv"))?;
    /// assert_eq!(r.point.len(), 2);
    /// assert_eq!(r.point[1].radius_m, None);
    /// # Ok::<(), tursiops::Error>(())
    /// ```
    pub fn from_csv(text: &str, path: &Path) -> Result<Reference, Error> {
        let bad = |line: usize, key: &str, value: &str, reason: &str| Error::InvalidValue {
            key: format!("{}: line {line}: {key}", path.display()),
            value: value.to_string(),
            reason: reason.into(),
        };
        const COLUMNS: [&str; 5] = [
            "pattern",
            "pectoral_frequency_hz",
            "head_offset_deg",
            "radius_m",
            "yaw_rate_rad_s",
        ];
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut header: Option<Vec<&str>> = None;
        let mut point = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let Some(keys) = &header else {
                if let Some(k) = cells.iter().find(|k| !COLUMNS.contains(k)) {
                    return Err(bad(
                        n + 1,
                        "header",
                        k,
                        "unknown column; expected pattern, pectoral_frequency_hz, head_offset_deg, radius_m, yaw_rate_rad_s",
                    ));
                }
                if !cells.contains(&"pattern") {
                    return Err(bad(n + 1, "header", line, "needs a `pattern` column"));
                }
                header = Some(cells);
                continue;
            };
            if cells.len() != keys.len() {
                return Err(bad(
                    n + 1,
                    "row",
                    line,
                    &format!("{} values for {} columns", cells.len(), keys.len()),
                ));
            }
            let mut p = Point {
                pattern: String::new(),
                pectoral_frequency_hz: 1.0,
                head_offset_deg: 0.0,
                radius_m: None,
                yaw_rate_rad_s: None,
            };
            for (key, cell) in keys.iter().zip(&cells) {
                if *key == "pattern" {
                    p.pattern = (*cell).to_string();
                    continue;
                }
                if cell.is_empty() {
                    continue;
                }
                let v = cell
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| bad(n + 1, key, cell, "not a finite number"))?;
                match *key {
                    "pectoral_frequency_hz" => p.pectoral_frequency_hz = v,
                    "head_offset_deg" => p.head_offset_deg = v,
                    "radius_m" => p.radius_m = Some(v),
                    _ => p.yaw_rate_rad_s = Some(v),
                }
            }
            check_point(&p).map_err(|(k, v, reason)| {
                let key = k.trim_start_matches('.');
                if key.is_empty() {
                    bad(n + 1, "row", line, reason)
                } else {
                    bad(n + 1, key, &v, reason)
                }
            })?;
            point.push(p);
        }
        if point.is_empty() {
            return Err(bad(0, "point", "none", "the file holds no points"));
        }
        Ok(Reference {
            point,
            ..Reference::default()
        })
    }

    /// Reads and parses a file: CSV points ([`Reference::from_csv`]) for a `.csv` path,
    /// TOML ([`Reference::from_toml`]) otherwise.
    pub fn load(path: impl AsRef<Path>) -> Result<Reference, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::InvalidValue {
            key: path.display().to_string(),
            value: "(file)".into(),
            reason: format!("cannot read: {e}"),
        })?;
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
        {
            Reference::from_csv(&text, path)
        } else {
            Reference::from_toml(&text, path)
        }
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
