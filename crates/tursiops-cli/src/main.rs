//! The `tursiops` command-line tool. See `tursiops --help` and the README.

mod analyze;
mod args;
mod calibrate;
mod case;
mod commands;
mod forces;
mod output;
mod plot;
mod validate;
mod values;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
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
            let text = e.render().to_string();
            let line = text
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("invalid arguments");
            let line = line.trim_start_matches("error: ");
            // A value outside a fixed vocabulary: the vocabulary, on the same line.
            let valid = match e.get(clap::error::ContextKind::ValidValue) {
                Some(clap::error::ContextValue::Strings(v)) if !v.is_empty() => {
                    format!("; possible values: {}", v.join(", "))
                }
                _ => String::new(),
            };
            eprintln!("tursiops: error: {line}{valid}");
            return ExitCode::from(2);
        }
    };
    match commands::run(cli) {
        Ok(code) => code,
        Err(e) => {
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("tursiops: error: {msg}");
            ExitCode::from(2)
        }
    }
}
