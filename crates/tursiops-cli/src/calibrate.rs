//! `tursiops calibrate`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use serde_json::json;
use tursiops_calibrate::{
    Bounds, Method, Reference, Setup, calibrate as fit, calibrated_model, findings,
};

use crate::args::{BoundsArg, CalibrateArgs, MethodArg};
use crate::output::{check_output, finite, write_atomic};

/// The minimiser of `--method` and its name on the command line (for the header of the
/// file `calibrate` writes).
fn method_of(m: MethodArg) -> (Method, &'static str) {
    match m {
        MethodArg::Lm => (Method::LevenbergMarquardt, "lm"),
        MethodArg::NelderMead => (Method::NelderMead, "nelder-mead"),
    }
}

/// The search interval of `--bounds` and its name on the command line.
fn bounds_of(b: BoundsArg) -> (Bounds, &'static str) {
    match b {
        BoundsArg::Search => (Bounds::Search, "search"),
        BoundsArg::Physical => (Bounds::Physical, "physical"),
    }
}

pub fn calibrate(a: CalibrateArgs) -> anyhow::Result<ExitCode> {
    let reference = Reference::load(&a.data)?;
    let (robot, spec) = a.setup.load()?;
    if !(a.duration_s.is_finite() && a.duration_s > 10.0) {
        bail!(
            "--duration {}: must be finite and longer than 10 s",
            crate::output::num(a.duration_s)
        );
    }
    crate::case::check_size(a.duration_s, 1e-3)?;
    // Everything the fit reads stays as it is; the output folder exists before hours of
    // fitting start.
    let mut inputs: Vec<PathBuf> = vec![a.data.clone()];
    inputs.extend(robot.files().iter().cloned());
    inputs.extend(a.setup.model.file().map(std::path::Path::to_path_buf));
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    if let Some(out) = &a.out {
        check_output("--out", out, &inputs)?;
    }
    let mut setup = Setup::new(robot, &spec);
    setup.duration_s = a.duration_s;
    setup.window_s = Some(0.4 * a.duration_s);
    setup.norm_exponent = a.norm_exponent;
    let (method, method_flag) = method_of(a.method);
    setup.method = method;
    let (bounds, bounds_flag) = bounds_of(a.bounds);
    setup.bounds = bounds;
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
    if a.json {
        outln!(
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
        outln!(
            "fitted {} parameters to {} in {} iterations: RMS relative error {:.4}, worst {:.4}",
            cal.parameters.len(),
            a.data.display(),
            cal.iterations,
            cal.rms,
            cal.worst
        );
        outln!("  stopped: {}", cal.stop);
        for (k, p) in cal.parameters.iter().enumerate() {
            outln!(
                "  {:<28} {:>12.6} +- {:<12.3e} (start {:.6})",
                p.name(),
                cal.values[k],
                cal.std_errors[k],
                cal.initial[k]
            );
            for f in findings(*p, cal.values[k], cal.std_errors[k]) {
                outln!("    finding: {f}");
            }
        }
        if cal.parameters.len() > 1 {
            outln!("  correlations:");
            for (k, row) in cal.correlation.iter().enumerate() {
                outln!(
                    "    {:<28} {}",
                    cal.parameters[k].name(),
                    row.iter()
                        .map(|v| format!("{v:>6.2}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                );
            }
        }
        outln!(
            "  residuals: {}",
            cal.residuals
                .iter()
                .map(|v| format!("{v:+.3}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        for u in &cal.unidentifiable {
            outln!("  NOT IDENTIFIABLE: {u}");
        }
    }
    // Written after the fitted values are printed, so that a failing write loses none.
    if let Some(out) = &a.out {
        let when = utc_now();
        let text = calibrated_model(&setup, &cal, &a.data, &when)?;
        write_atomic(
            "--out",
            out,
            format!(
                "# Written by `tursiops calibrate --data {} --model {}{} --free {} --norm {} --method {} --bounds {} --iterations {} --duration {}`.\n{text}",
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
                bounds_flag,
                a.iterations,
                a.duration_s
            )
            .as_bytes(),
            &inputs,
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The current time as an ISO 8601 UTC timestamp, `YYYY-MM-DDTHH:MM:SSZ`, for the
/// calibrated file's provenance (the civil date from days since 1970 by Hinnant's
/// algorithm).
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    iso_utc(secs)
}

fn iso_utc(secs: u64) -> String {
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    /// Known instants: the epoch, a leap day, the end of a century year.
    #[test]
    fn timestamps_are_iso_utc() {
        assert_eq!(super::iso_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(super::iso_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(super::iso_utc(1_798_761_599), "2026-12-31T23:59:59Z");
    }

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
        for &b in BoundsArg::value_variants() {
            let clap_name = b.to_possible_value().map(|v| v.get_name().to_owned());
            assert_eq!(Some(bounds_of(b).1.to_owned()), clap_name, "{b:?}");
        }
    }
}
