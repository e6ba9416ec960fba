//! `tursiops calibrate`.

use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;

use anyhow::bail;
use serde_json::json;
use tursiops_calibrate::{Method, Reference, Setup, calibrate as fit, calibrated_model, findings};

use crate::args::{CalibrateArgs, MethodArg};
use crate::output::{finite, write_atomic};

/// The minimiser of `--method` and its name on the command line (for the header of the
/// file `calibrate` writes).
fn method_of(m: MethodArg) -> (Method, &'static str) {
    match m {
        MethodArg::Lm => (Method::LevenbergMarquardt, "lm"),
        MethodArg::NelderMead => (Method::NelderMead, "nelder-mead"),
    }
}

pub fn calibrate(a: CalibrateArgs) -> anyhow::Result<ExitCode> {
    let reference = Reference::load(&a.data)?;
    let (robot, spec) = a.setup.load()?;
    if !(a.duration_s.is_finite() && a.duration_s > 10.0) {
        bail!(
            "--duration {}: must be finite and longer than 10 s",
            a.duration_s
        );
    }
    let mut setup = Setup::new(robot, &spec);
    setup.duration_s = a.duration_s;
    setup.window_s = Some(0.4 * a.duration_s);
    setup.norm_exponent = a.norm_exponent;
    let (method, method_flag) = method_of(a.method);
    setup.method = method;
    let free = &a.free;
    if free.len() > 8 {
        bail!("--free: {} parameters; at most 8 can be fitted", free.len());
    }
    let tty = std::io::stderr().is_terminal();
    let cal = fit(
        &mut setup,
        &reference,
        free,
        a.iterations,
        &mut |k, rms, worst| {
            if tty || !a.json {
                eprintln!(
                    "tursiops: calibrate: iteration {k}: RMS relative error {rms:.4}, worst {worst:.4}"
                );
            }
        },
    )?;
    if let Some(out) = &a.out {
        let when = std::process::Command::new("date")
            .arg("-u")
            .arg("+%Y-%m-%dT%H:%M:%SZ")
            .output()
            .ok()
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
            .unwrap_or_default();
        let text = calibrated_model(&setup, &cal, &a.data, &when)?;
        let mut inputs: Vec<&Path> = vec![a.data.as_path()];
        let mp = Path::new(&a.setup.model);
        if mp.exists() {
            inputs.push(mp);
        }
        write_atomic(
            out,
            format!(
                "# Written by `tursiops calibrate --data {} --model {}{} --free {} --norm {} --method {} --iterations {} --duration {}`.\n{text}",
                a.data.display(),
                a.setup.model,
                a.setup
                    .robot
                    .as_ref()
                    .map(|r| format!(" --robot {}", r.display()))
                    .unwrap_or_default(),
                free.iter().map(|p| p.name()).collect::<Vec<_>>().join(","),
                a.norm_exponent,
                method_flag,
                a.iterations,
                a.duration_s
            )
            .as_bytes(),
            &inputs,
        )?;
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "free": cal.parameters.iter().map(|p| p.name()).collect::<Vec<_>>(), "initial": cal.initial, "values": cal.values,
                "std_errors": cal.std_errors.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
                "correlation": cal.correlation.iter().map(|r| r.iter().map(|v| finite(*v)).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "residuals": cal.residuals, "rms_relative_error": cal.rms, "worst_relative_error": cal.worst, "iterations": cal.iterations,
                "stop": cal.stop.to_string(),
                "unidentifiable": cal.unidentifiable,
            }))?
        );
    } else {
        println!(
            "fitted {} parameters to {} in {} iterations: RMS relative error {:.4}, worst {:.4}",
            cal.parameters.len(),
            a.data.display(),
            cal.iterations,
            cal.rms,
            cal.worst
        );
        println!("  stopped: {}", cal.stop);
        for (k, p) in cal.parameters.iter().enumerate() {
            println!(
                "  {:<28} {:>12.6} +- {:<12.3e} (start {:.6})",
                p.name(),
                cal.values[k],
                cal.std_errors[k],
                cal.initial[k]
            );
            for f in findings(*p, cal.values[k], cal.std_errors[k]) {
                println!("    finding: {f}");
            }
        }
        if cal.parameters.len() > 1 {
            println!("  correlations:");
            for (k, row) in cal.correlation.iter().enumerate() {
                println!(
                    "    {:<28} {}",
                    cal.parameters[k].name(),
                    row.iter()
                        .map(|v| format!("{v:>6.2}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                );
            }
        }
        println!(
            "  residuals: {}",
            cal.residuals
                .iter()
                .map(|v| format!("{v:+.3}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        for u in &cal.unidentifiable {
            println!("  NOT IDENTIFIABLE: {u}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use clap::ValueEnum;

    use super::*;

    /// The name written into a calibrated file's header is the flag value that clap
    /// accepts for the same minimiser, so the header's command runs again as written.
    #[test]
    fn method_names_are_the_flags_values() {
        for &m in MethodArg::value_variants() {
            let clap_name = m.to_possible_value().map(|v| v.get_name().to_owned());
            assert_eq!(Some(method_of(m).1.to_owned()), clap_name, "{m:?}");
        }
    }
}
