//! `tursiops analyze`: the turning metrics of a recorded trajectory.
//!
//! The CSV format: optional `# key=value` comment lines (`period_s`, `body_length_m`),
//! then a header naming each column with its unit, then one row per sample. Columns
//! recognised: time `t_s` / `time_s` / `t_ms`, positions `x_m` / `x_mm` / `x_cm` and the
//! same for `y`, and optionally the heading `yaw_rad` / `yaw_deg`. Every one names its
//! unit (a bare `t`, `x`, `y` or `yaw` is refused rather than guessed) and appears once.
//! Other columns are ignored.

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

/// The one column of `header` among `names` (each with its unit's scale to SI), if any.
/// A quantity given twice, or a bare name without its unit, is refused.
fn column(
    header: &[String],
    (bare, what): (&str, &str),
    names: &[(&str, f64)],
    path: &Path,
) -> anyhow::Result<Option<(usize, f64)>> {
    let mut found: Option<(usize, f64)> = None;
    for (i, h) in header.iter().enumerate() {
        if h == bare {
            let units: Vec<&str> = names.iter().map(|(n, _)| *n).collect();
            bail!(
                "{}: column {} `{bare}` names no unit; call it {}",
                path.display(),
                i + 1,
                units.join(" or ")
            );
        }
        let Some((_, scale)) = names.iter().find(|(n, _)| n == h) else {
            continue;
        };
        if let Some((j, _)) = found {
            bail!(
                "{}: columns {} `{}` and {} `{h}` both give {what}; keep one",
                path.display(),
                j + 1,
                header[j],
                i + 1
            );
        }
        found = Some((i, *scale));
    }
    Ok(found)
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
    let need = |(bare, what): (&str, &str), names: &[(&str, f64)]| {
        column(header, (bare, what), names, path)?.with_context(|| {
            format!(
                "{}: no {what} column; the header names the columns with units, e.g. t_s,x_m,y_m[,yaw_rad]",
                path.display()
            )
        })
    };
    Ok(Columns {
        t: need(
            ("t", "time"),
            &[("t_s", 1.0), ("time_s", 1.0), ("t_ms", 1e-3)],
        )?,
        x: need(("x", "x"), &[("x_m", 1.0), ("x_mm", 1e-3), ("x_cm", 1e-2)])?,
        y: need(("y", "y"), &[("y_m", 1.0), ("y_mm", 1e-3), ("y_cm", 1e-2)])?,
        yaw: column(
            header,
            ("yaw", "yaw"),
            &[("yaw_rad", 1.0), ("yaw_deg", std::f64::consts::PI / 180.0)],
            path,
        )?,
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
    // Each value from its flag or else from the file's comment, refused in the words of
    // where it came from (the comment's text as written).
    let value = |flag: &str, given: Option<f64>, key: &str| -> anyhow::Result<Option<f64>> {
        let (v, source) = match (given, rec.meta.get(key)) {
            (Some(v), _) => (v, format!("{flag} {}", num(v))),
            (None, Some(text)) => {
                let source = format!(
                    "{}: `# {key}={}`",
                    path.display(),
                    tursiops::robot::shown_text(text)
                );
                match text.trim().parse::<f64>() {
                    Ok(v) => (v, source),
                    Err(_) => bail!("{source}: not a number"),
                }
            }
            (None, None) => return Ok(None),
        };
        if !(v.is_finite() && v > 0.0) {
            bail!("{source}: must be a finite positive number");
        }
        Ok(Some(v))
    };
    let period_s = value("--period", period, "period_s")?.with_context(|| {
        format!(
            "{}: no averaging period: give --period S (one gait cycle) or a `# period_s=` comment",
            path.display()
        )
    })?;
    let body_length_m = value("--body-length", body_length, "body_length_m")?.unwrap_or(1.011);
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
