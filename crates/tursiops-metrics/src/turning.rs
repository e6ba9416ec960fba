//! Steady-state detection and turning metrics.

use crate::circle::fit_circle;

/// A planar path sampled in time: world-frame centre-of-mass position and, optionally,
/// the heading.
#[derive(Clone, Copy, Debug)]
pub struct Path2<'a> {
    /// Time, s, strictly increasing.
    pub t: &'a [f64],
    /// x, m.
    pub x: &'a [f64],
    /// y, m.
    pub y: &'a [f64],
    /// Heading (yaw), rad; wrapped or unwrapped. Without it the heading of the path's
    /// velocity is used.
    pub yaw: Option<&'a [f64]>,
}

/// Options of [`turning_metrics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricsOptions {
    /// Averaging window: one gait cycle, s.
    pub period_s: f64,
    /// Body length for radii in BL, m.
    pub body_length_m: f64,
    /// Absolute tolerance of the cycle-mean yaw rate around its final value, rad/s.
    /// Default 1e-3.
    pub tolerance_rad_s: f64,
    /// Absolute tolerance of the cycle-mean speed around its final value, m/s. Default 1e-3.
    pub speed_tolerance_m_s: f64,
    /// Relative tolerance on both, as a fraction of the final value. Default 0.01.
    pub relative_tolerance: f64,
    /// When set, average over the last whole cycles spanning at least this time, s,
    /// whatever the steady-state detection says (a fixed window makes the metrics smooth
    /// functions of the parameters, as calibration needs). `settled` is still reported.
    pub window_s: Option<f64>,
    /// Cycles that define the final state; at least twice as many must lie within the
    /// tolerance band of it for the run to count as settled. Default 3.
    pub stable_cycles: usize,
}

impl MetricsOptions {
    /// Defaults for a gait of period `period_s` and a robot of length `body_length_m`.
    #[must_use]
    pub fn new(period_s: f64, body_length_m: f64) -> MetricsOptions {
        MetricsOptions {
            period_s,
            body_length_m,
            tolerance_rad_s: 1e-3,
            speed_tolerance_m_s: 1e-3,
            relative_tolerance: 0.01,
            stable_cycles: 3,
            window_s: None,
        }
    }
}

/// Turning metrics of a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurningMetrics {
    /// Mean yaw rate over the steady cycles, rad/s (positive: left turn).
    pub yaw_rate_rad_s: f64,
    /// Turning radius of the fitted circle, m (infinite for a straight path, and for a
    /// robot slower than [`MIN_SWIMMING_SPEED_M_S`]).
    pub radius_m: f64,
    /// Radius in body lengths.
    pub radius_bl: f64,
    /// Mean speed of the centre of mass over the steady cycles, m/s (path length over
    /// time: never negative).
    pub speed_m_s: f64,
    /// Mean surge over the steady cycles, m/s: the path's displacement along the heading
    /// over time, negative when the robot swims tail first. Without a heading column the
    /// path's own direction is the heading, and it equals the speed.
    pub surge_m_s: f64,
    /// Whether the cycle-mean yaw rate settled; when not, the metrics are of the last
    /// half of the run and should not be trusted.
    pub settled: bool,
    /// When the transient ended (start of the first steady cycle), s.
    pub transient_s: f64,
    /// Number of whole cycles averaged.
    pub cycles: usize,
    /// RMS distance of the path from the fitted circle, m.
    pub fit_rms_m: f64,
    /// Centre of the fitted circle, m.
    pub centre_m: [f64; 2],
    /// The first time the heading has changed by 90 deg from the start, s (interpolated
    /// between samples), as manoeuvring practice reports a turning circle (ITTC,
    /// *Recommended Procedures 7.5-04-02-01*, 2017); `None` if it never does.
    pub time_to_90_deg_s: Option<f64>,
    /// The tactical diameter: the path's distance across the start heading at the first
    /// time the heading has changed by 180 deg, m (interpolated; ITTC 7.5-04-02-01);
    /// `None` if it never turns that far.
    pub tactical_diameter_m: Option<f64>,
}

/// When the unwrapped heading `psi` first departs from `psi[0]` by `angle`, as a
/// fractional sample index `(i - 1) + f`.
fn first_turn(psi: &[f64], angle: f64) -> Option<(usize, f64)> {
    let turned = |i: usize| (psi[i] - psi[0]).abs();
    let i = (1..psi.len()).find(|&i| turned(i) >= angle)?;
    let (a, b) = (turned(i - 1), turned(i));
    let f = if b > a { (angle - a) / (b - a) } else { 1.0 };
    Some((i, f.clamp(0.0, 1.0)))
}

/// The slowest mean speed at which a path counts as swimming, m/s: below it the path
/// has no turning radius (it is infinite), since a circle fitted to a drift of a
/// millimetre a second is not a turn.
pub const MIN_SWIMMING_SPEED_M_S: f64 = 1e-3;

/// Errors of [`turning_metrics`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MetricsError {
    /// Too short or malformed input.
    #[error("trajectory: {0}")]
    Input(String),
}

fn unwrap_angles(a: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(a.len());
    let mut offset: f64 = 0.0;
    let tau: f64 = std::f64::consts::TAU;
    for (i, &v) in a.iter().enumerate() {
        if i > 0 {
            let d = v + offset - out[i - 1];
            if d > std::f64::consts::PI {
                offset -= tau * ((d + std::f64::consts::PI) / tau).floor();
            } else if d < -std::f64::consts::PI {
                offset += tau * ((-d + std::f64::consts::PI) / tau).floor();
            }
        }
        out.push(v + offset);
    }
    out
}

/// Linear interpolation of `v` at time `t`.
fn interp(t: &[f64], v: &[f64], at: f64) -> f64 {
    let k = t.partition_point(|&s| s <= at);
    if k == 0 {
        return v[0];
    }
    if k >= t.len() {
        return v[t.len() - 1];
    }
    let (t0, t1) = (t[k - 1], t[k]);
    let w = if t1 > t0 { (at - t0) / (t1 - t0) } else { 0.0 };
    v[k - 1] + w * (v[k] - v[k - 1])
}

/// Computes the turning metrics of `path` (see the crate documentation).
///
/// ```
/// use tursiops_metrics::{MetricsOptions, Path2, turning_metrics};
/// // A circle of radius 0.8 m at 0.25 rad/s, sampled at 10 Hz for 120 s.
/// let t: Vec<f64> = (0..1200).map(|i| i as f64 * 0.1).collect();
/// let x: Vec<f64> = t.iter().map(|t| 0.8 * (0.25 * t).sin()).collect();
/// let y: Vec<f64> = t.iter().map(|t| 0.8 * (1.0 - (0.25 * t).cos())).collect();
/// let path = Path2 { t: &t, x: &x, y: &y, yaw: None };
/// let m = turning_metrics(&path, &MetricsOptions::new(1.0, 1.011))?;
/// assert!((m.radius_m - 0.8).abs() < 1e-3 && (m.yaw_rate_rad_s - 0.25).abs() < 1e-3);
/// # Ok::<(), tursiops_metrics::MetricsError>(())
/// ```
pub fn turning_metrics(
    path: &Path2<'_>,
    opts: &MetricsOptions,
) -> Result<TurningMetrics, MetricsError> {
    let n = path.t.len();
    if path.x.len() != n || path.y.len() != n || path.yaw.is_some_and(|y| y.len() != n) {
        return Err(MetricsError::Input("columns have different lengths".into()));
    }
    if n < 3 {
        return Err(MetricsError::Input(format!(
            "{n} samples; at least 3 are needed"
        )));
    }
    if !(opts.period_s.is_finite() && opts.period_s > 0.0) {
        return Err(MetricsError::Input(format!(
            "period {} s must be positive",
            opts.period_s
        )));
    }
    for (name, col) in [("t", path.t), ("x", path.x), ("y", path.y)] {
        if let Some(i) = col.iter().position(|v| !v.is_finite()) {
            return Err(MetricsError::Input(format!(
                "column {name}, row {i}: not a finite number"
            )));
        }
    }
    if let Some(i) = path.t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(MetricsError::Input(format!(
            "time is not strictly increasing at row {}",
            i + 1
        )));
    }
    let heading: Vec<f64> = match path.yaw {
        Some(yaw) => {
            if let Some(i) = yaw.iter().position(|v| !v.is_finite()) {
                return Err(MetricsError::Input(format!(
                    "column yaw, row {i}: not a finite number"
                )));
            }
            unwrap_angles(yaw)
        }
        None => {
            let mut h: Vec<f64> = (0..n)
                .map(|i| {
                    let (a, b) = if i + 1 < n { (i, i + 1) } else { (i - 1, i) };
                    (path.y[b] - path.y[a]).atan2(path.x[b] - path.x[a])
                })
                .collect();
            h = unwrap_angles(&h);
            h
        }
    };
    let t0 = path.t[0];
    let span = path.t[n - 1] - t0;
    // A cycle must span at least one sampling interval: more cycles than samples carry no
    // information, and the count bounds the work and memory below.
    let cycles_f = (span / opts.period_s + 1e-9).floor();
    if cycles_f > n as f64 {
        return Err(MetricsError::Input(format!(
            "period {:e} s is shorter than the mean sampling interval ({:.3e} s): fewer than one sample per cycle",
            opts.period_s,
            span / (n - 1) as f64
        )));
    }
    let cycles = cycles_f as usize;
    if cycles < 2 {
        return Err(MetricsError::Input(format!(
            "{span:.3} s of data hold fewer than two {:.3} s cycles; the shortest that works is {:.3} s",
            opts.period_s,
            2.0 * opts.period_s
        )));
    }
    let bounds: Vec<f64> = (0..=cycles)
        .map(|k| t0 + k as f64 * opts.period_s)
        .collect();
    let psi: Vec<f64> = bounds
        .iter()
        .map(|&b| interp(path.t, &heading, b))
        .collect();
    let means: Vec<f64> = psi
        .windows(2)
        .map(|w| (w[1] - w[0]) / opts.period_s)
        .collect();
    // Cycle-mean speeds: path length within each cycle over the period.
    let speeds: Vec<f64> = bounds
        .windows(2)
        .map(|b| {
            let lo = path.t.partition_point(|&s| s < b[0]);
            let hi = path.t.partition_point(|&s| s <= b[1]);
            let mut len = 0.0;
            for i in lo + 1..hi {
                len += (path.x[i] - path.x[i - 1]).hypot(path.y[i] - path.y[i - 1]);
            }
            len / opts.period_s
        })
        .collect();
    // The steady state is the mean of the last `stable_cycles` cycles. The transient ends
    // at the first cycle from which every later cycle-mean yaw rate and speed stays within
    // a band of it (max(absolute, relative x final)). The run is settled when at least
    // 2 x stable_cycles cycles lie in that band and the first and second halves of them
    // agree within half the band (no slow drift left).
    let need = opts.stable_cycles.max(1);
    let last = &means[means.len().saturating_sub(need)..];
    let last_s = &speeds[speeds.len().saturating_sub(need)..];
    let final_yaw = last.iter().sum::<f64>() / last.len() as f64;
    let final_speed = last_s.iter().sum::<f64>() / last_s.len() as f64;
    let band = opts
        .tolerance_rad_s
        .max(opts.relative_tolerance * final_yaw.abs());
    let band_s = opts
        .speed_tolerance_m_s
        .max(opts.relative_tolerance * final_speed.abs());
    let inside = |k: usize| {
        (means[k] - final_yaw).abs() <= band && (speeds[k] - final_speed).abs() <= band_s
    };
    let mut k_start = means.len();
    while k_start > 0 && inside(k_start - 1) {
        k_start -= 1;
    }
    let steady = means.len() - k_start;
    let drift_ok = steady >= 2 && {
        let h = k_start + steady / 2;
        let m1 = means[k_start..h].iter().sum::<f64>() / (h - k_start) as f64;
        let m2 = means[h..].iter().sum::<f64>() / (means.len() - h) as f64;
        (m1 - m2).abs() <= band / 2.0
    };
    let start = (steady >= 2 * need && drift_ok).then_some(k_start);
    let settled = start.is_some();
    let first = match opts.window_s {
        Some(w) if w.is_finite() && w > 0.0 => {
            cycles.saturating_sub(((w / opts.period_s).ceil() as usize).max(1))
        }
        _ => start.unwrap_or(cycles / 2),
    }
    .min(cycles - 1);
    let used = cycles - first;
    let (ta, tb) = (bounds[first], bounds[cycles]);
    let yaw_rate = (psi[cycles] - psi[first]) / (tb - ta);
    let lo = path.t.partition_point(|&s| s < ta);
    let hi = path.t.partition_point(|&s| s <= tb);
    if hi < lo + 2 {
        return Err(MetricsError::Input(format!(
            "fewer than two samples between {ta:.3} s and {tb:.3} s, the cycles averaged"
        )));
    }
    let xs = &path.x[lo..hi];
    let ys = &path.y[lo..hi];
    let length: f64 = xs
        .windows(2)
        .zip(ys.windows(2))
        .map(|(a, b)| (a[1] - a[0]).hypot(b[1] - b[0]))
        .sum();
    let dt = path.t[hi - 1] - path.t[lo];
    let speed = if dt > 0.0 { length / dt } else { 0.0 };
    // Displacement along the heading, each segment projected on its mean heading.
    let along: f64 = (lo + 1..hi)
        .map(|i| {
            let h = 0.5 * (heading[i - 1] + heading[i]);
            (path.x[i] - path.x[i - 1]) * h.cos() + (path.y[i] - path.y[i - 1]) * h.sin()
        })
        .sum();
    let surge = if dt > 0.0 { along / dt } else { 0.0 };
    // A path whose heading changes by less than 1e-6 rad over the window, or whose fitted
    // radius exceeds 1e4 times its own extent, is straight: the radius is infinite.
    let turned = (psi[cycles] - psi[first]).abs();
    let extent = (xs[xs.len() - 1] - xs[0])
        .hypot(ys[ys.len() - 1] - ys[0])
        .max(length / 2.0);
    // A robot slower than MIN_SWIMMING_SPEED_M_S does not swim: a circle fitted to its
    // drift is not a turn.
    let circle = if turned < 1e-6 || speed < MIN_SWIMMING_SPEED_M_S {
        None
    } else {
        fit_circle(xs, ys)
    };
    let (radius, fit_rms, centre) = match circle {
        Some(c) if c.radius.is_finite() && c.radius < 1e4 * extent.max(1e-9) => {
            (c.radius, c.rms_residual, [c.cx, c.cy])
        }
        _ => (f64::INFINITY, 0.0, [f64::NAN, f64::NAN]),
    };
    let lerp = |v: &[f64], (i, f): (usize, f64)| v[i - 1] + f * (v[i] - v[i - 1]);
    let time_to_90 = first_turn(&heading, std::f64::consts::FRAC_PI_2).map(|k| lerp(path.t, k));
    let tactical = first_turn(&heading, std::f64::consts::PI).map(|k| {
        let (dx, dy) = (lerp(path.x, k) - path.x[0], lerp(path.y, k) - path.y[0]);
        let (s0, c0) = heading[0].sin_cos();
        (dy * c0 - dx * s0).abs()
    });
    Ok(TurningMetrics {
        time_to_90_deg_s: time_to_90.map(|t| t - t0),
        tactical_diameter_m: tactical,
        yaw_rate_rad_s: yaw_rate,
        radius_m: radius,
        radius_bl: radius / opts.body_length_m,
        speed_m_s: speed,
        surge_m_s: surge,
        settled,
        transient_s: ta - t0,
        cycles: used,
        fit_rms_m: fit_rms,
        centre_m: centre,
    })
}
