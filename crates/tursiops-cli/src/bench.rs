//! `tursiops bench`: steps per second of each integrator on the standard case.

use std::process::ExitCode;

use anyhow::bail;

use crate::args::BenchArgs;
use crate::case::load_model_spec;

/// One row of `tursiops bench`: the fastest of `--repeat` runs of one integrator at
/// dt 1 ms over 60 s.
#[derive(Debug, serde::Serialize)]
struct BenchRow {
    integrator: &'static str,
    steps: usize,
    seconds: f64,
    steps_per_second: f64,
    us_per_step: f64,
}

/// The row of the command line's defaults: the standard case as `simulate` runs it,
/// RK4 at the step the default tolerance picks by step halving, stopped once settled
/// (at most 300 s). Its time is the whole of that, the halving's coarser runs included.
#[derive(Debug, serde::Serialize)]
struct DefaultRow {
    integrator: &'static str,
    setting: String,
    seconds: f64,
    steps: usize,
    step_s: f64,
    duration_s: f64,
    estimated_error: Option<f64>,
}

/// A row of `bench --json`.
#[derive(serde::Serialize)]
#[serde(untagged)]
enum Row<'a> {
    Integrator(&'a BenchRow),
    Defaults(&'a DefaultRow),
}

/// The standard case under `spec` with `integrator`: the dolphin, the model built on the
/// simulation's own robot.
fn standard_case(
    spec: &tursiops::hydro::ModelSpec,
    gait: tursiops::GaitParams,
    integrator: tursiops::dynamics::IntegratorKind,
) -> anyhow::Result<tursiops::Simulation> {
    let sim = tursiops::Simulation::dolphin()?;
    let model = spec.build(sim.robot())?;
    Ok(sim.model(Box::new(model)).gait(gait).integrator(integrator))
}

/// The fastest wall time of `repeat` runs of `sim` (at least one; a run does not change
/// it), with the last run's result.
fn fastest(
    sim: &tursiops::Simulation,
    repeat: usize,
) -> anyhow::Result<(f64, tursiops::SimulationResult)> {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeat.max(1) {
        let t0 = std::time::Instant::now();
        let r = sim.run()?;
        best = best.min(t0.elapsed().as_secs_f64());
        last = Some(r);
    }
    last.map(|r| (best, r))
        .ok_or_else(|| anyhow::anyhow!("no run was timed"))
}

pub fn bench(a: BenchArgs) -> anyhow::Result<ExitCode> {
    use tursiops::dynamics::IntegratorKind;
    if a.repeat == 0 {
        bail!("--repeat 0: must be at least 1");
    }
    if a.repeat > 100 {
        bail!(
            "--repeat {}: at most 100 (the fastest of a few runs is the measurement)",
            a.repeat
        );
    }
    if a.work_precision {
        if a.integrator.is_some() {
            bail!("--integrator with --work-precision: name the ladders with --integrators");
        }
        return crate::work_precision::work_precision(&a);
    }
    let kinds: Vec<IntegratorKind> = match (a.integrator, a.defaults) {
        (_, true) => Vec::new(),
        (None, false) => IntegratorKind::ALL.to_vec(),
        (Some(arg), false) => vec![arg.kind()],
    };
    let gait = tursiops::work_precision::standard_gait();
    let spec = load_model_spec(&a.model)?;
    let mut rows = Vec::new();
    // The defaults' row: alone (`--defaults`) or after every integrator (no `--integrator`).
    let default_row = if a.integrator.is_none() {
        let tolerance = tursiops::DEFAULT_TOLERANCE;
        let sim = standard_case(&spec, gait, IntegratorKind::Rk4)?
            .duration_s(300.0)
            .tolerance(tolerance);
        let (best, r) = fastest(&sim, a.repeat)?;
        Some(DefaultRow {
            integrator: "rk4",
            setting: format!("--tolerance {tolerance:e}, stopped when settled (at most 300 s)"),
            seconds: best,
            steps: r.steps,
            step_s: r.step_s,
            duration_s: r.duration_s,
            estimated_error: r.estimated_error,
        })
    } else {
        None
    };
    for kind in kinds {
        let name = kind.name();
        let sim = standard_case(&spec, gait, kind)?
            .dt_s(1e-3)
            .duration_s(60.0);
        let (best, r) = fastest(&sim, a.repeat)?;
        let steps = r.steps;
        rows.push(BenchRow {
            integrator: name,
            steps,
            seconds: best,
            steps_per_second: steps as f64 / best,
            us_per_step: best * 1e6 / steps as f64,
        });
    }
    if a.json {
        // Each row with its fields in their struct's order.
        let mut all: Vec<Row<'_>> = rows.iter().map(Row::Integrator).collect();
        all.extend(default_row.as_ref().map(Row::Defaults));
        outln!("{}", serde_json::to_string_pretty(&all)?);
    } else {
        outln!(
            "standard case: dolphin, Pattern IV, pectoral 1 Hz, head 30 deg{} (best of {})",
            if a.defaults {
                ""
            } else {
                ", dt 1 ms, 60 s simulated"
            },
            a.repeat
        );
        if !rows.is_empty() {
            outln!(
                "{:<10} {:>8} {:>12} {:>16} {:>12}",
                "integrator",
                "steps",
                "seconds",
                "steps_per_second",
                "us_per_step"
            );
        }
        for r in &rows {
            outln!(
                "{:<10} {:>8} {:>12.4} {:>16.0} {:>12.3}",
                r.integrator,
                r.steps,
                r.seconds,
                r.steps_per_second,
                r.us_per_step
            );
        }
        if let Some(d) = &default_row {
            outln!(
                "the defaults ({}): {:.4} s for {:.1} s simulated at a {:.2} ms step, {} steps in the last run, estimated error {}",
                d.setting,
                d.seconds,
                d.duration_s,
                d.step_s * 1e3,
                d.steps,
                d.estimated_error
                    .map_or_else(|| "none".to_string(), |e| format!("{e:.1e}"))
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
