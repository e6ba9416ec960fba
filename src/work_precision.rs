//! Work-precision measurements of the integrators, as the ODE-solver community draws them
//! (Hairer and Wanner, *Solving Ordinary Differential Equations I*, sec. II.10; the
//! SciML benchmarks): for each integrator a ladder of step sizes (fixed-step methods) or
//! tolerances (adaptive ones), and for each rung the error against a reference solution
//! and the cost.
//!
//! The reference is the same simulation integrated by Dormand-Prince at a tolerance far
//! below every rung ([`REFERENCE_RTOL`]). Errors are measured on what users read: the
//! final position and heading, and the steady yaw rate of the turning metrics.
//!
//! ```
//! use tursiops::work_precision::{Ladder, WorkPrecision};
//! use tursiops::{GaitParams, Pattern, Simulation};
//! let make = || {
//!     Ok(Simulation::dolphin()?
//!         .gait(GaitParams { pattern: Pattern::HeadOffset, head_offset_rad: 0.5, ..GaitParams::default() })
//!         .duration_s(10.0))
//! };
//! let wp = WorkPrecision::new(&make)?;
//! let rows = wp.ladder(&Ladder::rk4(&[0.02, 0.01, 0.005]))?;
//! assert!(rows[2].position_error_m < rows[0].position_error_m);
//! let order = tursiops::work_precision::observed_order(&rows).expect("three rungs");
//! assert!(order > 3.0, "RK4's observed order {order}");
//! # Ok::<(), tursiops::Error>(())
//! ```

use std::time::Instant;

use tursiops_dynamics::IntegratorKind;

use crate::error::Error;
use crate::simulation::SimulationResult;
use crate::{GaitParams, Pattern, Simulation};

/// Relative tolerance of the reference solution (absolute: 1e-2 times it).
pub const REFERENCE_RTOL: f64 = 1e-12;

/// Output interval of every rung, s: each records its path at the same instants (the
/// fixed-step rungs at the multiple of their step nearest to it).
pub const OUTPUT_INTERVAL_S: f64 = 0.2;

/// What a rung sets: a fixed step or a tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setting {
    /// Fixed step, s.
    Step(f64),
    /// Relative tolerance of an adaptive method (absolute: 1e-2 times it).
    Tolerance(f64),
}

/// The gait of the standard case that `tursiops bench` times and the work-precision
/// diagram measures: Pattern IV to the left, pectoral fins at 1 Hz, head at 30 deg, the
/// default model's amplitudes. A user's rows join the command's diagram only when they
/// were measured on this same case.
#[must_use]
pub fn standard_gait() -> GaitParams {
    GaitParams {
        pattern: Pattern::HeadAndFins,
        pectoral_frequency_hz: 1.0,
        head_offset_rad: 30f64.to_radians(),
        ..GaitParams::default()
    }
}

/// One rung of a ladder: the settings and what they cost and missed.
#[derive(Clone, Debug, PartialEq)]
pub struct Rung {
    /// Integrator name.
    pub integrator: String,
    /// Step or tolerance.
    pub setting: Setting,
    /// Steps taken (accepted ones for adaptive methods).
    pub steps: usize,
    /// Evaluations of the equations of motion (force model included).
    pub evaluations: u64,
    /// Wall time of the run, s (the fastest of the repeats).
    pub seconds: f64,
    /// Distance between the final position and the reference's, m.
    pub position_error_m: f64,
    /// Difference of the final heading from the reference's, rad (absolute, wrapped).
    pub heading_error_rad: f64,
    /// Relative error of the steady yaw rate.
    pub yaw_rate_rel_error: f64,
}

/// A ladder: one built-in integrator at several settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Ladder {
    /// Name shown in results.
    pub name: String,
    /// The integrator (its `dt` or `rtol` is set by each rung).
    pub kind: IntegratorKind,
    /// The rungs, coarse to fine.
    pub settings: Vec<Setting>,
}

impl Ladder {
    /// Classical RK4 at these steps.
    #[must_use]
    pub fn rk4(steps: &[f64]) -> Ladder {
        Ladder::fixed(IntegratorKind::Rk4.name(), IntegratorKind::Rk4, steps)
    }

    /// Semi-implicit Euler at these steps.
    #[must_use]
    pub fn euler(steps: &[f64]) -> Ladder {
        Ladder::fixed(IntegratorKind::Euler.name(), IntegratorKind::Euler, steps)
    }

    /// The rapier multibody backend at these steps (needs the `rapier` feature).
    #[must_use]
    pub fn rapier(steps: &[f64]) -> Ladder {
        Ladder::fixed(IntegratorKind::Rapier.name(), IntegratorKind::Rapier, steps)
    }

    /// Dormand-Prince at these relative tolerances.
    #[must_use]
    pub fn dopri5(rtols: &[f64]) -> Ladder {
        Ladder {
            name: IntegratorKind::DOPRI5.name().into(),
            kind: IntegratorKind::Dopri5 {
                rtol: 1e-6,
                atol: 1e-8,
            },
            settings: rtols.iter().map(|&r| Setting::Tolerance(r)).collect(),
        }
    }

    fn fixed(name: &str, kind: IntegratorKind, steps: &[f64]) -> Ladder {
        Ladder {
            name: name.into(),
            kind,
            settings: steps.iter().map(|&s| Setting::Step(s)).collect(),
        }
    }
}

/// The reference solution and the simulation it belongs to.
pub struct WorkPrecision<'m> {
    make: &'m dyn Fn() -> Result<Simulation, Error>,
    reference: SimulationResult,
    /// Wall time of the reference run, s.
    pub reference_seconds: f64,
    /// How the reference was computed, for reports.
    pub reference_method: String,
    /// Wall-time repeats per rung (the fastest counts); default 1.
    pub repeats: usize,
}

impl<'m> WorkPrecision<'m> {
    /// Computes the reference of the simulation `make` builds (called once per rung, so
    /// that every rung starts from the same settings).
    pub fn new(make: &'m dyn Fn() -> Result<Simulation, Error>) -> Result<Self, Error> {
        let sim = make()?;
        let every = record_every(OUTPUT_INTERVAL_S, sim.step_s());
        let sim = sim
            .integrator(IntegratorKind::Dopri5 {
                rtol: REFERENCE_RTOL,
                atol: 1e-2 * REFERENCE_RTOL,
            })
            .record_every(every);
        let t0 = Instant::now();
        let reference = sim.run()?;
        Ok(WorkPrecision {
            make,
            reference_seconds: t0.elapsed().as_secs_f64(),
            reference_method: format!(
                "dopri5 at rtol {REFERENCE_RTOL:e}, atol {:e} ({} steps)",
                1e-2 * REFERENCE_RTOL,
                reference.steps
            ),
            reference,
            repeats: 1,
        })
    }

    /// The reference run.
    #[must_use]
    pub fn reference(&self) -> &SimulationResult {
        &self.reference
    }

    /// Runs every rung of `ladder`.
    pub fn ladder(&self, ladder: &Ladder) -> Result<Vec<Rung>, Error> {
        ladder
            .settings
            .iter()
            .map(|&setting| {
                let base = (self.make)()?;
                let sim = match (ladder.kind, setting) {
                    (IntegratorKind::Dopri5 { .. }, Setting::Tolerance(rtol)) => {
                        let every = record_every(OUTPUT_INTERVAL_S, base.step_s());
                        base.integrator(IntegratorKind::Dopri5 {
                            rtol,
                            atol: 1e-2 * rtol,
                        })
                        .record_every(every)
                    }
                    (IntegratorKind::Dopri5 { .. }, Setting::Step(_))
                    | (_, Setting::Tolerance(_)) => {
                        return Err(Error::InvalidValue {
                            key: format!("{} ladder", ladder.name),
                            value: format!("{setting:?}"),
                            reason: "fixed-step methods take steps, adaptive ones tolerances"
                                .into(),
                        });
                    }
                    (kind, Setting::Step(dt)) => base
                        .integrator(kind)
                        .dt_s(dt)
                        .record_every(record_every(OUTPUT_INTERVAL_S, dt)),
                };
                self.timed(&ladder.name, setting, &mut |s| s.run(), &sim)
            })
            .collect()
    }

    /// Runs a ladder of fixed steps of a user's integrator: `run` integrates the
    /// simulation it is given, typically `|sim| sim.run_with(&mut MyIntegrator)` (see
    /// [`Simulation::run_with`]).
    pub fn custom_ladder(
        &self,
        name: &str,
        steps: &[f64],
        run: &mut dyn FnMut(&Simulation) -> Result<SimulationResult, Error>,
    ) -> Result<Vec<Rung>, Error> {
        steps
            .iter()
            .map(|&dt| {
                let sim = (self.make)()?
                    .dt_s(dt)
                    .record_every(record_every(OUTPUT_INTERVAL_S, dt));
                self.timed(name, Setting::Step(dt), run, &sim)
            })
            .collect()
    }

    fn timed(
        &self,
        name: &str,
        setting: Setting,
        run: &mut dyn FnMut(&Simulation) -> Result<SimulationResult, Error>,
        sim: &Simulation,
    ) -> Result<Rung, Error> {
        let t0 = Instant::now();
        let mut r = run(sim)?;
        let mut best = t0.elapsed().as_secs_f64();
        for _ in 1..self.repeats {
            let t0 = Instant::now();
            r = run(sim)?;
            best = best.min(t0.elapsed().as_secs_f64());
        }
        Ok(self.rung(name, setting, &r, best))
    }

    /// The errors and cost of one finished run against the reference.
    #[must_use]
    pub fn rung(&self, name: &str, setting: Setting, r: &SimulationResult, seconds: f64) -> Rung {
        let (a, b) = (&r.final_state, &self.reference.final_state);
        let position_error_m = (a.position() - b.position()).norm();
        let d = a.yaw() - b.yaw();
        let heading_error_rad = (d.sin()).atan2(d.cos()).abs();
        let yr = self.reference.metrics.yaw_rate_rad_s;
        let yaw_rate_rel_error =
            (r.metrics.yaw_rate_rad_s - yr).abs() / yr.abs().max(f64::MIN_POSITIVE);
        Rung {
            integrator: name.into(),
            setting,
            steps: r.steps,
            evaluations: r.evaluations,
            seconds,
            position_error_m,
            heading_error_rad,
            yaw_rate_rel_error,
        }
    }
}

impl WorkPrecision<'_> {
    /// One rung as a line of JSON, the row format of `tursiops bench --work-precision
    /// --json` plus the reference's final position, `reference_final_position_m`, by which
    /// `tursiops bench --work-precision --add-rows FILE` checks that the rows were measured
    /// on its own case before it draws them beside its ladders. Non-finite numbers are
    /// written as `null`.
    ///
    /// ```no_run
    /// # fn main() -> Result<(), tursiops::Error> {
    /// use tursiops::work_precision::WorkPrecision;
    /// use tursiops::Simulation;
    /// let make = || Simulation::dolphin().map(|s| s.duration_s(10.0));
    /// let wp = WorkPrecision::new(&make)?;
    /// let rungs = wp.custom_ladder("my-rk4", &[0.02, 0.01], &mut |sim| sim.run())?;
    /// for r in &rungs {
    ///     println!("{}", wp.json_line(r));
    /// }
    /// # Ok(())
    /// # }
    /// ```
    #[must_use]
    pub fn json_line(&self, rung: &Rung) -> String {
        let num = |v: f64| {
            if v.is_finite() {
                format!("{v:?}")
            } else {
                "null".to_string()
            }
        };
        let mut name = String::with_capacity(rung.integrator.len());
        for c in rung.integrator.chars() {
            match c {
                '"' | '\\' => {
                    name.push('\\');
                    name.push(c);
                }
                c if (c as u32) < 0x20 => name.push_str(&format!("\\u{:04x}", c as u32)),
                c => name.push(c),
            }
        }
        let setting = match rung.setting {
            Setting::Step(dt) => format!("\"dt_s\":{}", num(dt)),
            Setting::Tolerance(t) => format!("\"rtol\":{}", num(t)),
        };
        let p = self.reference.final_state.position();
        format!(
            "{{\"integrator\":\"{name}\",{setting},\"steps\":{},\"evaluations\":{},\"seconds\":{},\"position_error_m\":{},\"heading_error_rad\":{},\"yaw_rate_rel_error\":{},\"reference_final_position_m\":[{},{},{}]}}",
            rung.steps,
            rung.evaluations,
            num(rung.seconds),
            num(rung.position_error_m),
            num(rung.heading_error_rad),
            num(rung.yaw_rate_rel_error),
            num(p.x),
            num(p.y),
            num(p.z),
        )
    }
}

/// Steps between records so that a run of step `dt_s` records every `interval_s`.
fn record_every(interval_s: f64, dt_s: f64) -> usize {
    let n = (interval_s / dt_s).round();
    if n >= 1.0 { n as usize } else { 1 }
}

/// The observed order of convergence of a fixed-step ladder: the least-squares slope of
/// log(position error) against log(step) over the rungs whose error stands clear of the
/// reference's own (above 1e-9 m). `None` with fewer than two such rungs.
#[must_use]
pub fn observed_order(rungs: &[Rung]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = rungs
        .iter()
        .filter_map(|r| match r.setting {
            Setting::Step(dt) if r.position_error_m > 1e-9 && r.position_error_m.is_finite() => {
                Some((dt.ln(), r.position_error_m.ln()))
            }
            _ => None,
        })
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}
