//! A joint's servo over one control interval, in closed form.
//!
//! The servo follows the reference `r(s) = target + rate s` (`s`, the time since the
//! command, within the interval) as a rate-limited first-order lag,
//! `dtheta/ds = clamp((r - theta) / tau, -v_max, v_max)`, and stops at the joint's angle
//! limits. With `tau = 0` (an ideal servo) it moves at `+-v_max` until it meets the
//! reference and follows it exactly from then on. Both are solved exactly, so the joint's
//! motion within an interval is a function of time alone, which the integrators may
//! sample at any stage.
//!
//! For a lag, with the tracking error `e = r - theta`: unsaturated, `de/ds = rate - e/tau`,
//! so `e(s) = rate tau + (e0 - rate tau) exp(-s/tau)` and `dtheta/ds = e/tau`; while
//! `|e0| / tau > v_max` the servo slews at `sigma = sign(e0) v_max` and
//! `e(s) = e0 + (rate - sigma) s`, which reaches `sigma tau` (the end of saturation) at
//! `s1 = (e0 - sigma tau) / (sigma - rate)`. After `s1` the rate moves monotonically from
//! `sigma` towards `rate`, which the command clipped to `|rate| <= v_max`, so it never
//! saturates again.

/// What bounds one joint's servo.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ServoLimits {
    /// Angle limits, rad (infinite for a continuous joint).
    pub lower_rad: f64,
    pub upper_rad: f64,
    /// The fastest the servo turns, rad/s (infinite when the URDF gives none).
    pub velocity_rad_s: f64,
    /// First-order time constant, s (0: ideal).
    pub lag_s: f64,
}

/// A servo's motion over one control interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Segment {
    theta0: f64,
    target: f64,
    rate: f64,
    limits: ServoLimits,
    /// Slew rate `+-v_max` before `s1`, 0 when there is no slewing phase.
    sigma: f64,
    /// End of the slewing phase, s (0 when there is none; infinite when the servo never
    /// catches a reference that runs away at its top speed).
    s1: f64,
    /// Tracking error at `s1` (lag only).
    e1: f64,
    /// The ideal servo's blend onto the reference: offset and its rate at the command,
    /// and the interval `T` (0 when there is no blend).
    d0: f64,
    d0_rate: f64,
    horizon: f64,
}

impl Segment {
    /// The motion from `theta0` (moving at `rate0`) towards a command already clipped to
    /// `limits` (target within the angle limits, `|rate| <= v_max`); an ideal servo joins
    /// the reference within `horizon_s` where it can.
    pub(crate) fn new(
        theta0: f64,
        rate0: f64,
        target: f64,
        rate: f64,
        limits: ServoLimits,
        horizon_s: f64,
    ) -> Segment {
        let v = limits.velocity_rad_s;
        let tau = limits.lag_s;
        let e0 = target - theta0;
        let mut seg = Segment {
            theta0,
            target,
            rate,
            limits,
            sigma: 0.0,
            s1: 0.0,
            e1: e0,
            d0: 0.0,
            d0_rate: 0.0,
            horizon: 0.0,
        };
        let (d0, d0_rate) = (-e0, rate0 - rate);
        let blend_fits = horizon_s > 0.0
            && d0.is_finite()
            && d0_rate.is_finite()
            && rate.abs() + 1.5 * d0.abs() / horizon_s + d0_rate.abs() <= v;
        if tau == 0.0 && (d0 != 0.0 || d0_rate != 0.0) && blend_fits {
            seg.e1 = 0.0;
            seg.d0 = d0;
            seg.d0_rate = d0_rate;
            seg.horizon = horizon_s;
            return seg;
        }
        if tau > 0.0 {
            if e0.abs() > v * tau {
                let sigma = v.copysign(e0);
                seg.sigma = sigma;
                seg.e1 = sigma * tau;
                seg.s1 = if sigma == rate {
                    f64::INFINITY
                } else {
                    (e0 - sigma * tau) / (sigma - rate)
                };
            }
        } else if e0 != 0.0 && v.is_finite() {
            let sigma = v.copysign(e0);
            seg.sigma = sigma;
            seg.e1 = 0.0;
            seg.s1 = if sigma == rate {
                f64::INFINITY
            } else {
                e0 / (sigma - rate)
            };
        } else {
            seg.e1 = 0.0;
        }
        seg
    }

    /// Angle and rate at `s` seconds into the interval, before the angle limits.
    fn free(&self, s: f64) -> (f64, f64) {
        if s < self.s1 {
            return (self.theta0 + self.sigma * s, self.sigma);
        }
        let tau = self.limits.lag_s;
        let r = self.target + self.rate * s;
        if s < self.horizon {
            let t = self.horizon;
            let u = s / t;
            let (h00, h10) = ((2.0 * u - 3.0) * u * u + 1.0, ((u - 2.0) * u + 1.0) * u);
            let (dh00, dh10) = (6.0 * (u - 1.0) * u, (3.0 * u - 4.0) * u + 1.0);
            let d = h00 * self.d0 + h10 * t * self.d0_rate;
            let dd = dh00 * self.d0 / t + dh10 * self.d0_rate;
            return (r + d, self.rate + dd);
        }
        if tau > 0.0 {
            let d = s - self.s1;
            let decay = (-d / tau).exp();
            let e = self.rate * tau + (self.e1 - self.rate * tau) * decay;
            (r - e, e / tau)
        } else {
            (r, self.rate)
        }
    }

    /// Angle (rad) and rate (rad/s) at `s` seconds into the interval: the joint rests
    /// against a limit it reaches.
    pub(crate) fn at(&self, s: f64) -> (f64, f64) {
        let (theta, rate) = self.free(s.max(0.0));
        if theta <= self.limits.lower_rad {
            (self.limits.lower_rad, 0.0)
        } else if theta >= self.limits.upper_rad {
            (self.limits.upper_rad, 0.0)
        } else {
            (theta, rate)
        }
    }

    /// The last time in `(0, s]` at which the rate changes sign, if it does.
    pub(crate) fn last_reversal(&self, s: f64) -> Option<f64> {
        if self.horizon > 0.0 {
            return self.blend_reversal(s);
        }
        let tau = self.limits.lag_s;
        let mut last = None;
        // Slewing, then tracking: a reversal at the switch.
        if self.s1 > 0.0 && self.s1 <= s && self.sigma != 0.0 {
            let after = self.free(self.s1).1;
            let after = if tau > 0.0 { after } else { self.rate };
            if after * self.sigma < 0.0 {
                last = Some(self.s1);
            }
        }
        // A lag's rate `e/tau` crosses zero where `e(s) = 0`.
        if tau > 0.0 && self.rate != 0.0 {
            let a = self.rate * tau;
            let ratio = (self.e1 - a) / -a;
            if ratio > 1.0 {
                let sz = self.s1 + tau * ratio.ln();
                if sz > 0.0 && sz <= s {
                    last = Some(last.map_or(sz, |l: f64| l.max(sz)));
                }
            }
        }
        last
    }
}

impl Segment {
    /// The last sign change of the blend's rate in `(0, s]`: the rate
    /// `omega_c + h00'(u) d0 / T + h10'(u) d0'` is a quadratic in `u`, constant after `T`.
    fn blend_reversal(&self, s: f64) -> Option<f64> {
        let t = self.horizon;
        let (d, dr, w) = (self.d0 / t, self.d0_rate, self.rate);
        // a u^2 + b u + c = 0.
        let (a, b, c) = (6.0 * d + 3.0 * dr, -6.0 * d - 4.0 * dr, dr + w);
        let u_max = (s / t).min(1.0);
        let mut roots = [f64::NAN; 2];
        if a.abs() > 1e-300 {
            let disc = b * b - 4.0 * a * c;
            if disc > 0.0 {
                let q = -0.5 * (b + disc.sqrt().copysign(b));
                roots = [q / a, c / q];
            }
        } else if b != 0.0 {
            roots[0] = -c / b;
        }
        roots
            .into_iter()
            .filter(|u| *u > 0.0 && *u <= u_max)
            .map(|u| u * t)
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(v: f64, tau: f64) -> ServoLimits {
        ServoLimits {
            lower_rad: -1.0,
            upper_rad: 1.0,
            velocity_rad_s: v,
            lag_s: tau,
        }
    }

    /// The servo ODE `dtheta/ds = clamp((r - theta)/tau, -v, v)` by small Euler steps.
    fn integrated(theta0: f64, target: f64, rate: f64, l: ServoLimits, s: f64) -> f64 {
        let n = 200_000;
        let h = s / n as f64;
        let mut th = theta0;
        for i in 0..n {
            let r = target + rate * (i as f64 * h);
            let w = if l.lag_s > 0.0 {
                ((r - th) / l.lag_s).clamp(-l.velocity_rad_s, l.velocity_rad_s)
            } else {
                ((r - th) / h).clamp(-l.velocity_rad_s, l.velocity_rad_s)
            };
            th += w * h;
        }
        th.clamp(l.lower_rad, l.upper_rad)
    }

    #[test]
    fn the_closed_form_solves_the_servo_equation() {
        for &(theta0, target, rate, v, tau) in &[
            (0.0, 0.5, 0.0, 3.0, 0.05),  // saturated, then exponential
            (0.0, 0.05, 0.0, 3.0, 0.05), // never saturated
            (0.3, -0.2, 1.0, 3.0, 0.1),  // a ramp against the step: the rate reverses
            (0.0, 0.5, 0.0, 3.0, 0.0),   // ideal: slews at 3 rad/s, then holds
            (0.2, -0.1, 2.0, 3.0, 0.0),  // ideal, meets a moving reference
            (0.0, 0.8, 0.5, 2.0, 0.02),  // runs into the upper stop
        ] {
            let l = limits(v, tau);
            let seg = Segment::new(theta0, 0.0, target, rate, l, 0.0);
            for s in [0.01, 0.05, 0.1, 0.2, 0.4] {
                let (got, _) = seg.at(s);
                let want = integrated(theta0, target, rate, l, s);
                assert!(
                    (got - want).abs() < 2e-4,
                    "{theta0} -> {target} + {rate} s, v {v}, tau {tau}: at {s} s {got} against {want}"
                );
            }
        }
    }

    #[test]
    fn the_rate_is_the_derivative_of_the_angle_and_never_beyond_the_limit() {
        for &(theta0, target, rate, tau) in &[
            (0.0, 0.5, 0.0, 0.05),
            (0.3, -0.2, 1.0, 0.1),
            (0.2, -0.1, 2.0, 0.0),
        ] {
            let seg = Segment::new(theta0, 0.0, target, rate, limits(3.0, tau), 0.0);
            for i in 1..400 {
                let s = i as f64 * 1e-3;
                let h = 1e-7;
                let fd = (seg.at(s + h).0 - seg.at(s - h).0) / (2.0 * h);
                let (_, w) = seg.at(s);
                assert!(w.abs() <= 3.0 + 1e-12, "rate {w} at {s}");
                if (s - seg.s1).abs() > 1e-6 {
                    assert!((fd - w).abs() < 1e-5, "at {s}: {fd} against {w}");
                }
            }
        }
    }

    #[test]
    fn the_blend_joins_the_reference_with_a_continuous_rate() {
        let l = limits(15.0, 0.0);
        // Off by 0.01 rad and 0.5 rad/s from a reference moving at 1 rad/s.
        let seg = Segment::new(0.21, 1.5, 0.2, 1.0, l, 0.02);
        let (a0, w0) = seg.at(0.0);
        assert!((a0 - 0.21).abs() < 1e-15 && (w0 - 1.5).abs() < 1e-12);
        let (a1, w1) = seg.at(0.02);
        assert!((a1 - 0.22).abs() < 1e-12 && (w1 - 1.0).abs() < 1e-12);
        for i in 1..200 {
            let s = i as f64 * 1e-4;
            let h = 1e-8;
            let fd = (seg.at(s + h).0 - seg.at(s - h).0) / (2.0 * h);
            assert!((fd - seg.at(s).1).abs() < 1e-5, "at {s}");
        }
        // Too far to blend at 15 rad/s within 20 ms: it slews.
        let far = Segment::new(0.0, 0.0, 0.5, 0.0, l, 0.02);
        assert_eq!(far.at(0.01).1, 15.0);
        // A reversal inside the blend: from 2 rad/s to a reference moving at -1 rad/s.
        let rev = Segment::new(0.0, 2.0, 0.0, -1.0, l, 0.05);
        let s = rev.last_reversal(0.05).expect("reverses");
        assert!(rev.at(s - 1e-7).1 > 0.0 && rev.at(s + 1e-7).1 < 0.0, "{s}");
    }

    #[test]
    fn a_reversal_is_found_where_the_rate_changes_sign() {
        let seg = Segment::new(0.3, 0.0, -0.2, 1.0, limits(3.0, 0.1), 0.0);
        let s = seg.last_reversal(1.0).expect("the rate reverses");
        let (_, before) = seg.at(s - 1e-6);
        let (_, after) = seg.at(s + 1e-6);
        assert!(before < 0.0 && after > 0.0, "{before} {after} at {s}");
        assert_eq!(
            Segment::new(0.0, 0.0, 0.5, 0.0, limits(3.0, 0.05), 0.0).last_reversal(1.0),
            None
        );
    }
}
