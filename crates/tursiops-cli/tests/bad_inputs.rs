//! Every case of `tests/bad-inputs/` exits 2 with its one-line message.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::path::Path;
use std::process::Command;

#[test]
fn every_bad_input_gets_one_clear_line_and_status_2() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad-inputs");
    let mut dirs: Vec<_> = std::fs::read_dir(&corpus)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    assert!(dirs.len() >= 30, "corpus has {} cases", dirs.len());
    let mut failures = Vec::new();
    for dir in &dirs {
        let name = dir.file_name().unwrap().to_string_lossy().to_string();
        let args: Vec<String> = std::fs::read_to_string(dir.join("args"))
            .unwrap()
            .lines()
            .filter(|l| !l.is_empty())
            .map(|l| l.replace("$DIR", dir.to_str().unwrap()))
            .collect();
        let expected = std::fs::read_to_string(dir.join("expected"))
            .unwrap()
            .trim()
            .to_string();
        let out = Command::new(env!("CARGO_BIN_EXE_tursiops"))
            .args(&args)
            .env("RUST_BACKTRACE", "1")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr).to_string();
        let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
        let ok = out.status.code() == Some(2)
            && lines.len() == 1
            && lines[0].starts_with("tursiops: error: ")
            && lines[0].contains(&expected)
            && !stderr.contains("panicked")
            && !stderr.contains("backtrace");
        if !ok {
            failures.push(format!(
                "{name}: status {:?}, stderr {stderr:?}, expected {expected:?}",
                out.status.code()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        dirs.len(),
        failures.join("\n")
    );
}
