//! When a run may stop: its cycle-mean yaw rate and speed no longer change.

use crate::turning::Path2;

/// The smallest yaw-rate scale of a relative comparison, as a fraction of the speed over
/// the body length: a circle of a hundred body lengths, below which a run counts as
/// straight (its yaw rate's relative error would divide by nearly zero).
pub const STRAIGHT_YAW_SCALE: f64 = 0.01;

/// The mean yaw rate (rad/s) and path speed (m/s) of `path` between `a` and `b` (s),
/// the heading unwrapped over the samples between them and interpolated at the ends.
fn window_means(path: &Path2<'_>, yaw: &[f64], a: f64, b: f64) -> (f64, f64) {
    let lo = path.t.partition_point(|&s| s < a).saturating_sub(1);
    let hi = path.t.partition_point(|&s| s <= b).min(path.t.len());
    let (mut turned, mut length) = (0.0, 0.0);
    let wrap = |d: f64| {
        (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    };
    for i in lo + 1..hi {
        // The part of the segment [t_{i-1}, t_i] inside [a, b].
        let (t0, t1) = (path.t[i - 1], path.t[i]);
        let (s0, s1) = (t0.max(a), t1.min(b));
        if s1 <= s0 || t1 <= t0 {
            continue;
        }
        let f = (s1 - s0) / (t1 - t0);
        turned += f * wrap(yaw[i] - yaw[i - 1]);
        length += f * (path.x[i] - path.x[i - 1]).hypot(path.y[i] - path.y[i - 1]);
    }
    let span = b - a;
    (turned / span, length / span)
}

/// The heading change of `path` (its heading required, wrapped or not) between `from_s`
/// and `to_s`, rad: each sample-to-sample change taken the short way, the segments at the
/// ends in proportion; 0 without a heading.
///
/// ```
/// use tursiops_metrics::{Path2, heading_change_rad};
/// let t = [0.0, 1.0, 2.0, 3.0];
/// let yaw = [3.0, -3.2, -3.0, -2.8]; // through +-pi: 0.083, 0.2, 0.2 rad
/// let z = [0.0; 4];
/// let path = Path2 { t: &t, x: &z, y: &z, yaw: Some(&yaw) };
/// let turned = heading_change_rad(&path, 0.0, 3.0);
/// assert!((turned - (0.4 + (std::f64::consts::TAU - 6.2))).abs() < 1e-12);
/// ```
#[must_use]
pub fn heading_change_rad(path: &Path2<'_>, from_s: f64, to_s: f64) -> f64 {
    match path.yaw {
        Some(yaw) if yaw.len() == path.t.len() && to_s > from_s => {
            window_means(path, yaw, from_s, to_s).0 * (to_s - from_s)
        }
        _ => 0.0,
    }
}

/// Whether the run recorded in `path` (its heading required) has settled to
/// `tolerance`, judged on its last three windows of `window_s` (whole cycles of
/// `period_s`), for the mean yaw rate and the mean speed alike (the yaw rate on a scale of
/// at least [`STRAIGHT_YAW_SCALE`] times the speed over the body length, so that a
/// straight run's near-zero rate is not divided by):
///
/// * every cycle of the last window lies within `tolerance` of the window's mean (a
///   steady turn's cycles repeat; a transient or an oscillation moves them apart);
/// * what is left of the transient, extrapolated from the three window means `m1, m2,
///   m3` as a geometric approach to the limit (Aitken's delta-squared: the changes
///   `d1 = m2 - m1`, `d2 = m3 - m2` shrink by `q = d2 / d1`, so `m3` is
///   `d2 q / (1 - q)` from the limit), is within `tolerance` too. A drift that does not
///   shrink window by window (a mode slower than the windows) never counts as settled.
///
/// ```
/// use tursiops_metrics::{Path2, settled_to};
/// // A steady circle at 0.25 rad/s, sampled at 10 Hz for 60 s.
/// let t: Vec<f64> = (0..600).map(|i| i as f64 * 0.1).collect();
/// let x: Vec<f64> = t.iter().map(|t| 0.8 * (0.25 * t).sin()).collect();
/// let y: Vec<f64> = t.iter().map(|t| 0.8 * (1.0 - (0.25 * t).cos())).collect();
/// let yaw: Vec<f64> = t.iter().map(|t| 0.25 * t).collect();
/// let path = Path2 { t: &t, x: &x, y: &y, yaw: Some(&yaw) };
/// assert!(settled_to(&path, 1.0, 19.0, 1e-4, 1.0));
/// # Ok::<(), tursiops_metrics::MetricsError>(())
/// ```
#[must_use]
pub fn settled_to(
    path: &Path2<'_>,
    period_s: f64,
    window_s: f64,
    tolerance: f64,
    body_length_m: f64,
) -> bool {
    let Some(yaw) = path.yaw else {
        return false;
    };
    let n = path.t.len();
    if n < 3 || yaw.len() != n || period_s.is_nan() || period_s <= 0.0 || window_s.is_nan() {
        return false;
    }
    let per_window = (window_s / period_s).round().max(1.0) as usize;
    let w = per_window as f64 * period_s;
    let end = path.t[n - 1];
    if end - 3.0 * w < path.t[0] {
        return false;
    }
    let [m1, m2, m3] =
        [3.0, 2.0, 1.0].map(|k| window_means(path, yaw, end - k * w, end - (k - 1.0) * w));
    let yaw_scale = m3.0.abs().max(STRAIGHT_YAW_SCALE * m3.1 / body_length_m);
    let speed_scale = m3.1.max(crate::MIN_SWIMMING_SPEED_M_S);
    let cycles_repeat = (0..per_window).all(|k| {
        let a = end - w + k as f64 * period_s;
        let (y, s) = window_means(path, yaw, a, a + period_s);
        (y - m3.0).abs() <= tolerance * yaw_scale && (s - m3.1).abs() <= tolerance * speed_scale
    });
    cycles_repeat
        && left_over(m1.0, m2.0, m3.0, tolerance * yaw_scale) <= tolerance * yaw_scale
        && left_over(m1.1, m2.1, m3.1, tolerance * speed_scale) <= tolerance * speed_scale
}

/// How far `m3` is from the limit of `m1, m2, m3` approaching it geometrically (Aitken):
/// `d2 q / (1 - q)` for changes shrinking by `q = d2 / d1` in `(0, 1)`; `|d2|` for an
/// approach that overshoots (`q < 0`) and for changes both below a hundredth of `band`
/// (rounding, not a transient); infinite for a change that does not shrink.
fn left_over(m1: f64, m2: f64, m3: f64, band: f64) -> f64 {
    let (d1, d2) = (m2 - m1, m3 - m2);
    if d1.abs().max(d2.abs()) <= 0.01 * band {
        return d2.abs();
    }
    let q = d2 / d1;
    if q.is_nan() || q.abs() >= 1.0 {
        return f64::INFINITY;
    }
    if q < 0.0 {
        d2.abs()
    } else {
        d2.abs() * q / (1.0 - q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(
        rate: impl Fn(f64) -> f64,
        seconds: usize,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let dt = 0.01;
        let (mut t, mut x, mut y, mut yaw) = (vec![0.0], vec![0.0], vec![0.0], vec![0.0]);
        for i in 1..=seconds * 100 {
            let s = i as f64 * dt;
            let psi = yaw[i - 1] + rate(s) * dt;
            t.push(s);
            x.push(x[i - 1] + 0.2 * psi.cos() * dt);
            y.push(y[i - 1] + 0.2 * psi.sin() * dt);
            yaw.push(
                (psi + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI,
            );
        }
        (t, x, y, yaw)
    }

    #[test]
    fn a_steady_turn_settles_and_a_decaying_transient_does_not_until_it_is_gone() {
        let steady = circle(|_| 0.3, 60);
        fn path(c: &(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)) -> Path2<'_> {
            Path2 {
                t: &c.0,
                x: &c.1,
                y: &c.2,
                yaw: Some(&c.3),
            }
        }
        assert!(settled_to(&path(&steady), 1.0, 20.0, 1e-4, 1.0));
        // A turn converging as exp(-t / 10 s): 2.5e-3 of it left at 60 s, 1e-5 at 115 s.
        let decaying = circle(|s| 0.3 * (1.0 - (-s / 10.0).exp()), 60);
        assert!(!settled_to(&path(&decaying), 1.0, 20.0, 1e-4, 1.0));
        let later = circle(|s| 0.3 * (1.0 - (-s / 10.0).exp()), 160);
        assert!(settled_to(&path(&later), 1.0, 20.0, 1e-4, 1.0));
        // A slow mode (200 s) whose windows barely differ (1e-5 of the turn per
        // window at 150 s) is still 5e-4 from its limit: not settled.
        let slow = circle(|s| 0.3 * (1.0 - 2e-3 * (-s / 200.0).exp()), 150);
        assert!(!settled_to(&path(&slow), 1.0, 20.0, 1e-4, 1.0));
        // Too short for three windows, or no heading: not settled.
        assert!(!settled_to(&path(&steady), 1.0, 25.0, 1e-4, 1.0));
        // A slow oscillation of the turn (period 40 s, 1e-3 of it) whose two windows
        // happen to agree is not settled.
        let wobbly = circle(
            |s| 0.3 * (1.0 + 1e-3 * (std::f64::consts::TAU * s / 40.0).cos()),
            60,
        );
        assert!(!settled_to(&path(&wobbly), 1.0, 20.0, 1e-4, 1.0));
        let mut no_yaw = path(&steady);
        no_yaw.yaw = None;
        assert!(!settled_to(&no_yaw, 1.0, 20.0, 1e-4, 1.0));
    }
}
