//! The subcommands' dispatcher: one file per subcommand.

use std::process::ExitCode;

use crate::args::{Cli, Command};

pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    crate::output::allow_replacing_read_only(cli.force);
    match cli.command {
        Command::Robot(a) => crate::robot::robot(a),
        Command::Simulate(a) => crate::simulate::simulate(*a),
        Command::Track(a) => crate::control::track(*a),
        Command::Sweep(a) => crate::sweep::sweep(*a),
        Command::Analyze(a) => crate::analyze::analyze(a),
        Command::Plot(a) => crate::plot::plot(*a),
        Command::Forces(a) => crate::forces::forces(a),
        Command::Compare(a) => crate::compare::compare(*a),
        Command::Validate(a) => crate::validate::validate(a),
        Command::Calibrate(a) => crate::calibrate::calibrate(a),
        Command::Stability(a) => crate::stability::stability(*a),
        Command::Bench(a) => crate::bench::bench(a),
    }
}
