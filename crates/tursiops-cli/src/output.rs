//! Output helpers: the JSON record of a run and atomic file writes.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, bail};
use serde::Serialize;

/// One simulated case, with the JSON keys of the CLI contract (DESIGN.md).
#[derive(Debug, Clone, Serialize)]
pub struct RunRecord {
    pub pattern: String,
    pub direction: String,
    pub model: String,
    pub integrator: String,
    pub pectoral_frequency_hz: f64,
    pub head_offset_deg: f64,
    pub yaw_rate_rad_s: f64,
    /// `null` for a straight path.
    pub radius_m: Option<f64>,
    pub radius_bl: Option<f64>,
    pub speed_m_s: f64,
    /// Signed mean surge: negative when the robot swims tail first.
    pub surge_m_s: f64,
    pub settled: bool,
    pub transient_s: f64,
    pub cycles: usize,
    pub period_s: f64,
    pub duration_s: f64,
    pub dt_s: f64,
    pub kinetic_energy_start_j: f64,
    pub kinetic_energy_end_j: f64,
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed,
/// then renamed over the target, so an interrupted run never leaves a truncated file.
/// Refuses to write over any of `inputs`.
pub fn write_atomic(path: &Path, bytes: &[u8], inputs: &[&Path]) -> anyhow::Result<()> {
    let canon = |p: &Path| std::fs::canonicalize(p).ok();
    if let Some(target) = canon(path) {
        for input in inputs {
            if canon(input).as_ref() == Some(&target) {
                bail!("{}: refusing to write over an input file", path.display());
            }
        }
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("{}: cannot write", path.display()))
}

/// A finite value or `None` (JSON null).
pub fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// An angle in degrees as the user wrote it: `rad` converted and rounded to 1e-9 deg, so
/// that `--head-deg 30` prints `30`, not the `29.999999999999996` of the round trip
/// through radians.
pub fn angle_deg(rad: f64) -> f64 {
    let deg = rad.to_degrees();
    let rounded = (deg * 1e9).round() / 1e9;
    if rounded.is_finite() { rounded } else { deg }
}
