//! `tursiops stability`: the directional stability of straight swimming.

use std::process::ExitCode;

use anyhow::bail;

use crate::args::StabilityArgs;
use crate::case::{case, single};

#[derive(serde::Serialize)]
struct StabilityRecord {
    pattern: String,
    model: String,
    surge_m_s: f64,
    sway_m_s: f64,
    yaw_rate_rad_s: f64,
    eigenvalues: Vec<[f64; 2]>,
    stable: bool,
    criterion: f64,
    derivatives: Derivatives,
    components: Vec<ComponentRecord>,
    period_s: f64,
}

#[derive(serde::Serialize)]
struct Derivatives {
    y_v: f64,
    y_r: f64,
    n_v: f64,
    n_r: f64,
}

impl From<[f64; 4]> for Derivatives {
    fn from(d: [f64; 4]) -> Self {
        Derivatives {
            y_v: d[0],
            y_r: d[1],
            n_v: d[2],
            n_r: d[3],
        }
    }
}

#[derive(serde::Serialize)]
struct ComponentRecord {
    name: String,
    #[serde(flatten)]
    derivatives: Derivatives,
}

pub fn stability(a: StabilityArgs) -> anyhow::Result<ExitCode> {
    if a.gait.integrator != crate::args::IntegratorArg::Rk4 {
        bail!(
            "--integrator {}: stability finds the cycle-averaged equilibrium by Newton's method from an RK4 run's last cycle; leave it out",
            a.gait.integrator.kind().name()
        );
    }
    let (base, lists) = case(&a.gait)?;
    let (f, h) = single(&lists)?;
    let case = base.with(f, h);
    let s = case.stability()?;
    let rec = StabilityRecord {
        pattern: case.gait.params.pattern.label().to_string(),
        model: case.model.name.clone(),
        surge_m_s: s.equilibrium[0],
        sway_m_s: s.equilibrium[1],
        yaw_rate_rad_s: s.equilibrium[2],
        eigenvalues: s.eigenvalues.clone(),
        stable: s.stable,
        criterion: s.criterion,
        derivatives: s.derivatives.into(),
        components: s
            .components
            .iter()
            .map(|c| ComponentRecord {
                name: c.name.clone(),
                derivatives: c.derivatives.into(),
            })
            .collect(),
        period_s: s.period_s,
    };
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rec)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{} under {}: steady state u {:.4} m/s, v {:.4} m/s, r {:.4} rad/s (cycle-averaged, period {} s)",
        rec.pattern,
        rec.model,
        rec.surge_m_s,
        rec.sway_m_s,
        rec.yaw_rate_rad_s,
        rec.period_s
    );
    outln!("  eigenvalues (1/s):");
    for [re, im] in &rec.eigenvalues {
        outln!("    {re:+.5} {im:+.5}i");
    }
    let d = &rec.derivatives;
    outln!(
        "  Y_v {:+.4} N s/m, Y_r {:+.4} N s, N_v {:+.4} N s, N_r {:+.4} N m s",
        d.y_v,
        d.y_r,
        d.n_v,
        d.n_r
    );
    // The largest real part, zero to rounding: a perturbation neither grows nor decays.
    let largest = rec
        .eigenvalues
        .iter()
        .map(|z| z[0])
        .fold(f64::NEG_INFINITY, f64::max);
    outln!(
        "  criterion C = Y_v N_r - N_v Y_r = {:+.5}: {}",
        rec.criterion,
        if rec.stable {
            "directionally stable (every eigenvalue decays)"
        } else if largest.abs() <= 1e-9 {
            "neutral (the largest eigenvalue is zero: a perturbation neither grows nor decays)"
        } else {
            "unstable (an eigenvalue grows)"
        }
    );
    outln!("  per component (Y_v, Y_r, N_v, N_r):");
    for c in &rec.components {
        let d = &c.derivatives;
        if [d.y_v, d.y_r, d.n_v, d.n_r].iter().any(|x| x.abs() > 1e-9) {
            outln!(
                "    {:<22} {:+.4} {:+.4} {:+.4} {:+.4}",
                c.name,
                d.y_v,
                d.y_r,
                d.n_v,
                d.n_r
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
