//! The command line's simulations, run from another program.
//!
//! A case is given as the arguments of `tursiops simulate` (without the subcommand) and
//! goes through the same parser and checks, so another front end (the Python package
//! `tursiops`) accepts exactly what the command line accepts, refuses what it refuses
//! with the same one-line message, and returns the same JSON record, bit for bit.
//!
//! ```
//! let case = tursiops_cli::embed::SimulateCase::parse(["--pattern", "III", "--head-deg", "20", "--duration", "20"])?;
//! let run = case.run()?;
//! let record: serde_json::Value = serde_json::from_str(&run.json).unwrap();
//! assert!(record["yaw_rate_rad_s"].as_f64().unwrap() > 0.0); // head to the left, turning left
//! assert!(tursiops_cli::embed::SimulateCase::parse(["--duration", "-1"]).is_err());
//! # Ok::<(), tursiops_cli::embed::Error>(())
//! ```

use clap::{CommandFactory, Parser};

use crate::args::SimulateArgs;
use crate::case::Case;
use crate::commands::{run_simulate, simulate_case};

/// Why a case did not run: its one-line message, as `tursiops` prints it after
/// `tursiops: error: `.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// What went wrong.
    pub kind: ErrorKind,
    /// The message, one line.
    pub message: String,
}

/// Whether the input was refused or the run failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// An argument, file or combination the command line refuses before running.
    Input,
    /// The simulation failed (it diverged, or its path was too short for the metrics).
    Run,
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

impl Error {
    fn input(e: &anyhow::Error) -> Error {
        Error {
            kind: ErrorKind::Input,
            message: crate::one_line(e),
        }
    }

    fn run(e: &anyhow::Error) -> Error {
        Error {
            kind: ErrorKind::Run,
            message: crate::one_line(e),
        }
    }
}

#[derive(Parser)]
#[command(name = "tursiops simulate", no_binary_name = true)]
struct Embedded {
    #[command(flatten)]
    simulate: SimulateArgs,
}

/// One option of `tursiops simulate`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OptionInfo {
    /// The long flag without its dashes (`head-deg`).
    pub name: String,
    /// Whether it takes a value (`--head-deg 20`) or is a switch (`--six-dof`).
    pub takes_value: bool,
    /// Its one-line help.
    pub help: String,
}

/// The options of `tursiops simulate` that an embedding program may pass: all but the
/// output ones (`--out`, `--json`), whose job is the embedding program's.
#[must_use]
pub fn options() -> Vec<OptionInfo> {
    Embedded::command()
        .get_arguments()
        .filter_map(|a| {
            let name = a.get_long()?.to_string();
            if matches!(name.as_str(), "out" | "json" | "help") {
                return None;
            }
            Some(OptionInfo {
                name,
                takes_value: a.get_action().takes_values(),
                help: a.get_help().map(|h| h.to_string()).unwrap_or_default(),
            })
        })
        .collect()
}

/// A parsed and checked case of `tursiops simulate`.
pub struct SimulateCase {
    args: SimulateArgs,
    case: Case,
}

/// A finished run.
pub struct Run {
    /// The record `tursiops simulate --json` prints for this case (one line).
    pub json: String,
    /// The run: trajectory (with the `--record` columns), metrics and cost.
    pub result: tursiops::SimulationResult,
}

impl SimulateCase {
    /// Parses the arguments of `tursiops simulate` and checks them as the command line
    /// does (files read, values in range, the gait within the robot's limits).
    ///
    /// # Errors
    /// [`ErrorKind::Input`] with the command line's message; `--out` and `--json` are
    /// refused.
    pub fn parse<I, S>(args: I) -> Result<SimulateCase, Error>
    where
        I: IntoIterator<Item = S>,
        S: Into<std::ffi::OsString> + Clone,
    {
        let parsed = Embedded::try_parse_from(args).map_err(|e| Error {
            kind: ErrorKind::Input,
            message: crate::clap_message(&e),
        })?;
        let args = parsed.simulate;
        if args.output.out.is_some() || args.json {
            return Err(Error {
                kind: ErrorKind::Input,
                message: format!(
                    "{}: an embedded run returns its trajectory and record instead",
                    if args.json { "--json" } else { "--out" }
                ),
            });
        }
        let case = simulate_case(&args).map_err(|e| Error::input(&e))?;
        Ok(SimulateCase { args, case })
    }

    /// Runs the case as `tursiops simulate --json` does.
    ///
    /// # Errors
    /// [`ErrorKind::Run`] when the simulation fails.
    pub fn run(&self) -> Result<Run, Error> {
        let s = run_simulate(&self.args, &self.case).map_err(|e| Error::run(&e))?;
        let json = serde_json::to_string(&s.record).map_err(|e| Error::run(&e.into()))?;
        Ok(Run {
            json,
            result: s.result,
        })
    }

    /// The library's simulation of this case, to step with
    /// [`Simulation::start`](tursiops::Simulation::start): the case's settings, the
    /// `--control-rate` and the `--record` columns. `--heading-deg`, a closed loop of
    /// its own, is refused.
    ///
    /// # Errors
    /// [`ErrorKind::Input`] for `--heading-deg`.
    pub fn simulation(&self) -> Result<tursiops::Simulation, Error> {
        if self.args.heading_deg.is_some() {
            return Err(Error {
                kind: ErrorKind::Input,
                message: "--heading-deg: a stepped simulation takes its commands from the caller"
                    .into(),
            });
        }
        self.case
            .controlled_simulation(self.args.control_rate_hz, self.args.output.record.0)
            .map_err(|e| Error::input(&e))
    }

    /// The JSON row `tursiops sweep --json` writes for this case when its run failed
    /// with `error` (the case's settings and the message; one line, no `case` index).
    #[must_use]
    pub fn failure_json(&self, error: &Error) -> String {
        let row = crate::sweep::failure_row(&self.case, &error.message);
        serde_json::to_string(&row).unwrap_or_else(|_| String::from("{}"))
    }

    /// The record `tursiops simulate --json` prints for this case's open-loop settings
    /// and `result` (a stepped run's, say): one line.
    #[must_use]
    pub fn record_json(&self, result: &tursiops::SimulationResult) -> String {
        serde_json::to_string(&self.case.record(result)).unwrap_or_else(|_| String::from("{}"))
    }

    /// The robot's joints, in [`tursiops::robot::JointId`] order.
    #[must_use]
    pub fn robot(&self) -> &tursiops::robot::Robot {
        &self.case.robot
    }
}

/// Runs `cases` on `threads` workers (at least one), each as [`SimulateCase::run`], and
/// hands each outcome to `done` in input order as soon as it and every case before it
/// are finished. Returns the JSON rows in input order: the record of each run, or for
/// one that failed the [`SimulateCase::failure_json`] row; the others go on.
///
/// # Errors
/// Only an error returned by `done`, which stops the workers after their current cases.
pub fn sweep<E>(
    cases: &[SimulateCase],
    threads: usize,
    mut done: impl FnMut(usize, &Result<Run, Error>) -> Result<(), E>,
) -> Result<Vec<String>, E> {
    let mut rows = Vec::with_capacity(cases.len());
    let mut stopped = None;
    let streamed = crate::sweep::stream(
        cases.len(),
        threads.clamp(1, crate::sweep::MAX_THREADS),
        false,
        |i| cases[i].run(),
        |i, r: Result<Run, Error>| {
            if let Err(e) = done(i, &r) {
                stopped = Some(e);
                anyhow::bail!("stopped");
            }
            rows.push(match &r {
                Ok(run) => run.json.clone(),
                Err(e) => cases[i].failure_json(e),
            });
            Ok(())
        },
    );
    match (streamed, stopped) {
        (_, Some(e)) => Err(e),
        _ => Ok(rows),
    }
}
