//! `tursiops simulate`: one case, open loop or under the heading controller.

use std::path::Path;
use std::process::ExitCode;

use tursiops::control::{Controller, HeadingController};
use tursiops::spec::Summary;
use tursiops::{Simulation, SimulationResult};

use crate::args::SimulateArgs;
use crate::case::{Case, case_of, single};
use crate::output::{RunRecord, check_output};

/// The single case `simulate` runs, every flag checked (the `--out` file aside).
pub fn simulate_case(a: &SimulateArgs) -> anyhow::Result<Case> {
    // The one case in the spec: its fin frequency and head offset, the heading it turns
    // to and the control rate (checked whether or not a heading uses it).
    let mut spec = a.gait.spec();
    if let Some([f]) = a.gait.freq.as_deref() {
        spec.gait.pectoral_frequency_hz = Some(*f);
    }
    if let Some([h]) = a.gait.head_deg.as_deref() {
        spec.gait.head_offset_deg = Some(*h);
    }
    spec.heading_deg = a.heading_deg;
    spec.control_rate_hz = a.control_rate_hz;
    let (base, lists) = case_of(&a.gait, spec)?;
    let (f, h) = single(&lists)?;
    let case = base.with(f, h);
    if a.heading_deg.is_some() {
        return Ok(case);
    }
    // A setting the pattern does not use, given on the command line: said, not silently
    // dropped (the run is the same without it).
    let pattern = case.gait.params.pattern;
    if a.gait.head_deg.is_some() && h != 0.0 && !pattern.uses_head() {
        eprintln!(
            "tursiops: warning: --head-deg {}: pattern {pattern} holds the head straight (Patterns III and IV offset it)",
            crate::output::num(h)
        );
    }
    if a.gait.freq.is_some() && !pattern.uses_fins() {
        eprintln!(
            "tursiops: warning: --freq {}: pattern {pattern} does not move the pectoral fins (Patterns I, II and IV do)",
            crate::output::num(f)
        );
    }
    Ok(case)
}

/// What drives a `simulate` run: the simulation, and the heading controller when
/// `--heading-deg` closes the loop.
struct Plan {
    sim: Simulation,
    heading: Option<(f64, HeadingController)>,
    /// The open loop's controller, which commands nothing.
    open: (),
}

impl Plan {
    fn new(a: &SimulateArgs, case: &Case) -> anyhow::Result<Plan> {
        let heading = match case.spec.heading_deg {
            Some(deg) => Some((deg, case.heading_controller(deg.to_radians())?)),
            None => None,
        };
        Ok(Plan {
            sim: case.simulation()?.record(a.output.record.0),
            heading,
            open: (),
        })
    }

    /// The simulation and what controls it.
    fn parts(&mut self) -> (&Simulation, &mut dyn Controller) {
        let controller: &mut dyn Controller = match &mut self.heading {
            Some((_, c)) => c,
            None => &mut self.open,
        };
        (&self.sim, controller)
    }

    fn simulated(&self, case: &Case, result: &SimulationResult) -> Summary {
        match self.heading {
            Some((deg, _)) => Summary::Heading(case.heading_summary(deg, result)),
            None => Summary::Open(case.record(result)),
        }
    }
}

/// Runs a case of [`simulate_case`], recording the `--record` columns.
pub fn run_simulate(a: &SimulateArgs, case: &Case) -> anyhow::Result<Summary> {
    let mut plan = Plan::new(a, case)?;
    let result = if plan.heading.is_some() {
        let (sim, controller) = plan.parts();
        sim.run_controlled(controller)?
    } else {
        // The open loop: the step the tolerance allows, stopped once settled (unless
        // --dt, --full-duration).
        plan.sim.run()?
    };
    Ok(plan.simulated(case, &result))
}

pub fn simulate(a: SimulateArgs) -> anyhow::Result<ExitCode> {
    let case = simulate_case(&a)?;
    crate::control::record_needs_out(&a.output)?;
    let inputs: Vec<&Path> = case.files.iter().map(|p| p.as_path()).collect();
    let s = match &a.output.out {
        Some(out) => {
            check_output("--out", out, &inputs)?;
            let mut plan = Plan::new(&a, &case)?;
            let (sim, controller) = plan.parts();
            let result = crate::csv::streamed(out, &inputs, |w| {
                let mut run = sim.start()?;
                run.stream(crate::csv::csv_sink(
                    w,
                    &case,
                    run.period_s(),
                    "",
                    a.output.record.0,
                ))?;
                run.run(controller)?;
                run.finish()
            })?;
            plan.simulated(&case, &result)
        }
        None => run_simulate(&a, &case)?,
    };
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(ExitCode::SUCCESS);
    }
    match &s {
        Summary::Open(rec) => {
            print_record(rec)?;
            if !rec.settled {
                eprintln!(
                    "tursiops: warning: the yaw rate did not settle; metrics are of the last half of the run"
                );
            }
        }
        Summary::Heading(rec) => crate::control::print_heading(rec)?,
    }
    Ok(ExitCode::SUCCESS)
}

pub fn print_record(r: &RunRecord) -> std::io::Result<()> {
    let radius = r.radius_m.map_or("inf (straight)".to_string(), |v| {
        format!("{v:.4} m ({:.3} BL)", r.radius_bl.unwrap_or(f64::NAN))
    });
    outln!(
        "pattern {} ({}), model {}, integrator {}",
        r.pattern,
        r.direction,
        r.model,
        r.integrator
    );
    outln!("  pectoral frequency  {:.3} Hz", r.pectoral_frequency_hz);
    outln!("  head offset         {:.2} deg", r.head_offset_deg);
    outln!("  yaw rate            {:.4} rad/s", r.yaw_rate_rad_s);
    outln!("  turning radius      {radius}");
    outln!("  speed               {:.4} m/s", r.speed_m_s);
    outln!("  surge               {:.4} m/s", r.surge_m_s);
    if let Some(t) = r.time_to_90_deg_s {
        outln!("  time to 90 deg      {t:.2} s");
    }
    if let Some(d) = r.tactical_diameter_m {
        outln!("  tactical diameter   {d:.4} m");
    }
    outln!(
        "  settled             {} (transient {:.1} s, {} cycles of {:.3} s averaged)",
        if r.settled { "yes" } else { "NO" },
        r.transient_s,
        r.cycles,
        r.period_s
    );
    outln!(
        "  kinetic energy      {:.4} J -> {:.4} J",
        r.kinetic_energy_start_j,
        r.kinetic_energy_end_j
    );
    Ok(())
}
