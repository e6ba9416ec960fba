//! The step response of a heading change: final error, settling time, overshoot.

use std::f64::consts::{PI, TAU};

/// How a heading trace answered a change of target heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingResponse {
    /// The heading error at the end (target minus heading, the short way), rad.
    pub final_error_rad: f64,
    /// When the heading last entered the band around the target and stayed there, s;
    /// `None` when it ends outside the band.
    pub settling_time_s: Option<f64>,
    /// How far the heading went past the target in the direction of the turn, rad (0
    /// when it never did).
    pub overshoot_rad: f64,
}

/// The smallest signed angle `a` such that `from + a` points along `to`, in [-pi, pi).
fn difference(to: f64, from: f64) -> f64 {
    (to - from + PI).rem_euclid(TAU) - PI
}

/// The response of the heading trace `(t, yaw)` (rad, wrapped or not) to the target
/// `target_rad`: the error at the end, the settling time into `band_rad` around the
/// target, and the overshoot past it in the sense of the turn. The turn is measured to
/// the copy of the target (modulo a full turn) nearest to the last heading, so a target
/// behind the start counts whichever way round it was reached.
///
/// ```
/// use std::f64::consts::FRAC_PI_2;
/// use tursiops_metrics::heading_response;
/// // A first-order turn from 0 to 90 deg with a 2 s time constant.
/// let t: Vec<f64> = (0..3000).map(|i| i as f64 * 0.01).collect();
/// let yaw: Vec<f64> = t.iter().map(|t| FRAC_PI_2 * (1.0 - (-t / 2.0).exp())).collect();
/// let r = heading_response(&t, &yaw, 90f64.to_radians(), 3f64.to_radians());
/// assert!(r.overshoot_rad == 0.0);
/// // 3 deg of 90 are left after t = 2 ln 30 = 6.8 s.
/// assert!((r.settling_time_s.unwrap() - 6.8).abs() < 0.02);
/// ```
#[must_use]
pub fn heading_response(t: &[f64], yaw: &[f64], target_rad: f64, band_rad: f64) -> HeadingResponse {
    let n = t.len().min(yaw.len());
    if n == 0 {
        return HeadingResponse {
            final_error_rad: f64::NAN,
            settling_time_s: None,
            overshoot_rad: 0.0,
        };
    }
    // Unwrap the trace, and take the copy of the target nearest to where it ends (a
    // target behind the start may be reached either way round).
    let mut unwrapped = Vec::with_capacity(n);
    let mut heading = yaw[0];
    for i in 0..n {
        if i > 0 {
            heading += difference(yaw[i], yaw[i - 1]);
        }
        unwrapped.push(heading);
    }
    let goal = heading + difference(target_rad, heading);
    let sense = (goal - yaw[0]).signum();
    let mut last_outside: Option<usize> = None;
    let mut overshoot: f64 = 0.0;
    for (i, h) in unwrapped.iter().enumerate() {
        let error = goal - h;
        if error.abs() > band_rad {
            last_outside = Some(i);
        }
        overshoot = overshoot.max(-error * sense);
    }
    let final_error_rad = difference(target_rad, yaw[n - 1]);
    let settling_time_s = match last_outside {
        None => Some(t[0]),
        Some(i) if i + 1 < n => Some(t[i + 1]),
        Some(_) => None,
    };
    HeadingResponse {
        final_error_rad,
        settling_time_s,
        overshoot_rad: overshoot,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_overshoot_past_the_target_is_measured_on_either_side_and_across_the_wrap() {
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
        // A damped oscillation about the target that overshoots by 10 deg.
        let trace = |target: f64, sense: f64| -> Vec<f64> {
            t.iter()
                .map(|&t| {
                    let e = (1.0 - t / 2.0).max(0.0);
                    let a = if t < 2.0 {
                        1.0 - e
                    } else {
                        1.0 + 0.1745 * ((t - 2.0) * 0.5).sin() * (-(t - 2.0)).exp() * 4.0
                    };
                    let h = sense * a * target.abs();
                    (h + PI).rem_euclid(TAU) - PI
                })
                .collect()
        };
        let left = heading_response(&t, &trace(3.0, 1.0), 3.0, 0.05);
        let right = heading_response(&t, &trace(-3.0, -1.0), -3.0, 0.05);
        assert!(left.overshoot_rad > 0.05, "{left:?}");
        assert!(
            (left.overshoot_rad - right.overshoot_rad).abs() < 1e-9,
            "{left:?} {right:?}"
        );
        assert!(left.final_error_rad.abs() < 0.05);
        assert_eq!(left.settling_time_s, right.settling_time_s);
    }

    #[test]
    fn a_trace_that_never_arrives_has_no_settling_time() {
        let t = [0.0, 1.0, 2.0];
        let r = heading_response(&t, &[0.0, 0.1, 0.2], 1.0, 0.05);
        assert_eq!(r.settling_time_s, None);
        assert_eq!(r.overshoot_rad, 0.0);
        assert!((r.final_error_rad - 0.8).abs() < 1e-12);
    }
}
