//! A calibration: the free parameters of a setup fitted to reported series and measured
//! points, with what the fit can and cannot say about them.

use std::collections::HashSet;

use tursiops::Error;

use crate::levenberg_marquardt;
use crate::nelder_mead;
use crate::parameter::Parameter;
use crate::problem::{Iterate, Problem, sum_of_squares};
use crate::reference::Reference;
use crate::setup::{Method, Setup};
use crate::uncertainty::uncertainty;

/// What a calibration found.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// The free parameters.
    pub parameters: Vec<Parameter>,
    /// Their starting values.
    pub initial: Vec<f64>,
    /// Their fitted values.
    pub values: Vec<f64>,
    /// One-sigma standard errors from the Jacobian at the optimum (NaN when not
    /// identifiable).
    pub std_errors: Vec<f64>,
    /// Correlation matrix of the fitted values.
    pub correlation: Vec<Vec<f64>>,
    /// Final residuals (relative errors).
    pub residuals: Vec<f64>,
    /// RMS of the final residuals.
    pub rms: f64,
    /// Largest magnitude of the final residuals (the number a bound on every error
    /// judges).
    pub worst: f64,
    /// Iterations taken (Levenberg-Marquardt steps or simplex moves).
    pub iterations: usize,
    /// Why the iteration stopped.
    pub stop: StopReason,
    /// Parameters (or combinations) the data cannot determine, in words.
    pub unidentifiable: Vec<String>,
}

/// Why the minimiser stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The last step reduced the cost by less than 1e-10 of itself.
    Converged,
    /// No step tried (eight damping values) reduced the cost: a local minimum, or a start
    /// point too far from one for the linearisation to help.
    NoDescent,
    /// The iteration limit was reached while the cost was still falling.
    IterationLimit,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Converged => {
                "converged (the last step changed the cost by less than 1e-10 of it)"
            }
            StopReason::NoDescent => {
                "no step reduced the cost (a local minimum, or a start too far from one)"
            }
            StopReason::IterationLimit => {
                "iteration limit reached while the cost was still falling"
            }
        })
    }
}

pub(crate) fn worst(r: &[f64]) -> f64 {
    r.iter().fold(0.0, |m, v| m.max(v.abs()))
}

pub(crate) fn rms(r: &[f64]) -> f64 {
    (sum_of_squares(r) / r.len().max(1) as f64).sqrt()
}

/// Fits the `free` parameters of `setup` to `reference` with the setup's minimiser
/// ([`Method`]), leaving the fitted values in `setup`. `progress(iteration, rms, worst)` is
/// called after every iteration with the RMS and the largest magnitude of the relative
/// errors.
///
/// Refused before any simulation: no free parameter, a parameter named twice, a norm
/// exponent outside 1-16; and, after the start point's simulation, more free parameters
/// than the data has values.
pub fn calibrate(
    setup: &mut Setup,
    reference: &Reference,
    free: &[Parameter],
    max_iterations: usize,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> Result<Calibration, Error> {
    if free.is_empty() {
        return Err(Error::InvalidValue {
            key: "--free".into(),
            value: String::new(),
            reason: "name at least one parameter".into(),
        });
    }
    let mut seen = HashSet::new();
    if let Some(p) = free.iter().find(|p| !seen.insert(**p)) {
        return Err(Error::InvalidValue {
            key: "--free".into(),
            value: p.to_string(),
            reason: "named twice; name each parameter once".into(),
        });
    }
    if !(setup.norm_exponent.is_finite() && (1.0..=16.0).contains(&setup.norm_exponent)) {
        return Err(Error::InvalidValue {
            key: "--norm".into(),
            value: setup.norm_exponent.to_string(),
            reason: "must be between 1 and 16".into(),
        });
    }
    let initial: Vec<f64> = free
        .iter()
        .map(|p| setup.get(*p))
        .collect::<Result<_, _>>()?;
    let scale: Vec<f64> = initial
        .iter()
        .zip(free)
        .map(|(v, p)| {
            let [lower, upper] = setup.bounds.of(*p);
            if v.abs() > 1e-9 {
                v.abs()
            } else {
                (upper - lower).abs().max(1e-3) * 0.1
            }
        })
        .collect();
    let method = setup.method;
    let mut problem = Problem {
        setup,
        reference,
        params: free,
        scale,
    };
    let mut x: Vec<f64> = initial
        .iter()
        .zip(&problem.scale)
        .map(|(v, s)| v / s)
        .collect();
    problem.clamp(&mut x);
    problem.apply(&x)?;
    // Reported numbers first, then the trend penalties (zero when the trends hold).
    let (r, numbers) = problem.stacked()?;
    if numbers < free.len() {
        return Err(Error::InvalidValue {
            key: "--free".into(),
            value: free.iter().map(|p| p.name()).collect::<Vec<_>>().join(","),
            reason: format!(
                "{} free parameters but the data has {numbers} values: free at most {numbers}",
                free.len()
            ),
        });
    }
    let nr = r.len();
    let cost = sum_of_squares(&r);
    let mut it = Iterate {
        x,
        r,
        cost,
        iterations: 0,
    };
    let mut stop = StopReason::IterationLimit;
    if method == Method::NelderMead {
        stop = nelder_mead::minimise(&mut problem, &mut it, numbers, max_iterations, progress)?;
    }
    let mut j = problem.jacobian(&it.x, &it.r)?;
    if method == Method::LevenbergMarquardt {
        (stop, j) = levenberg_marquardt::minimise(
            &mut problem,
            &mut it,
            j,
            numbers,
            max_iterations,
            progress,
        )?;
    }
    let u = uncertainty(&j, free, &problem.scale, it.cost, nr)?;
    let setup = problem.setup;
    let values = free
        .iter()
        .map(|p| setup.get(*p))
        .collect::<Result<_, _>>()?;
    let residuals = crate::objective::relative_errors(setup, &it.r, numbers);
    Ok(Calibration {
        parameters: free.to_vec(),
        initial,
        values,
        std_errors: u.std_errors,
        correlation: u.correlation,
        rms: rms(&residuals),
        worst: worst(&residuals),
        residuals,
        iterations: it.iterations,
        stop,
        unidentifiable: u.unidentifiable,
    })
}
