//! `tursiops bench`: steps per second of each integrator on the standard case.

use std::process::ExitCode;

use anyhow::bail;

use crate::args::BenchArgs;
use crate::case::load_model_spec;

/// One row of `tursiops bench`: the fastest of `--repeat` runs of one integrator.
#[derive(Debug, serde::Serialize)]
struct BenchRow {
    integrator: &'static str,
    steps: usize,
    seconds: f64,
    steps_per_second: f64,
    us_per_step: f64,
}

pub fn bench(a: BenchArgs) -> anyhow::Result<ExitCode> {
    use tursiops::Simulation;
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
    let kinds: Vec<IntegratorKind> = match a.integrator {
        None => IntegratorKind::ALL.to_vec(),
        Some(arg) => vec![arg.kind()],
    };
    let gait = tursiops::work_precision::standard_gait();
    let spec = load_model_spec(&a.model)?;
    let mut rows = Vec::new();
    for kind in kinds {
        let name = kind.name();
        // One simulation per integrator, its model built on the simulation's own robot,
        // run `repeat` times (a run does not change it).
        let sim = Simulation::dolphin()?;
        let model = spec.build(sim.robot())?;
        let sim = sim
            .model(Box::new(model))
            .gait(gait)
            .integrator(kind)
            .dt_s(1e-3)
            .duration_s(60.0);
        let mut best = f64::INFINITY;
        let mut steps = 0;
        for _ in 0..a.repeat {
            let t0 = std::time::Instant::now();
            let r = sim.run()?;
            best = best.min(t0.elapsed().as_secs_f64());
            steps = r.steps;
        }
        rows.push(BenchRow {
            integrator: name,
            steps,
            seconds: best,
            steps_per_second: steps as f64 / best,
            us_per_step: best * 1e6 / steps as f64,
        });
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        outln!(
            "standard case: dolphin, Pattern IV, pectoral 1 Hz, head 30 deg, dt 1 ms, 60 s simulated (best of {})",
            a.repeat
        );
        outln!(
            "{:<10} {:>8} {:>12} {:>16} {:>12}",
            "integrator",
            "steps",
            "seconds",
            "steps_per_second",
            "us_per_step"
        );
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
    }
    Ok(ExitCode::SUCCESS)
}
