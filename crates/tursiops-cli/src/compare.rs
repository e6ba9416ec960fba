//! `tursiops compare`: one case under several force models, each explained: the
//! turning metrics, the mean force of every component over the steady cycles, the flow's
//! dimensionless numbers and the theory's notes on where its assumptions fail.

use std::process::ExitCode;

use serde::Serialize;
use serde_json::{Map, Value};
use tursiops::Explanation;
use tursiops::hydro::validity::FinFlow;

use crate::args::CompareArgs;
use crate::case::single;
use crate::case::{Case, case, load_model_spec};
use crate::output::RunRecord;
use crate::sweep::{stream, worker_count};

/// One model's row of `compare --json`: the simulate record, then the explanation.
#[derive(Debug, Serialize)]
pub struct Explained {
    #[serde(flatten)]
    pub record: RunRecord,
    /// Whether the robot swims (mean speed at least 1 mm/s); when not, `radius_m` is null.
    pub swims: bool,
    /// Component name to its mean `[fx_n, fy_n, mz_n_m]` over the steady cycles (body
    /// frame, about the centre of mass).
    pub components: Map<String, Value>,
    /// The flow's numbers: Reynolds number, and per beating fin its frequency,
    /// excursion, Strouhal number, reduced frequency and largest incidence.
    pub flow: Value,
    /// One line per assumption of the theory that this flow breaks.
    pub validity: Vec<String>,
}

fn fin_json(f: &Option<FinFlow>) -> Value {
    match f {
        None => Value::Null,
        Some(f) => serde_json::json!({
            "frequency_hz": f.frequency_hz,
            "excursion_m": f.excursion_m,
            "chord_m": f.chord_m,
            "aspect_ratio": f.aspect_ratio,
            "strouhal": crate::output::finite(f.strouhal),
            "reduced_frequency": crate::output::finite(f.reduced_frequency),
            "max_incidence_deg": f.max_incidence_rad.to_degrees(),
        }),
    }
}

/// Runs `case` recording forces and joints and explains it.
pub fn explained(case: &Case) -> anyhow::Result<Explained> {
    let sim = case.simulation()?.record(tursiops::Record {
        forces: true,
        joints: true,
        ..tursiops::Record::default()
    });
    let result = sim.run()?;
    let why: Explanation = sim.explain(&result)?;
    let mut record = case.record(&result);
    if !why.swims {
        record.radius_m = None;
        record.radius_bl = None;
    }
    let components = why
        .components
        .iter()
        .map(|c| {
            (
                c.name.clone(),
                serde_json::json!([c.fx_n, c.fy_n, c.mz_n_m]),
            )
        })
        .collect();
    let flow = serde_json::json!({
        "speed_m_s": why.flow.speed_m_s,
        "reynolds": why.flow.reynolds,
        "caudal": fin_json(&why.flow.caudal),
        "pectoral": fin_json(&why.flow.pectoral),
        "window_s": why.window_s,
    });
    Ok(Explained {
        record,
        swims: why.swims,
        components,
        flow,
        validity: why.validity,
    })
}

pub fn compare(a: CompareArgs) -> anyhow::Result<ExitCode> {
    let (base, lists) = case(&a.gait)?;
    let (f, h) = single(&lists)?;
    let mut cases = Vec::with_capacity(a.models.len());
    for model in &a.models {
        let mut c = base.with(f, h);
        c.model = load_model_spec(model)?;
        c.model.build(&c.robot)?;
        cases.push(c);
    }
    let threads = worker_count(a.threads, cases.len())?;
    let mut rows = Vec::with_capacity(cases.len());
    stream(
        cases.len(),
        threads,
        !a.json,
        |i| explained(&cases[i]),
        |_, r| {
            rows.push(r?);
            Ok(())
        },
    )?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "pattern {}, pectoral {:.3} Hz, head {:.2} deg",
        base.gait.params.pattern,
        f,
        if base.gait.params.pattern.uses_head() {
            h
        } else {
            0.0
        }
    );
    outln!(
        "{:<24} {:>12} {:>10} {:>9} {:>9} {:>8}",
        "model",
        "yaw_rad_s",
        "radius_m",
        "radius_BL",
        "speed_m_s",
        "settled"
    );
    let shown = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.4}"));
    for r in &rows {
        let rec = &r.record;
        outln!(
            "{:<24} {:>12.5} {:>10} {:>9} {:>9.4} {:>8}",
            rec.model,
            rec.yaw_rate_rad_s,
            shown(rec.radius_m),
            shown(rec.radius_bl),
            rec.speed_m_s,
            if rec.settled { "yes" } else { "NO" }
        );
    }
    for r in &rows {
        outln!();
        let flow = &r.flow;
        let mut line = format!(
            "{}: Reynolds {:.3e}",
            r.record.model,
            flow["reynolds"].as_f64().unwrap_or(f64::NAN)
        );
        for fin in ["caudal", "pectoral"] {
            if let Some(v) = flow[fin].as_object() {
                let g = |k: &str| {
                    v.get(k)
                        .and_then(Value::as_f64)
                        .map_or("none".to_string(), |x| format!("{x:.3}"))
                };
                line.push_str(&format!(
                    "; {fin} St {}, k {}, excursion {} m, incidence up to {} deg",
                    g("strouhal"),
                    g("reduced_frequency"),
                    g("excursion_m"),
                    g("max_incidence_deg")
                ));
            }
        }
        outln!("{line}");
        outln!(
            "  {:<26} {:>10} {:>10} {:>10}",
            "mean over steady cycles",
            "fx_n",
            "fy_n",
            "mz_n_m"
        );
        let mut total = [0.0; 3];
        for (name, v) in &r.components {
            let g = |k: usize| v.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
            for (k, t) in total.iter_mut().enumerate() {
                *t += g(k);
            }
            outln!(
                "  {:<26} {:>+10.4} {:>+10.4} {:>+10.4}",
                name,
                g(0),
                g(1),
                g(2)
            );
        }
        outln!(
            "  {:<26} {:>+10.4} {:>+10.4} {:>+10.4}",
            "total (the inertial reaction)",
            total[0],
            total[1],
            total[2]
        );
        if r.validity.is_empty() {
            outln!("  within the theory's assumptions");
        }
        for v in &r.validity {
            outln!("  - {v}");
        }
    }
    Ok(ExitCode::SUCCESS)
}
