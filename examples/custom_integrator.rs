//! A user-written integrator, outside the crates, measured on the same work-precision
//! ladder as the built-in ones: Kutta's 3/8-rule Runge-Kutta method (fourth order; Hairer,
//! Norsett and Wanner, *Solving Ordinary Differential Equations I*, Table II.1.1), against
//! the classical RK4 on the standard turning case, both against the same Dormand-Prince
//! reference.
//!
//! Run with `cargo run --release --example custom_integrator`. With `-- --rows FILE` it
//! also writes the 3/8 rule's rungs as JSON lines, which the command-line tool draws on
//! its own diagram beside the built-in integrators:
//!
//! ```sh
//! cargo run --release --example custom_integrator -- --rows rk38.jsonl
//! tursiops bench --work-precision --add-rows rk38.jsonl --svg work-precision.svg
//! ```

use tursiops::Simulation;
use tursiops::dynamics::{Integrator, OdeSystem, StateVector, finish_step};
use tursiops::work_precision::{Ladder, Rung, WorkPrecision, observed_order, standard_gait};

/// Kutta's 3/8 rule: four stages, weights 1/8, 3/8, 3/8, 1/8.
#[derive(Clone, Copy, Debug, Default)]
pub struct ThreeEighths;

impl Integrator for ThreeEighths {
    fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &mut StateVector, dt: f64) {
        let k1 = sys.derivative(t, y);
        let k2 = sys.derivative(t + dt / 3.0, &(*y + k1 * (dt / 3.0)));
        let k3 = sys.derivative(t + 2.0 * dt / 3.0, &(*y + (k2 - k1 / 3.0) * dt));
        let k4 = sys.derivative(t + dt, &(*y + (k1 - k2 + k3) * dt));
        *y += (k1 + (k2 + k3) * 3.0 + k4) * (dt / 8.0);
        // Unit quaternion and the planar constraint, as every built-in method ends a step.
        finish_step(sys, y);
    }

    fn name(&self) -> &'static str {
        "rk-3/8"
    }
}

/// The standard turning case: Pattern IV, pectoral 1 Hz, head 30 deg.
pub fn standard_case(duration_s: f64) -> Result<Simulation, tursiops::Error> {
    Ok(Simulation::dolphin()?
        .gait(standard_gait())
        .duration_s(duration_s))
}

/// The 3/8 rule's and RK4's ladders on the simulation `make` builds, against one
/// reference.
pub fn ladders(
    make: &dyn Fn() -> Result<Simulation, tursiops::Error>,
    steps: &[f64],
) -> Result<(Vec<Rung>, Vec<Rung>), tursiops::Error> {
    let (custom, rk4, _) = ladders_and_rows(make, steps)?;
    Ok((custom, rk4))
}

/// [`ladders`], and the custom ladder's rungs as JSON lines for `tursiops bench
/// --work-precision --add-rows`.
pub fn ladders_and_rows(
    make: &dyn Fn() -> Result<Simulation, tursiops::Error>,
    steps: &[f64],
) -> Result<(Vec<Rung>, Vec<Rung>, String), tursiops::Error> {
    let wp = WorkPrecision::new(make)?;
    let custom = wp.custom_ladder("rk-3/8", steps, &mut |sim| sim.run_with(&mut ThreeEighths))?;
    let rk4 = wp.ladder(&Ladder::rk4(steps))?;
    let rows: String = custom.iter().map(|r| wp.json_line(r) + "\n").collect();
    Ok((custom, rk4, rows))
}

#[allow(dead_code)] // the test suite includes this file as a module
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rows_path = match args.as_slice() {
        [] => None,
        [flag, path] if flag == "--rows" => Some(path.clone()),
        _ => return Err("usage: custom_integrator [--rows FILE]".into()),
    };
    // The command-line tool's RK4 ladder.
    let steps = [0.04, 0.02, 0.01, 0.005, 0.0025, 0.00125];
    let (custom, rk4, rows) = ladders_and_rows(&|| standard_case(60.0), &steps)?;
    if let Some(path) = rows_path {
        std::fs::write(&path, rows).map_err(|e| format!("{path}: {e}"))?;
        eprintln!("wrote {path}");
    }
    println!(
        "{:<8} {:>8} {:>12} {:>16}",
        "method", "dt_s", "evaluations", "position_err_m"
    );
    for r in custom.iter().chain(&rk4) {
        if let tursiops::work_precision::Setting::Step(dt) = r.setting {
            println!(
                "{:<8} {:>8} {:>12} {:>16.3e}",
                r.integrator, dt, r.evaluations, r.position_error_m
            );
        }
    }
    for (name, rungs) in [("rk-3/8", &custom), ("rk4", &rk4)] {
        match observed_order(rungs) {
            Some(o) => println!("observed order of {name}: {o:.2}"),
            None => println!("observed order of {name}: not measurable"),
        }
    }
    Ok(())
}
