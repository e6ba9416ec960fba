//! Closed-loop commands: `simulate --heading-deg` and `track`.

use std::path::Path;
use std::process::ExitCode;

use anyhow::bail;
use tursiops::Simulation;
use tursiops::control::{HeadingGains, WaypointController, WaypointStatus};
use tursiops::spec::{HEADING_BAND_DEG as BAND_DEG, HeadingSummary};

use crate::args::{OutArgs, TrackArgs};
use crate::case::single;
use crate::case::{Case, case};
use crate::csv::csv_sink;
use crate::output::check_output;

/// `--record` names columns of the `--out` file: refused without one.
pub fn record_needs_out(output: &OutArgs) -> anyhow::Result<()> {
    if output.record.0 != tursiops::Record::default() && output.out.is_none() {
        bail!("--record: the columns go into the --out CSV; give --out FILE.csv");
    }
    Ok(())
}

/// What both closed-loop commands set up: the control rate checked, the output file
/// checked before the run, and the case's simulation at that rate recording what
/// `--record` asks for. Also returns the files the run reads.
fn controlled<'c>(
    case: &'c Case,
    output: &OutArgs,
    control_rate_hz: f64,
) -> anyhow::Result<(Simulation, Vec<&'c Path>)> {
    record_needs_out(output)?;
    let inputs: Vec<&Path> = case.files.iter().map(|p| p.as_path()).collect();
    if let Some(out) = &output.out {
        check_output("--out", out, &inputs)?;
    }
    let sim = case.controlled_simulation(control_rate_hz, output.record.0)?;
    Ok((sim, inputs))
}

/// A controller steers with the head and the pectoral fins itself: a pattern or head
/// offset it would ignore is refused (`what` names the flag that closes the loop).
fn no_pattern(case: &Case, what: &str) -> anyhow::Result<()> {
    if let Some(reason) = case.ignored_by_controller() {
        bail!("{what}: {reason}; leave out --pattern and --head-deg");
    }
    Ok(())
}

/// The text output of `simulate --heading-deg`.
pub fn print_heading(rec: &HeadingSummary) -> std::io::Result<()> {
    outln!(
        "heading control to {:.2} deg, model {}, integrator {}",
        rec.heading_target_deg,
        rec.model,
        rec.integrator
    );
    outln!(
        "  heading error       {:.2} deg at the end",
        rec.heading_error_deg
    );
    match rec.settling_time_s {
        Some(s) => outln!(
            "  settling            {s:.2} s into {BAND_DEG} deg, overshoot {:.2} deg",
            rec.overshoot_deg
        ),
        None => outln!(
            "  settling            NOT within {BAND_DEG} deg at the end, overshoot {:.2} deg",
            rec.overshoot_deg
        ),
    }
    outln!("  clipped commands    {}", rec.clipped_commands);
    outln!(
        "  control             {} Hz, fin stroke {:.3} Hz",
        crate::output::num(rec.control_rate_hz),
        rec.pectoral_frequency_hz
    );
    outln!("  speed               {:.4} m/s", rec.speed_m_s);
    outln!(
        "  kinetic energy      {:.4} J -> {:.4} J",
        rec.kinetic_energy_start_j,
        rec.kinetic_energy_end_j
    );
    Ok(())
}

#[derive(serde::Serialize)]
struct TrackRecord {
    waypoints_reached: usize,
    waypoints_total: usize,
    /// When the last waypoint was reached, or the duration when it was not, s.
    time_s: f64,
    max_cross_track_m: f64,
    /// Path length over time, m/s.
    mean_speed_m_s: f64,
    /// The path's extent in x and y, m.
    extent_m: [f64; 2],
    clipped_commands: u64,
    model: String,
    integrator: String,
    control_rate_hz: f64,
}

/// `tursiops track`: waypoint following until the course is done or the duration ends.
pub fn track(a: TrackArgs) -> anyhow::Result<ExitCode> {
    let (base, lists) = case(&a.gait)?;
    let (f, h) = single(&lists)?;
    let case = base.with(f, h);
    let (acceptance, lookahead) = (a.acceptance_m, a.lookahead_m);
    no_pattern(&case, "track")?;
    let (sim, inputs) = controlled(&case, &a.output, a.control_rate_hz)?;
    let mut controller = WaypointController::new(
        sim.robot(),
        &a.waypoints.0,
        acceptance,
        lookahead,
        HeadingGains::default(),
    )
    .map_err(|e| match e {
        // The library's keys, named as the flags that set them.
        tursiops::gait::GaitError::InvalidValue { key, value, reason }
            if key == "acceptance_m" || key == "lookahead_m" =>
        {
            anyhow::anyhow!("--{} {value}: {reason}", key.replace('_', "-"))
        }
        e => anyhow::Error::new(e).context("--waypoints"),
    })?
    .steered_by(case.heading_controller(0.0)?);
    // The course in the CSV's head, for `plot --trajectory` to draw.
    let course: Vec<String> = a
        .waypoints
        .0
        .iter()
        .map(|w| format!("{},{}", w[0], w[1]))
        .collect();
    let meta = format!(" waypoints={}", course.join(";"));
    let mut follow = |run: &mut tursiops::Stepper<'_>| -> Result<(), tursiops::Error> {
        while !run.is_finished() && !controller.is_done() {
            run.control(&mut controller)?;
            run.step()?;
        }
        Ok(())
    };
    let (run_time_s, clipped, trajectory) = match &a.output.out {
        Some(out) => crate::csv::streamed(out, &inputs, |w| {
            let mut run = sim.start()?;
            run.stream(csv_sink(w, &case, run.period_s(), &meta, a.output.record.0))?;
            follow(&mut run)?;
            Ok((run.time_s(), run.clipped().total(), run.into_trajectory()?))
        })?,
        None => {
            let mut run = sim.start()?;
            follow(&mut run)?;
            (run.time_s(), run.clipped().total(), run.into_trajectory()?)
        }
    };
    let status: WaypointStatus = controller.status();
    let time_s = status.finished_at_s.unwrap_or(run_time_s);
    let t = &trajectory;
    let mut length = 0.0;
    for i in 1..t.len() {
        length += (t.x_m[i] - t.x_m[i - 1]).hypot(t.y_m[i] - t.y_m[i - 1]);
    }
    let extent = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(*x), hi.max(*x))
            });
        hi - lo
    };
    let elapsed = t.t_s.last().copied().unwrap_or(0.0);
    let rec = TrackRecord {
        waypoints_reached: status.reached,
        waypoints_total: status.total,
        time_s,
        max_cross_track_m: status.max_cross_track_m,
        mean_speed_m_s: if elapsed > 0.0 { length / elapsed } else { 0.0 },
        extent_m: [extent(&t.x_m), extent(&t.y_m)],
        clipped_commands: clipped,
        model: case.model.name.clone(),
        integrator: case.integrator.name().to_string(),
        control_rate_hz: a.control_rate_hz,
    };
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rec)?);
    } else {
        outln!(
            "waypoints           {} of {} reached{}",
            rec.waypoints_reached,
            rec.waypoints_total,
            match status.finished_at_s {
                Some(t) => format!(" at {t:.2} s"),
                None => format!(" (not all in {:.1} s)", case.spec.duration_s),
            }
        );
        outln!("  max cross-track   {:.3} m", rec.max_cross_track_m);
        outln!("  mean speed        {:.4} m/s", rec.mean_speed_m_s);
        outln!(
            "  extent            {:.2} m x {:.2} m",
            rec.extent_m[0],
            rec.extent_m[1]
        );
        outln!("  clipped commands  {}", rec.clipped_commands);
    }
    Ok(if controller.is_done() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
