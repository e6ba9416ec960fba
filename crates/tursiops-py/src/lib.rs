//! `tursiops._native`, the extension module behind the Python package `tursiops`.
//!
//! The Python layer (`python/tursiops/`) turns keyword arguments into the arguments of
//! `tursiops simulate` and calls this module, which parses, checks and runs them through
//! [`tursiops_cli::embed`]: the same parser, the same messages and the same records as
//! the command line. Every run releases the GIL.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use tursiops::Trajectory;
use tursiops_cli::embed::{self, ErrorKind, SimulateCase};

mod heading;
mod stepping;

/// A Python exception for an embedded error: `ValueError` for refused input,
/// `RuntimeError` for a run that failed.
fn py_err(e: &embed::Error) -> PyErr {
    match e.kind {
        ErrorKind::Input => PyValueError::new_err(e.message.clone()),
        ErrorKind::Run => PyRuntimeError::new_err(e.message.clone()),
    }
}

/// Locks a class's state (poisoned only by a panic in an earlier call).
fn lock<T>(m: &std::sync::Mutex<T>) -> PyResult<std::sync::MutexGuard<'_, T>> {
    m.lock()
        .map_err(|_| PyRuntimeError::new_err("an earlier call panicked"))
}

/// Parses one case, its message prefixed by `label` when given.
fn parse(args: Vec<String>, label: Option<&str>) -> PyResult<SimulateCase> {
    SimulateCase::parse(args).map_err(|e| match label {
        None => py_err(&e),
        Some(l) => py_err(&embed::Error {
            message: format!("{l}: {}", e.message),
            ..e
        }),
    })
}

/// A column of floats as little-endian bytes (`numpy.frombuffer(b, "<f8")`).
fn column<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyBytes> {
    let mut bytes = Vec::with_capacity(v.len() * 8);
    for x in v {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    PyBytes::new(py, &bytes)
}

/// The trajectory's columns by CSV name (as `simulate --out` writes them), each as bytes.
fn trajectory_columns<'py>(
    py: Python<'py>,
    t: &Trajectory,
    joint_names: &[String],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let base: [(&str, &[f64]); 9] = [
        ("t_s", &t.t_s),
        ("x_m", &t.x_m),
        ("y_m", &t.y_m),
        ("z_m", &t.z_m),
        ("yaw_rad", &t.yaw_rad),
        ("u_m_s", &t.u_m_s),
        ("v_m_s", &t.v_m_s),
        ("r_rad_s", &t.r_rad_s),
        ("kinetic_energy_j", &t.kinetic_energy_j),
    ];
    for (k, v) in base {
        d.set_item(k, column(py, v))?;
    }
    if !t.roll_rad.is_empty() {
        let attitude: [(&str, &[f64]); 5] = [
            ("roll_rad", &t.roll_rad),
            ("pitch_rad", &t.pitch_rad),
            ("w_m_s", &t.w_m_s),
            ("p_rad_s", &t.p_rad_s),
            ("q_rad_s", &t.q_rad_s),
        ];
        for (k, v) in attitude {
            d.set_item(k, column(py, v))?;
        }
    }
    for ((name, a), r) in joint_names
        .iter()
        .zip(&t.joint_angle_rad)
        .zip(&t.joint_rate_rad_s)
    {
        d.set_item(format!("{name}_rad"), column(py, a))?;
        d.set_item(format!("{name}_rad_s"), column(py, r))?;
    }
    for c in &t.forces {
        for (axis, k) in ["x_n", "y_n", "z_n", "k_n_m", "m_n_m", "n_n_m"]
            .iter()
            .enumerate()
        {
            let v: Vec<f64> = c.wrench.iter().map(|w| w[axis]).collect();
            d.set_item(format!("{}_{k}", c.name), column(py, &v))?;
        }
    }
    Ok(d)
}

/// The options of `tursiops simulate` an embedded run takes: `(name, takes_value,
/// help)`, names with dashes.
#[pyfunction]
fn options() -> Vec<(String, bool, String)> {
    embed::options()
        .into_iter()
        .map(|o| (o.name, o.takes_value, o.help))
        .collect()
}

/// Parses and checks a case without running it.
#[pyfunction]
fn check(args: Vec<String>) -> PyResult<()> {
    parse(args, None).map(|_| ())
}

/// Runs one case: its JSON record and, when asked, its trajectory's columns.
#[pyfunction]
#[pyo3(signature = (args, trajectory=false))]
fn simulate<'py>(
    py: Python<'py>,
    args: Vec<String>,
    trajectory: bool,
) -> PyResult<(String, Option<Bound<'py, PyDict>>)> {
    let case = parse(args, None)?;
    let run = py.detach(|| case.run()).map_err(|e| py_err(&e))?;
    let columns = if trajectory {
        let names: Vec<String> = case
            .robot()
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect();
        Some(trajectory_columns(py, &run.result.trajectory, &names)?)
    } else {
        None
    };
    Ok((run.json, columns))
}

/// Runs many cases on `threads` Rust threads with the GIL released; the JSON rows in
/// input order. Every case is parsed and checked before any runs (a refused one raises
/// `ValueError` naming it). `progress(done, total)` is called as results arrive in order;
/// Ctrl-C stops the workers after their current cases.
#[pyfunction]
#[pyo3(signature = (cases, threads, progress=None))]
fn sweep(
    py: Python<'_>,
    cases: Vec<Vec<String>>,
    threads: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<Vec<String>> {
    let parsed = cases
        .into_iter()
        .enumerate()
        .map(|(i, args)| parse(args, Some(&format!("case {i}"))))
        .collect::<PyResult<Vec<_>>>()?;
    let total = parsed.len();
    py.detach(|| {
        embed::sweep(&parsed, threads, |i, _| {
            Python::attach(|py| {
                py.check_signals()?;
                if let Some(p) = &progress {
                    p.call1(py, (i + 1, total))?;
                }
                Ok::<(), PyErr>(())
            })
        })
    })
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(options, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_class::<stepping::Simulation>()?;
    m.add_class::<heading::HeadingTasks>()?;
    Ok(())
}
