//! When a run may stop: its cycle-mean yaw rate and speed no longer change.

use crate::turning::Path2;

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

/// Whether the run recorded in `path` (its heading required) has settled to
/// `tolerance`: over the last `2 window_s` (whole cycles of the gait, at least two), the
/// mean yaw rate and speed of the first half and of the second differ by at most
/// `tolerance` times the second's (the yaw rate's scale at least the speed over the body
/// length, so that a straight run counts as settled). With the slow modes' relaxation
/// time below `window_s`, what is left of the transient is smaller still.
///
/// ```
/// use tursiops_metrics::{Path2, settled_to};
/// // A steady circle at 0.25 rad/s, sampled at 10 Hz for 60 s.
/// let t: Vec<f64> = (0..600).map(|i| i as f64 * 0.1).collect();
/// let x: Vec<f64> = t.iter().map(|t| 0.8 * (0.25 * t).sin()).collect();
/// let y: Vec<f64> = t.iter().map(|t| 0.8 * (1.0 - (0.25 * t).cos())).collect();
/// let yaw: Vec<f64> = t.iter().map(|t| 0.25 * t).collect();
/// let path = Path2 { t: &t, x: &x, y: &y, yaw: Some(&yaw) };
/// assert!(settled_to(&path, 20.0, 1e-4, 1.0));
/// # Ok::<(), tursiops_metrics::MetricsError>(())
/// ```
#[must_use]
pub fn settled_to(path: &Path2<'_>, window_s: f64, tolerance: f64, body_length_m: f64) -> bool {
    let Some(yaw) = path.yaw else {
        return false;
    };
    let n = path.t.len();
    if n < 3 || yaw.len() != n || window_s.is_nan() || window_s <= 0.0 {
        return false;
    }
    let end = path.t[n - 1];
    let start = end - 2.0 * window_s;
    if start < path.t[0] {
        return false;
    }
    let (yaw_a, speed_a) = window_means(path, yaw, start, end - window_s);
    let (yaw_b, speed_b) = window_means(path, yaw, end - window_s, end);
    let yaw_scale = yaw_b.abs().max(speed_b / body_length_m);
    (yaw_a - yaw_b).abs() <= tolerance * yaw_scale
        && (speed_a - speed_b).abs() <= tolerance * speed_b.max(crate::MIN_SWIMMING_SPEED_M_S)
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
        assert!(settled_to(&path(&steady), 20.0, 1e-4, 1.0));
        // A turn converging as exp(-t / 10 s): 3e-2 of it left at 35 s, 1e-5 at 115 s.
        let decaying = circle(|s| 0.3 * (1.0 - (-s / 10.0).exp()), 60);
        assert!(!settled_to(&path(&decaying), 20.0, 1e-4, 1.0));
        let later = circle(|s| 0.3 * (1.0 - (-s / 10.0).exp()), 160);
        assert!(settled_to(&path(&later), 20.0, 1e-4, 1.0));
        // Too short for two windows, or no heading: not settled.
        assert!(!settled_to(&path(&steady), 40.0, 1e-4, 1.0));
        let mut no_yaw = path(&steady);
        no_yaw.yaw = None;
        assert!(!settled_to(&no_yaw, 20.0, 1e-4, 1.0));
    }
}
