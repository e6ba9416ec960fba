//! `tursiops analyze`: the turning metrics of a recorded trajectory.
//!
//! The CSV format: optional `# key=value` comment lines (`period_s`, `body_length_m`),
//! then a header naming each column with its unit, then one row per sample. Columns
//! recognised: time `t_s` / `t_ms` (or `t`, seconds), positions `x_m` / `x_mm` / `x_cm`
//! and the same for `y` (or `x`, `y`, metres), and optionally the heading `yaw_rad` /
//! `yaw_deg` (or `yaw`, radians). Other columns are ignored.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use serde::Serialize;
use tursiops::metrics::{MetricsOptions, Path2, TurningMetrics, turning_metrics};

use crate::args::AnalyzeArgs;
use crate::output::{finite, num};

/// A trajectory read from CSV, in SI units.
pub struct Recorded {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub yaw: Option<Vec<f64>>,
    pub meta: HashMap<String, String>,
}

fn column(header: &[String], names: &[(&str, f64)]) -> Option<(usize, f64)> {
    for (name, scale) in names {
        if let Some(i) = header.iter().position(|h| h == name) {
            return Some((i, *scale));
        }
    }
    None
}

pub fn read_csv(path: &Path) -> anyhow::Result<Recorded> {
    use std::io::BufRead;
    let file =
        std::fs::File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let lines = std::io::BufReader::with_capacity(1 << 16, file)
        .lines()
        .map(|l| l.with_context(|| format!("{}: cannot read", path.display())));
    parse_lines(lines, path)
}

/// Parses trajectory CSV text as [`read_csv`] reads a file; `path` labels errors.
#[cfg(test)]
pub fn parse_csv(text: &str, path: &Path) -> anyhow::Result<Recorded> {
    parse_lines(text.lines().map(|l| Ok(l.to_string())), path)
}

/// The columns of a trajectory CSV: time, x, y (each with its unit's scale) and yaw if
/// the header names one.
struct Columns {
    t: (usize, f64),
    x: (usize, f64),
    y: (usize, f64),
    yaw: Option<(usize, f64)>,
}

/// Parses a trajectory CSV line by line, each row into the columns as it comes (nothing
/// but the columns is kept, and at most [`tursiops::MAX_RECORDED_ROWS`] rows); a UTF-8
/// byte-order mark, as spreadsheet programs write, is skipped, and `path` labels errors.
fn parse_lines(
    lines: impl Iterator<Item = anyhow::Result<String>>,
    path: &Path,
) -> anyhow::Result<Recorded> {
    let mut meta = HashMap::new();
    let mut header: Option<(Vec<String>, Columns)> = None;
    let mut out = Recorded {
        t: Vec::new(),
        x: Vec::new(),
        y: Vec::new(),
        yaw: None,
        meta: HashMap::new(),
    };
    for (n, line) in lines.enumerate() {
        let line = line?;
        let line = if n == 0 {
            line.strip_prefix('\u{feff}').unwrap_or(&line)
        } else {
            &line
        };
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            for kv in c.split_whitespace() {
                if let Some((k, v)) = kv.split_once('=') {
                    meta.insert(k.to_string(), v.to_string());
                }
            }
            continue;
        }
        let Some((names, columns)) = &header else {
            let names: Vec<String> = line
                .split(',')
                .map(|h| h.trim().to_ascii_lowercase())
                .collect();
            let columns = columns_of(&names, path)?;
            out.yaw = columns.yaw.map(|_| Vec::new());
            header = Some((names, columns));
            continue;
        };
        if out.t.len() >= tursiops::MAX_RECORDED_ROWS as usize {
            bail!(
                "{}: more than {} rows (tursiops::MAX_RECORDED_ROWS)",
                path.display(),
                tursiops::MAX_RECORDED_ROWS
            );
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let row = n + 1;
        let get = |(i, scale): (usize, f64)| -> anyhow::Result<f64> {
            let name = &names[i];
            let s = fields.get(i).with_context(|| {
                format!("{}: line {row}: missing column {name}", path.display())
            })?;
            let v: f64 = s
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .with_context(|| {
                    format!(
                        "{}: line {row}: {name} = `{s}` is not a finite number",
                        path.display()
                    )
                })?;
            Ok(v * scale)
        };
        out.t.push(get(columns.t)?);
        out.x.push(get(columns.x)?);
        out.y.push(get(columns.y)?);
        if let (Some(c), Some(col)) = (columns.yaw, out.yaw.as_mut()) {
            col.push(get(c)?);
        }
    }
    if header.is_none() {
        bail!("{}: empty file (no header line)", path.display())
    }
    if out.t.is_empty() {
        bail!("{}: no data rows after the header", path.display());
    }
    out.meta = meta;
    Ok(out)
}

/// The time, x, y and yaw columns a header names, with their units.
fn columns_of(header: &[String], path: &Path) -> anyhow::Result<Columns> {
    let need = |what: &str, names: &[(&str, f64)]| {
        column(header, names).with_context(|| {
            format!("{}: no {what} column; the header names the columns with units, e.g. t_s,x_m,y_m[,yaw_rad]", path.display())
        })
    };
    Ok(Columns {
        t: need(
            "time",
            &[("t_s", 1.0), ("t", 1.0), ("time_s", 1.0), ("t_ms", 1e-3)],
        )?,
        x: need(
            "x",
            &[("x_m", 1.0), ("x", 1.0), ("x_mm", 1e-3), ("x_cm", 1e-2)],
        )?,
        y: need(
            "y",
            &[("y_m", 1.0), ("y", 1.0), ("y_mm", 1e-3), ("y_cm", 1e-2)],
        )?,
        yaw: column(
            header,
            &[
                ("yaw_rad", 1.0),
                ("yaw", 1.0),
                ("yaw_deg", std::f64::consts::PI / 180.0),
            ],
        ),
    })
}

#[derive(Serialize)]
struct AnalyzeRecord {
    trajectory: PathBuf,
    samples: usize,
    period_s: f64,
    body_length_m: f64,
    yaw_rate_rad_s: f64,
    radius_m: Option<f64>,
    radius_bl: Option<f64>,
    speed_m_s: f64,
    surge_m_s: f64,
    settled: bool,
    transient_s: f64,
    cycles: usize,
    fit_rms_m: f64,
}

pub fn metrics_of(
    rec: &Recorded,
    path: &Path,
    period: Option<f64>,
    body_length: Option<f64>,
) -> anyhow::Result<(TurningMetrics, f64, f64)> {
    let meta = |k: &str| rec.meta.get(k).and_then(|v| v.parse::<f64>().ok());
    let period_s = period.or_else(|| meta("period_s")).with_context(|| {
        format!(
            "{}: no averaging period: give --period S (one gait cycle) or a `# period_s=` comment",
            path.display()
        )
    })?;
    let body_length_m = body_length
        .or_else(|| meta("body_length_m"))
        .unwrap_or(1.011);
    for (flag, v) in [("--period", period_s), ("--body-length", body_length_m)] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{flag} {}: must be a finite positive number", num(v));
        }
    }
    let m = turning_metrics(
        &Path2 {
            t: &rec.t,
            x: &rec.x,
            y: &rec.y,
            yaw: rec.yaw.as_deref(),
        },
        &MetricsOptions::new(period_s, body_length_m),
    )
    .with_context(|| format!("{}", path.display()))?;
    Ok((m, period_s, body_length_m))
}

pub fn analyze(a: AnalyzeArgs) -> anyhow::Result<ExitCode> {
    let rec = read_csv(&a.trajectory)?;
    let (m, period_s, body_length_m) =
        metrics_of(&rec, &a.trajectory, a.period_s, a.body_length_m)?;
    let out = AnalyzeRecord {
        trajectory: a.trajectory.clone(),
        samples: rec.t.len(),
        period_s,
        body_length_m,
        yaw_rate_rad_s: m.yaw_rate_rad_s,
        radius_m: finite(m.radius_m),
        radius_bl: finite(m.radius_bl),
        speed_m_s: m.speed_m_s,
        surge_m_s: m.surge_m_s,
        settled: m.settled,
        transient_s: m.transient_s,
        cycles: m.cycles,
        fit_rms_m: m.fit_rms_m,
    };
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        outln!(
            "trajectory {} ({} samples, cycle {:.3} s)",
            a.trajectory.display(),
            out.samples,
            period_s
        );
        outln!("  yaw rate        {:.4} rad/s", m.yaw_rate_rad_s);
        match out.radius_m {
            Some(r) => outln!(
                "  turning radius  {r:.4} m ({:.3} BL), fit RMS {:.2e} m",
                m.radius_bl,
                m.fit_rms_m
            ),
            None => outln!("  turning radius  inf (straight)"),
        }
        outln!("  speed           {:.4} m/s", m.speed_m_s);
        outln!("  surge           {:.4} m/s", m.surge_m_s);
        outln!(
            "  settled         {} (transient {:.1} s, {} cycles)",
            if m.settled { "yes" } else { "NO" },
            m.transient_s,
            m.cycles
        );
    }
    Ok(ExitCode::SUCCESS)
}
