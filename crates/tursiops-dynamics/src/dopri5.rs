//! Adaptive Dormand-Prince 5(4) (J. R. Dormand and P. J. Prince, J. Comp. Appl. Math. 6,
//! 1980; coefficients as in Hairer, Norsett and Wanner, "Solving Ordinary Differential
//! Equations I", Table 5.2), with local extrapolation, FSAL, and step-size control on the
//! RMS of `err_i / (atol + rtol max(|y_i|, |y1_i|))`. Output times are hit exactly: a step
//! never crosses the next requested time.

use crate::error::DynamicsError;
use crate::integrators::{Integrator, OdeSystem, check_divergence, finish_step};
use crate::state::StateVector;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Adaptive Dormand-Prince 5(4). As an [`Integrator`] it takes one uncontrolled
/// fifth-order step of the given size; [`Dopri5::integrate`] is the adaptive driver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5 {
    /// Relative tolerance. Default 1e-8.
    pub rtol: f64,
    /// Absolute tolerance. Default 1e-10.
    pub atol: f64,
    /// Smallest step allowed before the run is declared diverged, s. Default 1e-10.
    pub h_min: f64,
    /// Largest step, s. Default 0.05.
    pub h_max: f64,
    /// Accepted steps of the last adaptive run.
    pub accepted: usize,
    /// Rejected steps of the last adaptive run.
    pub rejected: usize,
}

impl Default for Dopri5 {
    fn default() -> Self {
        Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            h_min: 1e-10,
            h_max: 0.05,
            accepted: 0,
            rejected: 0,
        }
    }
}

impl Dopri5 {
    /// One trial step from `(t, y)` with derivative `k1`; returns `(y1, k7, error_norm)`.
    #[inline]
    fn trial<S: OdeSystem + ?Sized>(
        &self,
        sys: &mut S,
        t: f64,
        y: &StateVector,
        k1: &StateVector,
        h: f64,
    ) -> (StateVector, StateVector, f64) {
        let k2 = sys.derivative(t + C2 * h, &(y + k1 * (A21 * h)));
        let k3 = sys.derivative(t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h));
        let k4 = sys.derivative(t + C4 * h, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * h));
        let k5 = sys.derivative(
            t + C5 * h,
            &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        );
        let k6 = sys.derivative(
            t + h,
            &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        );
        let y1 = y + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
        let k7 = sys.derivative(t + h, &y1);
        let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let mut sum = 0.0;
        for i in 0..y.len() {
            let sc = self.atol + self.rtol * y[i].abs().max(y1[i].abs());
            sum += (e[i] / sc).powi(2);
        }
        (y1, k7, (sum / y.len() as f64).sqrt())
    }

    /// Integrates from `t0` to `t0 + n * dt_out`, calling `observe(k, t, y)` at every
    /// output time `t0 + k dt_out` (k = 0..=n), hit exactly. Errors on a non-finite or
    /// runaway state, or when the step falls below `h_min`.
    pub fn integrate<S, F>(
        &mut self,
        sys: &mut S,
        y: &mut StateVector,
        t0: f64,
        dt_out: f64,
        n: usize,
        mut observe: F,
    ) -> Result<(), DynamicsError>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(usize, f64, &StateVector),
    {
        let mut run = self.start(t0, dt_out, y)?;
        observe(0, t0, y);
        for k in 1..=n {
            let t = self.advance(&mut run, sys, y, t0 + k as f64 * dt_out)?;
            observe(k, t, y);
        }
        Ok(())
    }

    /// Starts an adaptive run at `(t0, y)` whose first trial step is at most `h0`: checks
    /// the tolerances and the state, and zeroes the step counts. Advance it with
    /// [`advance`](Dopri5::advance).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidValue`] for a tolerance or `h0` that is not finite and
    /// positive, [`DynamicsError::Diverged`] for a state that is.
    pub fn start(
        &mut self,
        t0: f64,
        h0: f64,
        y: &StateVector,
    ) -> Result<AdaptiveRun, DynamicsError> {
        for (key, v) in [("rtol", self.rtol), ("atol", self.atol), ("dt", h0)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(DynamicsError::InvalidValue {
                    key: key.into(),
                    value: tursiops_robot::shown_number(v),
                    reason: "must be finite and positive".into(),
                });
            }
        }
        self.accepted = 0;
        self.rejected = 0;
        check_divergence(t0, y)?;
        Ok(AdaptiveRun {
            t: t0,
            h: h0.min(self.h_max),
            k1: None,
        })
    }

    /// Advances `y` to `target` (hit exactly; nothing happens if the run is already there)
    /// under error control, and returns the time reached.
    ///
    /// # Errors
    /// [`DynamicsError::Diverged`] on a non-finite or runaway state, or when the step falls
    /// below `h_min`.
    pub fn advance<S>(
        &mut self,
        run: &mut AdaptiveRun,
        sys: &mut S,
        y: &mut StateVector,
        target: f64,
    ) -> Result<f64, DynamicsError>
    where
        S: OdeSystem + ?Sized,
    {
        let (mut t, mut h) = (run.t, run.h);
        let mut k1 = match run.k1.take() {
            Some(k1) => k1,
            None => sys.derivative(t, y),
        };
        while t < target {
            let last = target - t <= h * (1.0 + 1e-12);
            let step = if last { target - t } else { h };
            let (y1, k7, err) = self.trial(sys, t, y, &k1, step);
            if err <= 1.0 && err.is_finite() {
                t = if last { target } else { t + step };
                *y = y1;
                finish_step(sys, y);
                check_divergence(t, y)?;
                k1 = if sys.planar() {
                    sys.derivative(t, y)
                } else {
                    k7
                };
                self.accepted += 1;
                let grow = if err == 0.0 {
                    5.0
                } else {
                    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                };
                if !last || step >= h {
                    h = (step * grow).min(self.h_max);
                }
            } else {
                self.rejected += 1;
                let shrink = if err.is_finite() {
                    (0.9 * err.powf(-0.25)).clamp(0.1, 0.9)
                } else {
                    0.1
                };
                h = step * shrink;
                if h < self.h_min {
                    return Err(DynamicsError::Diverged {
                        time_s: t,
                        variable: "step size",
                        value: h,
                        reason: format!("below the minimum {} s at rtol {}", self.h_min, self.rtol),
                    });
                }
            }
        }
        *run = AdaptiveRun { t, h, k1: Some(k1) };
        Ok(run.t)
    }
}

/// Where an adaptive [`Dopri5`] run stands between calls of
/// [`advance`](Dopri5::advance): the time, the next trial step, and the derivative at the
/// current state (first-same-as-last).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveRun {
    t: f64,
    h: f64,
    k1: Option<StateVector>,
}

impl AdaptiveRun {
    /// The time reached, s.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// Forgets the derivative kept from the last step, so that the next
    /// [`advance`](Dopri5::advance) evaluates it afresh: call it when the system changed
    /// at the current time (a new joint command).
    pub fn system_changed(&mut self) {
        self.k1 = None;
    }
}

impl Integrator for Dopri5 {
    fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &mut StateVector, dt: f64) {
        let k1 = sys.derivative(t, y);
        let (y1, _, _) = self.trial(sys, t, y, &k1, dt);
        *y = y1;
        finish_step(sys, y);
    }

    fn name(&self) -> &'static str {
        crate::IntegratorKind::DOPRI5.name()
    }
}
