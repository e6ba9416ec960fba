//! The `tursiops` command-line tool. See `tursiops --help` and the README.

fn main() -> std::process::ExitCode {
    tursiops_cli::main()
}
