//! `tursiops.Simulation`: the library's [`Stepper`] behind a Python class.

use std::sync::Mutex;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tursiops::control::JointCommand;
use tursiops::robot::JointId;
use tursiops::spec::LoadedSpec;
use tursiops::{Simulation as Sim, Stepper};

self_cell::self_cell!(
    /// A simulation and the run stepping it.
    pub struct Run {
        owner: Sim,
        #[covariant]
        dependent: Stepper,
    }
);

/// A library error as a Python `RuntimeError`.
pub fn run_err(e: &tursiops::Error) -> PyErr {
    PyRuntimeError::new_err(format!("{e}").replace('\n', " "))
}

impl Run {
    /// Starts `sim` at t = 0.
    pub fn begin(sim: Sim) -> PyResult<Run> {
        Run::try_new(sim, |s| s.start()).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The id of the joint called `name`.
    pub fn joint(&self, name: &str) -> PyResult<JointId> {
        self.borrow_owner()
            .robot()
            .joint_id(name)
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }
}

/// A stepping simulation.
#[pyclass(module = "tursiops._native", frozen)]
pub struct Simulation {
    run: Mutex<Run>,
    case: LoadedSpec,
}

impl Simulation {
    fn with<T>(&self, f: impl FnOnce(&mut Run) -> PyResult<T>) -> PyResult<T> {
        f(&mut *crate::lock(&self.run)?)
    }
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Simulation> {
        let (case, record) = crate::load(kwargs, "Simulation")?;
        let sim = stepped(&case, record)?;
        Ok(Simulation {
            run: Mutex::new(Run::begin(sim)?),
            case,
        })
    }

    /// Simulation time, s.
    #[getter]
    fn time_s(&self) -> PyResult<f64> {
        self.with(|r| Ok(r.borrow_dependent().time_s()))
    }

    /// Whether the run has reached its duration.
    #[getter]
    fn finished(&self) -> PyResult<bool> {
        self.with(|r| Ok(r.borrow_dependent().is_finished()))
    }

    /// The commands clipped to the joints' limits so far.
    #[getter]
    fn clipped_commands(&self) -> PyResult<u64> {
        self.with(|r| Ok(r.borrow_dependent().clipped().total()))
    }

    /// The gait's cycle, s.
    #[getter]
    fn period_s(&self) -> PyResult<f64> {
        self.with(|r| Ok(r.borrow_dependent().period_s()))
    }

    /// The robot's joint names, in order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.case
            .robot
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect()
    }

    /// Each joint's angle limits, rad (`None` for a joint without).
    #[getter]
    fn joint_limits(&self) -> Vec<(String, Option<(f64, f64)>)> {
        self.case
            .robot
            .joints()
            .iter()
            .map(|j| (j.name.clone(), j.limits_rad()))
            .collect()
    }

    /// The body's pose and twist now.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.with(|r| Ok(r.borrow_dependent().state()))?;
        state_dict(py, &s)
    }

    /// Each joint's `(angle_rad, rate_rad_s)` now, by name.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let motions: Vec<(f64, f64)> = self.with(|r| {
            Ok(r.borrow_dependent()
                .joints()
                .iter()
                .map(|m| (m.angle_rad, m.rate_rad_s))
                .collect())
        })?;
        let d = PyDict::new(py);
        for (j, m) in self.case.robot.joints().iter().zip(motions) {
            d.set_item(&j.name, m)?;
        }
        Ok(d)
    }

    /// The force model's components at the current state: name to the body-frame
    /// wrench `[fx, fy, fz, mx, my, mz]` (N, N m).
    fn forces(&self) -> PyResult<Vec<(String, [f64; 6])>> {
        self.with(|r| {
            let mut out = Vec::new();
            r.with_dependent_mut(|_, s| {
                s.for_each_force(&mut |name, w| {
                    let f = w.force;
                    let m = w.torque;
                    out.push((name.to_string(), [f.x, f.y, f.z, m.x, m.y, m.z]));
                });
            });
            Ok(out)
        })
    }

    /// Commands `joint` to `angle_rad` (with feed-forward `rate_rad_s`) from the next step.
    #[pyo3(signature = (joint, angle_rad, rate_rad_s=0.0))]
    fn command(&self, joint: &str, angle_rad: f64, rate_rad_s: f64) -> PyResult<()> {
        self.with(|r| {
            let id = r.joint(joint)?;
            r.with_dependent_mut(|_, s| s.command(id, JointCommand::track(angle_rad, rate_rad_s)))
                .map_err(|e| PyValueError::new_err(e.to_string()))
        })
    }

    /// Gives `joint` back to the gait from the next step.
    fn release(&self, joint: &str) -> PyResult<()> {
        self.with(|r| {
            let id = r.joint(joint)?;
            r.with_dependent_mut(|_, s| s.release(id));
            Ok(())
        })
    }

    /// Advances one control interval; whether the run goes on.
    fn step(&self, py: Python<'_>) -> PyResult<bool> {
        py.detach(|| {
            self.with(|r| {
                r.with_dependent_mut(|_, s| s.step())
                    .map_err(|e| run_err(&e))
            })
        })
    }

    /// Back to t = 0, the initial state, every joint on the gait.
    fn reset(&self) -> PyResult<()> {
        self.with(|r| {
            r.with_dependent_mut(|_, s| s.reset())
                .map_err(|e| run_err(&e))
        })
    }

    /// The record `simulate` returns for the run so far (its JSON text).
    fn record_json(&self, py: Python<'_>) -> PyResult<String> {
        let result =
            py.detach(|| self.with(|r| r.borrow_dependent().result().map_err(|e| run_err(&e))))?;
        crate::summary_json(&self.case.summary(&self.case.gait.params, &result))
    }

    /// The trajectory so far, its columns as bytes of little-endian floats.
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let names = self.joint_names();
        self.with(|r| crate::trajectory_columns(py, r.borrow_dependent().trajectory(), &names))
    }
}

/// The simulation of a stepped run of `case`, recording `record`: the caller's commands
/// drive it, so a heading (a closed loop of its own) is refused.
pub fn stepped(case: &LoadedSpec, record: tursiops::Record) -> PyResult<Sim> {
    if case.spec.heading_deg.is_some() {
        return Err(PyValueError::new_err(
            "heading_deg: a stepped simulation takes its commands from the caller",
        ));
    }
    Ok(case
        .simulation()
        .map_err(crate::kwargs::input_error)?
        .record(record))
}

/// A state as a dict of named floats (world pose, body twist).
pub fn state_dict<'py>(
    py: Python<'py>,
    s: &tursiops::dynamics::State,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let p = s.position();
    let (roll, pitch, yaw) = s.attitude().euler_angles();
    let v = s.linear_velocity();
    let w = s.angular_velocity();
    for (k, x) in [
        ("x_m", p.x),
        ("y_m", p.y),
        ("z_m", p.z),
        ("roll_rad", roll),
        ("pitch_rad", pitch),
        ("yaw_rad", yaw),
        ("u_m_s", v.x),
        ("v_m_s", v.y),
        ("w_m_s", v.z),
        ("p_rad_s", w.x),
        ("q_rad_s", w.y),
        ("r_rad_s", w.z),
    ] {
        d.set_item(k, x)?;
    }
    Ok(d)
}
