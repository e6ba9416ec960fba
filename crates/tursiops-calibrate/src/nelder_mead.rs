//! Nelder and Mead's simplex (Computer Journal 7, 1965), derivative-free, bounds by
//! projection: for costs that are not smooth (a turn that jumps between steady states, a
//! norm exponent far from 2). One iteration is one simplex move (one to `n + 2`
//! simulations of the reference).

use tursiops::Error;

use crate::calibration::{StopReason, rms, worst};
use crate::objective::relative_errors;
use crate::problem::{Iterate, Problem, sum_of_squares};

type Vertex = (Vec<f64>, f64, Vec<f64>);

/// The cost and stacked objective at `x` (projected onto the bounds first); an
/// infeasible point (beyond a joint limit, diverging) is infinitely bad.
fn eval(problem: &mut Problem<'_>, x: &mut [f64]) -> Result<(f64, Vec<f64>), Error> {
    problem.clamp(x);
    problem.apply(x)?;
    Ok(match problem.stacked() {
        Ok((r, _)) => (sum_of_squares(&r), r),
        Err(_) => (f64::INFINITY, Vec::new()),
    })
}

/// Minimises from `it`, leaving the best vertex in `it` and the setup at it.
pub(crate) fn minimise(
    problem: &mut Problem<'_>,
    it: &mut Iterate,
    numbers: usize,
    max_iterations: usize,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> Result<StopReason, Error> {
    let np = problem.params.len();
    let x = it.x.clone();
    let mut stop = StopReason::IterationLimit;
    // The start and one vertex 10% along each parameter (its start value is 1 in these
    // scaled coordinates), stepping inward where that leaves the bounds.
    let mut simplex: Vec<Vertex> = vec![(x.clone(), it.cost, it.r.clone())];
    for k in 0..np {
        let mut v = x.clone();
        v[k] += 0.1;
        problem.clamp(&mut v);
        if (v[k] - x[k]).abs() < 1e-12 {
            v[k] = x[k] - 0.1;
        }
        let (c, rv) = eval(problem, &mut v)?;
        simplex.push((v, c, rv));
    }
    let centroid = |simplex: &[Vertex]| -> Vec<f64> {
        (0..np)
            .map(|k| simplex[..np].iter().map(|v| v.0[k]).sum::<f64>() / np as f64)
            .collect()
    };
    let along = |c: &[f64], worst: &[f64], t: f64| -> Vec<f64> {
        c.iter().zip(worst).map(|(c, w)| c + t * (c - w)).collect()
    };
    // Kept sorted by cost, best first: here and at the end of every move.
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    while it.iterations < max_iterations {
        it.iterations += 1;
        let (lowest, highest) = (simplex[0].1, simplex[np].1);
        let size = (1..=np)
            .flat_map(|i| (0..np).map(move |k| (i, k)))
            .map(|(i, k)| (simplex[i].0[k] - simplex[0].0[k]).abs())
            .fold(0.0, f64::max);
        if (highest - lowest) <= 1e-10 * lowest.max(1e-30) && size < 1e-6 {
            stop = StopReason::Converged;
            break;
        }
        let c = centroid(&simplex);
        // Reflection, expansion, contraction (outside or inside), shrink: Nelder and Mead
        // (1965) with the standard coefficients 1, 2, 1/2, 1/2.
        let mut xr = along(&c, &simplex[np].0, 1.0);
        let (fr, rr) = eval(problem, &mut xr)?;
        if fr < simplex[0].1 {
            let mut xe = along(&c, &simplex[np].0, 2.0);
            let (fe, re) = eval(problem, &mut xe)?;
            simplex[np] = if fe < fr { (xe, fe, re) } else { (xr, fr, rr) };
        } else if fr < simplex[np - 1].1 {
            simplex[np] = (xr, fr, rr);
        } else {
            let t = if fr < simplex[np].1 { 0.5 } else { -0.5 };
            let mut xc = along(&c, &simplex[np].0, t);
            let (fc, rc) = eval(problem, &mut xc)?;
            if fc < fr.min(simplex[np].1) {
                simplex[np] = (xc, fc, rc);
            } else {
                let x0 = simplex[0].0.clone();
                for vertex in simplex.iter_mut().skip(1) {
                    let mut v: Vec<f64> = x0
                        .iter()
                        .zip(&vertex.0)
                        .map(|(a, b)| a + 0.5 * (b - a))
                        .collect();
                    let (f, rv) = eval(problem, &mut v)?;
                    *vertex = (v, f, rv);
                }
            }
        }
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let e = relative_errors(problem.setup, &simplex[0].2, numbers);
        progress(it.iterations, rms(&e), worst(&e));
    }
    let (xb, cb, rb) = simplex.swap_remove(0);
    it.x = xb;
    it.cost = cb;
    it.r = rb;
    problem.apply(&it.x)?;
    Ok(stop)
}
