//! A model against reported series: each series' cases simulated (in parallel) and its
//! reported `{min, max}` and trend compared.

use rayon::prelude::*;
use tursiops::Error;
use tursiops::gait::Pattern;
use tursiops::metrics::TurningMetrics;

use crate::reference::{Reference, Series};
use crate::setup::Setup;

/// Reported against simulated numbers of one series.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesCheck {
    /// Series name.
    pub name: String,
    /// Pattern label.
    pub pattern: String,
    /// Swept setting and values.
    pub sweep: String,
    /// The metrics of each case, in the order of the values.
    pub cases: Vec<(f64, TurningMetrics)>,
    /// Reported (min, max) yaw rate, rad/s.
    pub yaw_reported: (f64, f64),
    /// Simulated (min, max) yaw rate.
    pub yaw_simulated: (f64, f64),
    /// Reported (min, max) radius, m.
    pub radius_reported: (f64, f64),
    /// Simulated (min, max) radius.
    pub radius_simulated: (f64, f64),
    /// The paper's trend: yaw rate rises and radius falls along the series.
    pub trend_holds: bool,
}

impl SeriesCheck {
    /// The paper's trend as penalties, one per adjacent pair of cases and quantity: how far
    /// the yaw rate falls or the radius rises from one swept value to the next, relative
    /// to the reported maximum (zero when the trend holds).
    #[must_use]
    pub fn trend_violations(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(2 * self.cases.len());
        for w in self.cases.windows(2) {
            let (a, b) = (&w[0].1, &w[1].1);
            v.push((a.yaw_rate_rad_s - b.yaw_rate_rad_s).max(0.0) / self.yaw_reported.1.abs());
            v.push((b.radius_m - a.radius_m).max(0.0) / self.radius_reported.1.abs());
        }
        v
    }

    /// Relative errors of the simulated against the reported numbers: (yaw min, yaw max,
    /// radius min, radius max).
    #[must_use]
    pub fn relative_errors(&self) -> [f64; 4] {
        let rel = |s: f64, r: f64| (s - r) / r;
        [
            rel(self.yaw_simulated.0, self.yaw_reported.0),
            rel(self.yaw_simulated.1, self.yaw_reported.1),
            rel(self.radius_simulated.0, self.radius_reported.0),
            rel(self.radius_simulated.1, self.radius_reported.1),
        ]
    }
}

pub(crate) fn pattern_of(s: &str) -> Result<Pattern, Error> {
    Ok(s.parse::<Pattern>()?)
}

/// Runs every series of `reference` (cases in parallel) and compares.
pub fn validate(setup: &Setup, reference: &Reference) -> Result<Vec<SeriesCheck>, Error> {
    let jobs: Vec<(usize, Pattern, f64, f64, f64)> = reference
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| Ok((i, pattern_of(&s.pattern)?, s)))
        .collect::<Result<Vec<_>, Error>>()?
        .into_iter()
        .flat_map(|(i, p, s)| {
            s.cases()
                .into_iter()
                .zip(s.values.clone())
                .map(move |((f, h), v)| (i, p, f, h, v))
        })
        .collect();
    let results: Vec<TurningMetrics> = jobs
        .par_iter()
        .map(|&(_, p, f, h, _)| setup.metrics(p, f, h))
        .collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for (i, s) in reference.series.iter().enumerate() {
        let cases: Vec<(f64, TurningMetrics)> = jobs
            .iter()
            .zip(&results)
            .filter(|(j, _)| j.0 == i)
            .map(|(j, m)| (j.4, *m))
            .collect();
        out.push(check(s, cases));
    }
    Ok(out)
}

fn check(s: &Series, cases: Vec<(f64, TurningMetrics)>) -> SeriesCheck {
    let yaw: Vec<f64> = cases.iter().map(|(_, m)| m.yaw_rate_rad_s).collect();
    let rad: Vec<f64> = cases.iter().map(|(_, m)| m.radius_m).collect();
    let mm = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            })
    };
    let rising = yaw.windows(2).all(|w| w[1] > w[0]);
    let falling = rad.windows(2).all(|w| w[1] < w[0]);
    SeriesCheck {
        name: s.name.clone(),
        pattern: s.pattern.clone(),
        sweep: s.sweep.clone(),
        yaw_reported: (s.yaw_rate_rad_s.min, s.yaw_rate_rad_s.max),
        yaw_simulated: mm(&yaw),
        radius_reported: (s.radius_m.min, s.radius_m.max),
        radius_simulated: mm(&rad),
        trend_holds: rising && falling,
        cases,
    }
}

/// A measured point against the model's turn at the same settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PointCheck {
    /// The measured point.
    pub point: crate::reference::Point,
    /// The model's turn at its settings.
    pub simulated: TurningMetrics,
    /// Relative error of the yaw rate (signed, left positive), if the point has one.
    pub yaw_rate_relative_error: Option<f64>,
    /// Relative error of the radius, if the point has one.
    pub radius_relative_error: Option<f64>,
}

impl PointCheck {
    /// The point's relative errors, yaw rate first.
    #[must_use]
    pub fn relative_errors(&self) -> Vec<f64> {
        [self.yaw_rate_relative_error, self.radius_relative_error]
            .into_iter()
            .flatten()
            .collect()
    }
}

/// Simulates every measured point of `reference` (in parallel) and compares: the
/// relative errors are `(simulated - measured) / |measured|` (the measurement at least
/// 1e-9), the yaw rate signed.
pub fn check_points(setup: &Setup, reference: &Reference) -> Result<Vec<PointCheck>, Error> {
    let sims: Vec<TurningMetrics> = reference
        .point
        .par_iter()
        .map(|p| {
            setup.metrics(
                pattern_of(&p.pattern)?,
                p.pectoral_frequency_hz,
                p.head_offset_deg,
            )
        })
        .collect::<Result<_, Error>>()?;
    Ok(reference
        .point
        .iter()
        .zip(sims)
        .map(|(p, m)| PointCheck {
            yaw_rate_relative_error: p.yaw_rate_rad_s.map(|y| (m.yaw_rate_rad_s - y) / y.abs()),
            radius_relative_error: p.radius_m.map(|r| (m.radius_m - r) / r.abs()),
            point: p.clone(),
            simulated: m,
        })
        .collect())
}
