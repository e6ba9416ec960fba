//! Standard errors, correlations and identifiability from the Jacobian at the optimum:
//! the covariance `s^2 (J^T J)^+` from the thin SVD of `J` in the scaled coordinates,
//! leaving out the directions the data cannot determine.

use faer::Mat;
use tursiops::Error;

use crate::parameter::Parameter;

/// What the Jacobian says about the fitted values.
pub(crate) struct Uncertainty {
    pub std_errors: Vec<f64>,
    pub correlation: Vec<Vec<f64>>,
    pub unidentifiable: Vec<String>,
}

/// The uncertainty of a fit of `params` (scaled by `scale`) whose objective has `nr`
/// entries and the final cost `cost`.
pub(crate) fn uncertainty(
    j: &Mat<f64>,
    params: &[Parameter],
    scale: &[f64],
    cost: f64,
    nr: usize,
) -> Result<Uncertainty, Error> {
    let np = params.len();
    let svd = j.thin_svd().map_err(|e| Error::InvalidValue {
        key: "jacobian".into(),
        value: format!("{e:?}"),
        reason: "SVD failed".into(),
    })?;
    let s: Vec<f64> = (0..np).map(|k| svd.S().column_vector()[k]).collect();
    let smax = s.iter().copied().fold(0.0, f64::max);
    let mut unidentifiable = Vec::new();
    let v = svd.V();
    for k in 0..np {
        if s[k] <= 1e-4 * smax || s[k] < 1e-9 {
            let involved: Vec<usize> = (0..np).filter(|&i| v[(i, k)].abs() > 0.3).collect();
            unidentifiable.push(if involved.len() == 1 {
                format!(
                    "{} does not change the fitted numbers (singular value {:.1e} of {:.1e})",
                    params[involved[0]], s[k], smax
                )
            } else {
                let names: Vec<&str> = involved.iter().map(|&i| params[i].name()).collect();
                let direction: Vec<String> = involved
                    .iter()
                    .map(|&i| format!("{:+.2} {}", v[(i, k)], params[i]))
                    .collect();
                format!(
                    "only one combination of {} is determined (the direction {} is free, singular value {:.1e} of {:.1e})",
                    names.join(" and "),
                    direction.join(" "),
                    s[k],
                    smax
                )
            });
        }
    }
    // Parameters that take part in an undetermined direction get no standard error.
    let dof = (nr as f64 - np as f64).max(1.0);
    let s2 = cost / dof;
    let mut cov = vec![vec![0.0; np]; np];
    let mut free_direction = vec![false; np];
    for k in 0..np {
        let keep = s[k] > 1e-4 * smax && s[k] >= 1e-9;
        for a in 0..np {
            if !keep && v[(a, k)].abs() > 0.3 {
                free_direction[a] = true;
            }
            if keep {
                for b in 0..np {
                    cov[a][b] += v[(a, k)] * v[(b, k)] / (s[k] * s[k]);
                }
            }
        }
    }
    for a in 0..np {
        for b in 0..np {
            cov[a][b] *= s2 * scale[a] * scale[b];
            if free_direction[a] || free_direction[b] {
                cov[a][b] = f64::NAN;
            }
        }
    }
    let std_errors: Vec<f64> = (0..np).map(|k| cov[k][k].sqrt()).collect();
    let correlation = (0..np)
        .map(|a| {
            (0..np)
                .map(|b| cov[a][b] / (std_errors[a] * std_errors[b]))
                .collect()
        })
        .collect();
    Ok(Uncertainty {
        std_errors,
        correlation,
        unidentifiable,
    })
}
