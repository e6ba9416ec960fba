//! The calibration problem in the minimisers' scaled coordinates: a parameter vector `x`
//! whose entry `k` is parameter `k`'s value over its scale (its start value, or a tenth of
//! its search range when that is zero), projected onto the bounds the setup names
//! ([`crate::Bounds`]).

use faer::Mat;
use tursiops::Error;

use crate::objective::stacked;
use crate::parameter::Parameter;
use crate::reference::Reference;
use crate::setup::Setup;

/// The setup being fitted, the data and the free parameters.
pub(crate) struct Problem<'a> {
    pub setup: &'a mut Setup,
    pub reference: &'a Reference,
    pub params: &'a [Parameter],
    pub scale: Vec<f64>,
}

/// Where a minimiser stands: the point, its stacked objective and cost, the iterations
/// taken.
pub(crate) struct Iterate {
    pub x: Vec<f64>,
    pub r: Vec<f64>,
    pub cost: f64,
    pub iterations: usize,
}

impl Problem<'_> {
    /// Writes the point `x` (projected onto the bounds) into the setup's model.
    pub fn apply(&mut self, x: &[f64]) -> Result<(), Error> {
        for (p, (xi, s)) in self.params.iter().zip(x.iter().zip(&self.scale)) {
            let [lower, upper] = self.setup.bounds.of(*p);
            self.setup.set(*p, (xi * s).clamp(lower, upper))?;
        }
        Ok(())
    }

    /// Projects `x` onto the bounds.
    pub fn clamp(&self, x: &mut [f64]) {
        for ((xi, s), p) in x.iter_mut().zip(&self.scale).zip(self.params) {
            let [lower, upper] = self.setup.bounds.of(*p);
            *xi = (*xi * s).clamp(lower, upper) / s;
        }
    }

    /// The stacked objective at the setup's current point, and how many of its entries are
    /// the reported numbers.
    pub fn stacked(&self) -> Result<(Vec<f64>, usize), Error> {
        stacked(self.setup, self.reference)
    }

    /// The forward-difference Jacobian of the stacked objective at `x`, whose objective is
    /// `r`: backward at an upper bound or where the forward point is infeasible (a joint
    /// limit, a diverging run). The columns are computed in parallel, each on its own copy
    /// of the setup (their cases in parallel within), so that every core has work even
    /// when the data have fewer cases than the machine has cores. Leaves the setup at `x`.
    pub fn jacobian(&mut self, x: &[f64], r: &[f64]) -> Result<Mat<f64>, Error> {
        use rayon::prelude::*;
        let (nr, np) = (r.len(), self.params.len());
        let base: &Setup = self.setup;
        let (params, scale, reference) = (self.params, &self.scale, self.reference);
        let columns: Vec<Result<Vec<f64>, Error>> = (0..np)
            .into_par_iter()
            .map(|k| {
                let mut setup = base.clone();
                let mut column = Problem {
                    setup: &mut setup,
                    reference,
                    params,
                    scale: scale.clone(),
                };
                let mut xp = x.to_vec();
                let h = 1e-3 * x[k].abs().max(1e-2);
                let mut sign = if (xp[k] + h) * scale[k] <= base.bounds.of(params[k])[1] {
                    1.0
                } else {
                    -1.0
                };
                xp[k] += sign * h;
                column.apply(&xp)?;
                let rp = match column.stacked() {
                    Ok((rp, _)) => rp,
                    Err(_) => {
                        sign = -sign;
                        xp[k] = x[k] + sign * h;
                        column.apply(&xp)?;
                        column.stacked()?.0
                    }
                };
                Ok((0..nr).map(|i| (rp[i] - r[i]) / (sign * h)).collect())
            })
            .collect();
        let mut j = Mat::<f64>::zeros(nr, np);
        for (k, column) in columns.into_iter().enumerate() {
            for (i, v) in column?.into_iter().enumerate() {
                j[(i, k)] = v;
            }
        }
        self.apply(x)?;
        Ok(j)
    }
}

/// The cost both minimisers reduce: the sum of squares of the stacked objective.
pub(crate) fn sum_of_squares(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}
