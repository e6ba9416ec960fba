//! `tursiops._native`, the extension module behind the Python package `tursiops`.
//!
//! The Python layer (`python/tursiops/`) passes its keyword arguments here as they are;
//! `kwargs.rs` puts them onto the library's [`SimulationSpec`](tursiops::spec::SimulationSpec),
//! which reads the files and checks every value, and the runs are the library's: the same
//! code, and so the same numbers, as the command line's. Every run releases the GIL.

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use tursiops::Trajectory;
use tursiops::spec::LoadedSpec;

mod heading;
mod kwargs;
mod objects;
mod stepping;

/// The spec of `kwargs`, loaded (files read, every value checked), and its recorded
/// columns; a refused value raises `ValueError` naming its keyword.
fn load(
    kwargs: Option<&Bound<'_, PyDict>>,
    caller: &str,
) -> PyResult<(LoadedSpec, tursiops::Record)> {
    let (spec, record) = kwargs::spec_of(kwargs, caller)?;
    Ok((spec.load().map_err(kwargs::input_error)?, record))
}

/// Locks a class's state (poisoned only by a panic in an earlier call).
fn lock<T>(m: &std::sync::Mutex<T>) -> PyResult<std::sync::MutexGuard<'_, T>> {
    m.lock()
        .map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("an earlier call panicked"))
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

/// The keyword arguments the simulating functions take, with their help.
#[pyfunction]
fn keywords() -> Vec<(&'static str, &'static str)> {
    kwargs::keywords()
}

/// Checks a case without running it.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
fn check(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    load(kwargs, "check").map(|_| ())
}

/// A summary as JSON text (one line).
fn summary_json(s: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(s).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}

/// Runs one case: its record as JSON text and, when asked, its trajectory's columns.
#[pyfunction]
#[pyo3(signature = (trajectory=false, **kwargs))]
fn simulate<'py>(
    py: Python<'py>,
    trajectory: bool,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<(String, Option<Bound<'py, PyDict>>)> {
    let (loaded, record) = load(kwargs, "simulate")?;
    // A trajectory is the whole run on the stepping grid, as `simulate --out` writes it.
    let outcome = py
        .detach(|| {
            if trajectory {
                loaded.run_trajectory(record)
            } else {
                loaded.run(record)
            }
        })
        .map_err(|e| kwargs::run_error(&e))?;
    let json = summary_json(&outcome.summary)?;
    let columns = if trajectory {
        let names: Vec<String> = loaded
            .robot
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect();
        Some(trajectory_columns(py, &outcome.result.trajectory, &names)?)
    } else {
        None
    };
    Ok((json, columns))
}

/// Runs many cases (each a dict of keyword arguments) on `threads` Rust threads with the
/// GIL released; the JSON rows in input order, a failed run's row its settings and
/// `"error"`. Every case is checked before any runs (a refused one raises `ValueError`
/// naming it). `progress(done, total)` is called as results arrive in order; Ctrl-C
/// stops the workers after their current cases.
#[pyfunction]
#[pyo3(signature = (cases, threads, progress=None))]
fn sweep(
    py: Python<'_>,
    cases: Vec<Bound<'_, PyDict>>,
    threads: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<Vec<String>> {
    let mut loaded = Vec::with_capacity(cases.len());
    for (i, c) in cases.iter().enumerate() {
        let (spec, record) = load(Some(c), "sweep").map_err(|e| {
            let message = e.value(py).to_string();
            if e.is_instance_of::<pyo3::exceptions::PyTypeError>(py) {
                pyo3::exceptions::PyTypeError::new_err(format!("case {i}: {message}"))
            } else {
                pyo3::exceptions::PyValueError::new_err(format!("case {i}: {message}"))
            }
        })?;
        loaded.push((spec, record));
    }
    let (specs, records): (Vec<LoadedSpec>, Vec<tursiops::Record>) = loaded.into_iter().unzip();
    let total = specs.len();
    let mut rows = Vec::with_capacity(total);
    py.detach(|| {
        tursiops::sweep::ordered(
            total,
            threads.max(1),
            |i| specs[i].run(records[i]),
            |i, outcome| {
                rows.push(match outcome {
                    Ok(o) => summary_json(&o.summary)?,
                    Err(e) => summary_json(
                        &specs[i].failure(&specs[i].gait.params, &kwargs::one_line(&e.to_string())),
                    )?,
                });
                Python::attach(|py| {
                    py.check_signals()?;
                    if let Some(p) = &progress {
                        p.call1(py, (i + 1, total))?;
                    }
                    Ok::<(), PyErr>(())
                })
            },
        )
    })?;
    Ok(rows)
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(keywords, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_class::<stepping::Simulation>()?;
    m.add_class::<objects::Robot>()?;
    m.add_class::<objects::Model>()?;
    m.add_class::<objects::Gait>()?;
    m.add_class::<heading::HeadingTasks>()?;
    Ok(())
}
