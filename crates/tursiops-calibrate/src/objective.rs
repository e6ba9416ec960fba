//! The calibration objective: relative errors of the reported numbers and measured
//! points, then the weighted trend violations, in the norm a setup asks for.

use tursiops::Error;

use crate::reference::Reference;
use crate::setup::Setup;
use crate::validate::{check_points, validate};

/// The residuals calibration minimises: relative errors of every reported number (four
/// per series) and of every measured point's radius and yaw rate.
pub fn residuals(setup: &Setup, reference: &Reference) -> Result<Vec<f64>, Error> {
    Ok(objective(setup, reference)?.0)
}

/// Weight of a trend violation against a relative error in the calibration objective: a
/// fall of the yaw rate by 0.1% of its reported maximum where the paper says it rises
/// costs as much as a 10% error on a reported number (weight 10 was too weak: the fit
/// traded a 0.4% reversal in Pattern II for a lower RMS).
pub const TREND_WEIGHT: f64 = 100.0;

/// The calibration objective: the residuals of [`residuals`], then the weighted trend
/// violations of every series ([`SeriesCheck::trend_violations`], zero when the paper's
/// trends hold).
fn objective(setup: &Setup, reference: &Reference) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let mut r = Vec::new();
    let mut trends = Vec::new();
    if !reference.series.is_empty() {
        for c in validate(
            setup,
            &Reference {
                point: Vec::new(),
                ..reference.clone()
            },
        )? {
            r.extend(c.relative_errors());
            trends.extend(c.trend_violations().into_iter().map(|v| TREND_WEIGHT * v));
        }
    }
    for c in check_points(setup, reference)? {
        r.extend(c.relative_errors());
    }
    let finite = |v: Vec<f64>| {
        v.into_iter()
            .map(|v| if v.is_finite() { v } else { 1e3 })
            .collect()
    };
    Ok((finite(r), finite(trends)))
}

/// The objective as one vector, and how many of its entries are the reported numbers.
///
/// With a norm exponent p other than 2 the reported numbers' entries are
/// `sgn(e) |e|^(p/2)`, so that their sum of squares is `sum |e|^p`; [`relative_errors`]
/// undoes it.
pub(crate) fn stacked(setup: &Setup, reference: &Reference) -> Result<(Vec<f64>, usize), Error> {
    let (mut r, trends) = objective(setup, reference)?;
    let n = r.len();
    for e in &mut r {
        *e = signed_power(*e, setup.norm_exponent / 2.0);
    }
    r.extend(trends);
    Ok((r, n))
}

/// `sgn(e) |e|^q`, exact for q = 1.
fn signed_power(e: f64, q: f64) -> f64 {
    if q == 1.0 {
        e
    } else {
        e.signum() * e.abs().powf(q)
    }
}

/// The relative errors behind the first `n` entries of a [`stacked`] objective.
pub(crate) fn relative_errors(setup: &Setup, r: &[f64], n: usize) -> Vec<f64> {
    r[..n]
        .iter()
        .map(|e| signed_power(*e, 2.0 / setup.norm_exponent))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::signed_power;

    /// The L^p objective's entries square to |e|^p and map back to the errors.
    #[test]
    fn norm_entries_square_to_the_pth_power_and_invert() {
        for p in [2.0, 4.0, 6.0] {
            for e in [-0.3, -0.01, 0.0, 0.05, 0.25] {
                let s = signed_power(e, p / 2.0);
                assert!((s * s - f64::abs(e).powf(p)).abs() < 1e-15);
                assert!((signed_power(s, 2.0 / p) - e).abs() < 1e-15);
                assert!(s * e >= 0.0, "sign kept");
            }
        }
    }
}
