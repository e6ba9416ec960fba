//! The trajectory CSV of `--out`: its comment lines and header, its rows, and a run
//! streaming its rows into the file as they are made.

use std::path::Path;

use anyhow::bail;

use crate::case::Case;
use crate::output::{angle_deg, write_atomic_with};

/// The comment lines and the column header of a trajectory CSV: `# key=value` comments
/// that `analyze` reads back (`meta`, more of them, each with a leading space), then the
/// path's columns and those `Record` added (attitude, every joint's, each force
/// component's).
pub fn write_csv_head(
    w: &mut dyn std::io::Write,
    case: &Case,
    period_s: f64,
    meta: &str,
    attitude: bool,
    joints: bool,
    forces: &mut dyn Iterator<Item = &str>,
) -> std::io::Result<()> {
    writeln!(
        w,
        "# tursiops simulate: pattern={} pectoral_frequency_hz={} head_offset_deg={} model={} integrator={}",
        case.gait.params.pattern,
        case.gait.params.pectoral_frequency_hz,
        angle_deg(case.gait.params.head_offset_rad),
        case.model.name,
        case.integrator.name()
    )?;
    writeln!(
        w,
        "# period_s={} body_length_m={}{meta}",
        period_s,
        case.robot.body_length_m()
    )?;
    let name = |s: &str| -> String {
        s.chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect()
    };
    let mut header = String::from("t_s,x_m,y_m,z_m,yaw_rad,u_m_s,v_m_s,r_rad_s,kinetic_energy_j");
    if attitude {
        header.push_str(",roll_rad,pitch_rad,w_m_s,p_rad_s,q_rad_s");
    }
    if joints {
        for j in case.robot.joints() {
            let n = name(&j.name);
            header.push_str(&format!(",{n}_rad,{n}_rad_s"));
        }
    }
    for c in forces {
        let n = name(c);
        for axis in ["x_n", "y_n", "z_n", "k_n_m", "m_n_m", "n_n_m"] {
            header.push_str(&format!(",{n}_{axis}"));
        }
    }
    writeln!(w, "{header}")
}

/// One CSV row: the path's nine columns, then the attitude's five, each joint's angle and
/// rate, each force component's wrench.
pub fn write_csv_row(
    w: &mut dyn std::io::Write,
    path: [f64; 9],
    attitude: Option<[f64; 5]>,
    joints: &mut dyn Iterator<Item = (f64, f64)>,
    forces: &mut dyn Iterator<Item = &[f64; 6]>,
) -> std::io::Result<()> {
    let [t, x, y, z, yaw, u, v, r, e] = path;
    write!(w, "{t},{x},{y},{z},{yaw},{u},{v},{r},{e}")?;
    if let Some([roll, pitch, heave, p, q]) = attitude {
        write!(w, ",{roll},{pitch},{heave},{p},{q}")?;
    }
    for (angle, rate) in joints {
        write!(w, ",{angle},{rate}")?;
    }
    for wrench in forces {
        for v in wrench {
            write!(w, ",{v}")?;
        }
    }
    writeln!(w)
}

/// The sink that writes a streaming run's rows as CSV into `w` (the head before the
/// first row), with the columns `record` asks for.
pub fn csv_sink<'a>(
    w: &'a mut (dyn std::io::Write + Send),
    case: &'a Case,
    period_s: f64,
    meta: &'a str,
    record: tursiops::Record,
) -> tursiops::RowSink<'a> {
    let mut head = false;
    Box::new(move |row: &tursiops::RecordedRow<'_>| {
        if !head {
            head = true;
            write_csv_head(
                &mut *w,
                case,
                period_s,
                meta,
                record.attitude,
                record.joints,
                &mut row.forces.iter().map(|(n, _)| n.as_str()),
            )?;
        }
        let [x, y, z] = row.position_m;
        write_csv_row(
            &mut *w,
            [
                row.t_s,
                x,
                y,
                z,
                row.yaw_rad,
                row.u_m_s,
                row.v_m_s,
                row.r_rad_s,
                row.kinetic_energy_j,
            ],
            row.attitude,
            &mut row.joints.iter().map(|m| (m.angle_rad, m.rate_rad_s)),
            &mut row.forces.iter().map(|(_, wrench)| wrench),
        )
    })
}

/// Runs `run` with `--out FILE` open for its rows (the temporary file written
/// exclusively and renamed at the end, as every output), so that memory does not grow
/// with `--record`'s columns or the duration. A failed write is reported with the time
/// it happened at; a failed run leaves no file.
pub fn streamed<T>(
    out: &Path,
    inputs: &[&Path],
    run: impl FnOnce(&mut (dyn std::io::Write + Send)) -> Result<T, tursiops::Error>,
) -> anyhow::Result<T> {
    let mut failure: Option<tursiops::Error> = None;
    let mut result = None;
    let written = write_atomic_with("--out", out, inputs, |w| match run(w) {
        Ok(r) => {
            result = Some(r);
            Ok(())
        }
        Err(e) => {
            failure = Some(e);
            Err(std::io::Error::other("the simulation stopped"))
        }
    });
    match (failure, written, result) {
        (Some(tursiops::Error::Output { t_s, source }), _, _) => {
            bail!(
                "--out {}: cannot write (at t = {t_s} s): {source}",
                out.display()
            )
        }
        (Some(e), _, _) => Err(e.into()),
        (None, Err(e), _) => Err(e),
        (None, Ok(()), Some(r)) => Ok(r),
        (None, Ok(()), None) => bail!("--out {}: the run produced no result", out.display()),
    }
}
