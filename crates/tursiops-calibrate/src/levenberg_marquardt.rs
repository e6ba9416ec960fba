//! Bounded Levenberg-Marquardt: Marquardt's diagonal scaling on a forward-difference
//! Jacobian, bounds by projection, the normal equations solved by faer's Cholesky
//! factorisation.

use faer::Mat;
use faer::linalg::solvers::Solve;
use tursiops::Error;

use crate::calibration::{StopReason, rms, worst};
use crate::objective::relative_errors;
use crate::problem::{Iterate, Problem, sum_of_squares};

/// Minimises from `it`, whose Jacobian is `j`; returns why it stopped and the Jacobian at
/// the point it stopped at (for the uncertainty).
pub(crate) fn minimise(
    problem: &mut Problem<'_>,
    it: &mut Iterate,
    mut j: Mat<f64>,
    numbers: usize,
    max_iterations: usize,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> Result<(StopReason, Mat<f64>), Error> {
    let np = problem.params.len();
    let nr = it.r.len();
    let mut lambda = 1e-2;
    let mut stop = StopReason::IterationLimit;
    while it.iterations < max_iterations {
        it.iterations += 1;
        // Normal equations (J^T J + lambda diag(J^T J)) dx = -J^T r.
        let jtj = j.transpose() * &j;
        let mut jtr = Mat::<f64>::zeros(np, 1);
        for k in 0..np {
            jtr[(k, 0)] = (0..nr).map(|i| j[(i, k)] * it.r[i]).sum();
        }
        let mut improved = false;
        let mut descended = false;
        for _ in 0..8 {
            let mut a = jtj.clone();
            for k in 0..np {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Ok(lu) = a.as_ref().llt(faer::Side::Lower) else {
                lambda *= 10.0;
                continue;
            };
            let dx = lu.solve(&jtr);
            let mut xn: Vec<f64> = (0..np).map(|k| it.x[k] - dx[(k, 0)]).collect();
            problem.clamp(&mut xn);
            problem.apply(&xn)?;
            // An infeasible trial point (beyond a joint limit, diverging) is a rejected step.
            let Ok((rn, _)) = problem.stacked() else {
                lambda *= 4.0;
                continue;
            };
            let cn = sum_of_squares(&rn);
            if cn < it.cost {
                let small = (it.cost - cn) < 1e-10 * it.cost.max(1e-30);
                it.x = xn;
                it.r = rn;
                it.cost = cn;
                lambda = (lambda / 3.0).max(1e-7);
                improved = !small;
                descended = true;
                break;
            }
            lambda *= 4.0;
        }
        problem.apply(&it.x)?;
        let e = relative_errors(problem.setup, &it.r, numbers);
        progress(it.iterations, rms(&e), worst(&e));
        if !improved {
            stop = if descended {
                StopReason::Converged
            } else {
                StopReason::NoDescent
            };
            break;
        }
        j = problem.jacobian(&it.x, &it.r)?;
    }
    Ok((stop, j))
}
