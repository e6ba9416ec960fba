//! Checks of a model beyond its reported numbers: continuity of the turn in the gait's
//! settings (no knife-edges) and the paper's qualitative statements about Pattern IV.

use rayon::prelude::*;
use tursiops::Error;
use tursiops::gait::Pattern;
use tursiops::metrics::TurningMetrics;

use crate::setup::Setup;

/// Yaw rates over a fine sweep of one setting; the turn is continuous when neighbouring
/// yaw rates differ by less than 10% of their mean and never change sign.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuityCheck {
    /// What is swept, in words (`"I at 1 Hz, posture"`).
    pub name: String,
    /// The swept setting's name and unit (`posture_deg`, `head_offset_deg`).
    pub setting: &'static str,
    /// The swept values.
    pub values: Vec<f64>,
    /// The yaw rate at each value, rad/s.
    pub yaw_rates: Vec<f64>,
    /// The largest `|w_k+1 - w_k| / mean(|w_k|, |w_k+1|)` between neighbours.
    pub worst_relative_step: f64,
    /// Whether every step is below 10% and no neighbours differ in sign.
    pub holds: bool,
}

/// The largest relative step between neighbours, and whether the sequence is continuous.
fn steps(yaw: &[f64]) -> (f64, bool) {
    let mut worst = 0.0_f64;
    let mut holds = true;
    for w in yaw.windows(2) {
        let mean = 0.5 * (w[0].abs() + w[1].abs());
        let rel = if mean > 0.0 {
            (w[1] - w[0]).abs() / mean
        } else {
            0.0
        };
        worst = worst.max(rel);
        holds &= rel < 0.10 && w[0] * w[1] >= 0.0;
    }
    (worst, holds)
}

/// Patterns I, II and IV (head 30 deg) at 1 Hz over fin postures of 86-94 deg, and
/// Pattern III over head offsets of 18-22 deg, in 1-degree steps.
pub fn continuity(setup: &Setup) -> Result<Vec<ContinuityCheck>, Error> {
    let postures: Vec<f64> = (86..=94).map(f64::from).collect();
    let heads: Vec<f64> = (18..=22).map(f64::from).collect();
    let series: Vec<(String, Pattern, &'static str, Vec<f64>)> = vec![
        (
            "I at 1 Hz".into(),
            Pattern::Flapping,
            "posture_deg",
            postures.clone(),
        ),
        (
            "II at 1 Hz".into(),
            Pattern::Swinging,
            "posture_deg",
            postures.clone(),
        ),
        (
            "IV at 1 Hz, head 30 deg".into(),
            Pattern::HeadAndFins,
            "posture_deg",
            postures,
        ),
        ("III".into(), Pattern::HeadOffset, "head_offset_deg", heads),
    ];
    let jobs: Vec<(usize, Pattern, &'static str, f64)> = series
        .iter()
        .enumerate()
        .flat_map(|(i, (_, p, s, vals))| vals.iter().map(move |&v| (i, *p, *s, v)))
        .collect();
    let results: Vec<Result<f64, Error>> = jobs
        .par_iter()
        .map(|&(_, pattern, setting, v)| {
            let gait = if setting == "posture_deg" {
                let mut g = setup.gait(pattern, 1.0, 30.0)?;
                g.pectoral_posture_rad = v.to_radians();
                g
            } else {
                setup.gait(pattern, 1.0, v)?
            };
            Ok(setup.metrics_of(gait)?.yaw_rate_rad_s)
        })
        .collect();
    let mut yaw: Vec<Vec<f64>> = vec![Vec::new(); series.len()];
    for ((i, ..), r) in jobs.iter().zip(results) {
        yaw[*i].push(r?);
    }
    Ok(series
        .into_iter()
        .zip(yaw)
        .map(|((name, _, setting, values), yaw_rates)| {
            let (worst, holds) = steps(&yaw_rates);
            ContinuityCheck {
                name,
                setting,
                values,
                yaw_rates,
                worst_relative_step: worst,
                holds,
            }
        })
        .collect())
}

/// The paper's statements about Pattern IV (Section IV.B.3): "in comparison with a single
/// turning pattern, the synergic turning pattern has a smaller turning radius and a larger
/// turning angular velocity", and over IV-a (1 Hz, head 10-40 deg) and IV-b (head 30 deg,
/// 0.5-2 Hz) "for the turning radius, the influence of the head deflection angle exceeds
/// that of the pectoral-fin swing frequency, and for the turning angular velocity, the
/// frequency has a stronger influence".
#[derive(Clone, Debug, PartialEq)]
pub struct PatternIvStatements {
    /// Pattern IV at head 30 deg and 1 Hz.
    pub iv: TurningMetrics,
    /// Pattern III at head 30 deg.
    pub iii: TurningMetrics,
    /// Pattern I at 1 Hz.
    pub i: TurningMetrics,
    /// IV-a: `(head_offset_deg, metrics)` at 1 Hz.
    pub iv_a: Vec<(f64, TurningMetrics)>,
    /// IV-b: `(pectoral_frequency_hz, metrics)` at head 30 deg.
    pub iv_b: Vec<(f64, TurningMetrics)>,
    /// IV turns faster than III and I at the same settings.
    pub faster_than_single_patterns: bool,
    /// IV turns on a smaller circle than III and I.
    pub tighter_than_single_patterns: bool,
    /// The radius's spread (max - min) over IV-a exceeds its spread over IV-b.
    pub head_moves_radius_more: bool,
    /// The yaw rate's spread over IV-b exceeds its spread over IV-a.
    pub frequency_moves_yaw_rate_more: bool,
}

fn spread(v: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    hi - lo
}

/// Simulates the cases of [`PatternIvStatements`] and evaluates the statements.
pub fn pattern_iv_statements(setup: &Setup) -> Result<PatternIvStatements, Error> {
    let heads = [10.0, 20.0, 30.0, 40.0];
    let freqs = [0.5, 1.0, 1.5, 2.0];
    let mut jobs: Vec<(Pattern, f64, f64)> = vec![
        (Pattern::HeadAndFins, 1.0, 30.0),
        (Pattern::HeadOffset, 1.0, 30.0),
        (Pattern::Flapping, 1.0, 0.0),
    ];
    jobs.extend(heads.iter().map(|&h| (Pattern::HeadAndFins, 1.0, h)));
    jobs.extend(freqs.iter().map(|&f| (Pattern::HeadAndFins, f, 30.0)));
    let runs: Vec<TurningMetrics> = jobs
        .par_iter()
        .map(|&(p, f, h)| setup.metrics(p, f, h))
        .collect::<Result<_, _>>()?;
    let (iv, iii, i) = (runs[0], runs[1], runs[2]);
    let iv_a: Vec<(f64, TurningMetrics)> = heads
        .iter()
        .copied()
        .zip(runs[3..7].iter().copied())
        .collect();
    let iv_b: Vec<(f64, TurningMetrics)> = freqs
        .iter()
        .copied()
        .zip(runs[7..11].iter().copied())
        .collect();
    let radius_a = spread(iv_a.iter().map(|(_, m)| m.radius_m));
    let radius_b = spread(iv_b.iter().map(|(_, m)| m.radius_m));
    let yaw_a = spread(iv_a.iter().map(|(_, m)| m.yaw_rate_rad_s));
    let yaw_b = spread(iv_b.iter().map(|(_, m)| m.yaw_rate_rad_s));
    Ok(PatternIvStatements {
        faster_than_single_patterns: iv.yaw_rate_rad_s > iii.yaw_rate_rad_s
            && iv.yaw_rate_rad_s > i.yaw_rate_rad_s,
        tighter_than_single_patterns: iv.radius_m < iii.radius_m && iv.radius_m < i.radius_m,
        head_moves_radius_more: radius_a > radius_b,
        frequency_moves_yaw_rate_more: yaw_b > yaw_a,
        iv,
        iii,
        i,
        iv_a,
        iv_b,
    })
}

#[cfg(test)]
mod tests {
    use super::steps;

    #[test]
    fn a_sign_change_or_a_ten_percent_step_breaks_continuity() {
        assert!(steps(&[0.20, 0.21, 0.22]).1);
        assert!(!steps(&[0.20, 0.25, 0.26]).1);
        assert!(!steps(&[0.001, -0.001]).1);
        assert!(steps(&[0.0, 0.0]).1);
        let (worst, _) = steps(&[1.0, 1.1]);
        assert!((worst - 0.1 / 1.05).abs() < 1e-12);
    }
}
