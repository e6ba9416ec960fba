//! The `tursiops` command-line tool, as a library: [`main`] is the binary's whole body
//! (see `tursiops --help` and the README). It parses flags into the library's
//! [`SimulationSpec`](tursiops::spec::SimulationSpec) and writes the results; the
//! simulations, their checks and their records are the library's.

/// `println!` that returns the write's error instead of panicking: a closed reader
/// (`tursiops simulate --json | head -c0`) ends the command, and `main` exits quietly with
/// status 0 on the broken pipe, as command-line tools do.
macro_rules! outln {
    () => {{
        use std::io::Write as _;
        writeln!(std::io::stdout())?;
    }};
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)?;
    }};
}

mod analyze;
mod args;
mod bench;
mod calibrate;
mod case;
mod commands;
mod compare;
mod control;
mod csv;
mod forces;
#[cfg(test)]
mod fuzz;
mod output;
mod plot;
mod robot;
mod simulate;
mod stability;
mod sweep;
mod validate;
mod values;
mod work_precision;

use std::process::ExitCode;

use clap::Parser;

/// The `tursiops` binary: parses the process's arguments, runs the subcommand, prints
/// a failure as one `tursiops: error: ...` line on stderr, and returns the exit status
/// (0 done, 1 a check that did not pass, 2 bad input or a failed run).
#[must_use]
pub fn main() -> ExitCode {
    let cli = match args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            eprintln!("tursiops: error: {}", clap_message(&e));
            return ExitCode::from(2);
        }
    };
    match commands::run(cli) {
        Ok(code) => code,
        // The reader went away (`| head`): nothing more to say, and not a failure.
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("tursiops: error: {}", one_line(&e));
            ExitCode::from(2)
        }
    }
}

/// A clap error as the one line the binary prints after `tursiops: error: `: the first
/// line of clap's message, the missing arguments when some are, and, for a value outside
/// a fixed vocabulary, the vocabulary.
fn clap_message(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let line = text
        .lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("invalid arguments");
    let line = line.trim_start_matches("error: ");
    // Missing arguments (clap lists them on the lines after): named on the same line.
    let missing = match (e.kind(), e.get(clap::error::ContextKind::InvalidArg)) {
        (
            clap::error::ErrorKind::MissingRequiredArgument,
            Some(clap::error::ContextValue::Strings(v)),
        ) if !v.is_empty() => format!(" {}", v.join(", ")),
        _ => String::new(),
    };
    // A value outside a fixed vocabulary: the vocabulary, on the same line.
    let valid = match e.get(clap::error::ContextKind::ValidValue) {
        Some(clap::error::ContextValue::Strings(v)) if !v.is_empty() => {
            format!("; possible values: {}", v.join(", "))
        }
        _ => String::new(),
    };
    tursiops::robot::shown_text(&format!("{line}{missing}{valid}"))
}

/// An error and its causes on one line.
fn one_line(e: &anyhow::Error) -> String {
    // The chain as `{e:#}` joins it, less each cause whose text a message before it
    // already carries (an error that quotes its source would say it twice).
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    // One line, and no control character from a file's text reaching the terminal.
    tursiops::robot::shown_text(&out.replace('\n', " "))
}
