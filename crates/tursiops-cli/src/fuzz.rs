//! Fuzzing of the command line's own readers with proptest: the analyze CSV reader, the
//! `--cases` reader and the comma-list flags must parse or fail with an error, never
//! panic. Each target runs the fuzz budget of `tests/support/mutation.rs` (4096 cases in
//! CI); a longer run: `TURSIOPS_FUZZ_CASES=100000 cargo test --release -p tursiops-cli fuzz`.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;

use clap::Parser;
use proptest::prelude::*;

#[path = "../../../tests/support/mutation.rs"]
mod mutation;
use mutation::{apply, mutation};

const TRAJECTORY: &str = "# tursiops simulate: pattern=III\n# period_s=1 body_length_m=1.011\nt_s,x_m,y_m,yaw_rad\n0,0,0,0\n0.5,0.1,0.01,0.05\n1,0.2,0.03,0.1\n1.5,0.3,0.06,0.15\n2,0.39,0.1,0.2\n2.5,0.48,0.15,0.25\n3,0.57,0.21,0.3\n";
const TOML_CASES: &str = "[[case]]\npectoral_frequency_hz = 0.5\nhead_offset_deg = 10\n[[case]]\npattern = \"III\"\ndirection = \"right\"\n";
const CASES: &str =
    "# cases\npectoral_frequency_hz,head_offset_deg,pattern\n0.5,10,IV\n1.0,-20,IV\n1.5,30,III\n";

fn analyze(text: &str) {
    if let Ok(rec) = crate::analyze::parse_csv(text, Path::new("t.csv")) {
        let _ = crate::analyze::metrics_of(&rec, Path::new("t.csv"), None, None);
        let _ = crate::analyze::metrics_of(&rec, Path::new("t.csv"), Some(0.5), Some(1.0));
    }
}

/// A list flag's value on the real parser, and, where it parses, the case built from it.
fn list_flag(flag: &str, value: &str) {
    let args = ["tursiops", "sweep", "--duration", "1", flag, value];
    if let Ok(cli) = crate::args::Cli::try_parse_from(args)
        && let crate::args::Command::Sweep(a) = cli.command
    {
        let _ = crate::case::case(&a.gait);
    }
}

proptest! {
    #![proptest_config(mutation::fuzz_config())]

    #[test]
    fn analyze_reader_never_panics_on_mutated_csv(m in prop::collection::vec(mutation(), 1..5)) {
        analyze(&apply(TRAJECTORY, &m));
    }

    #[test]
    fn analyze_reader_never_panics_on_arbitrary_text(text in "\\PC{0,300}") {
        analyze(&text);
    }

    #[test]
    fn cases_reader_never_panics(m in prop::collection::vec(mutation(), 1..5), toml in any::<bool>()) {
        let (text, path) = if toml {
            (TOML_CASES, "cases.toml")
        } else {
            (CASES, "cases.csv")
        };
        let _ = crate::sweep::parse_cases(&apply(text, &m), Path::new(path), tursiops::GaitParams::default());
    }

    #[test]
    fn list_flags_never_panic(
        which in 0usize..6,
        items in prop::collection::vec(
            prop_oneof![
                Just(String::new()),
                Just("-".to_string()),
                Just("-1e308".to_string()),
                Just("1e-320".to_string()),
                Just("nan".to_string()),
                Just("inf".to_string()),
                Just("caudal=".to_string()),
                Just("=3".to_string()),
                "-?[0-9]{0,3}\\.?[0-9]{0,3}(e-?[0-9]{1,3})?",
                "\\PC{0,6}",
            ],
            0..8,
        ),
    ) {
        let flag = ["--freq", "--head-deg", "--initial-twist", "--tank", "--pattern", "--caudal-bias-deg"][which];
        list_flag(flag, &items.join(","));
    }

    #[test]
    fn forces_lists_never_panic(items in prop::collection::vec("\\PC{0,10}", 0..5), rates in any::<bool>()) {
        let flag = if rates { "--rates" } else { "--joints" };
        let value = items.join(",");
        if let Ok(cli) = crate::args::Cli::try_parse_from(["tursiops", "forces", flag, &value])
            && let crate::args::Command::Forces(a) = cli.command
        {
            let _ = crate::forces::forces(a);
        }
    }
}
