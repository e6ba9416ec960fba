//! `tursiops.Robot`, `tursiops.Model` and `tursiops.Gait`: the library's robot, force model
//! and gait, loaded and checked, for a user to inspect and to pass to the simulating
//! functions (`robot=`, `model=`; a gait's settings as keywords).

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use tursiops::spec::ModelSource;

use crate::kwargs::input_error;

/// A robot description, loaded and validated.
#[pyclass(module = "tursiops._native", frozen)]
pub struct Robot {
    pub(crate) inner: tursiops::Robot,
    /// The file it came from; `None` for the embedded dolphin.
    pub(crate) source: Option<PathBuf>,
}

#[pymethods]
impl Robot {
    /// The robot of `path` (a `*.hydro.toml` or a `*.urdf` with its sibling), or the
    /// embedded dolphin.
    #[new]
    #[pyo3(signature = (path=None))]
    fn new(path: Option<PathBuf>) -> PyResult<Robot> {
        let inner = match &path {
            Some(p) => tursiops::Robot::load(p),
            None => tursiops::Robot::dolphin(),
        }
        .map_err(|e| input_error(e.into()))?;
        Ok(Robot {
            inner,
            source: path,
        })
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// The file it came from, or `None` for the embedded dolphin.
    #[getter]
    fn source(&self) -> Option<PathBuf> {
        self.source.clone()
    }

    /// Total mass, kg.
    #[getter]
    fn mass_kg(&self) -> f64 {
        self.inner.rigid_body().mass_kg
    }

    /// Composite inertia about the body-frame origin, body axes, kg m^2 (rows).
    #[getter]
    fn inertia_kg_m2(&self) -> [[f64; 3]; 3] {
        let i = self.inner.rigid_body().inertia_kg_m2;
        [0, 1, 2].map(|r| [i[(r, 0)], i[(r, 1)], i[(r, 2)]])
    }

    /// Added mass, the diagonal: surge, sway, heave in kg, roll, pitch, yaw in kg m^2.
    #[getter]
    fn added_mass(&self) -> [f64; 6] {
        self.inner.added_mass().diagonal
    }

    /// The joints, in order: `(name, (lower_rad, upper_rad) or None)`.
    #[getter]
    fn joints(&self) -> Vec<(String, Option<(f64, f64)>)> {
        self.inner
            .joints()
            .iter()
            .map(|j| (j.name.clone(), j.limits_rad()))
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}, {:.3} kg, {} joints)",
            self.inner.name(),
            self.mass_kg(),
            self.inner.joints().len()
        )
    }
}

/// A force model, read and checked.
#[pyclass(module = "tursiops._native", frozen)]
pub struct Model {
    pub(crate) inner: tursiops::ModelSpec,
    pub(crate) source: ModelSource,
}

#[pymethods]
impl Model {
    /// The model of `path` (a model file), `"paper"` (the embedded default, also the
    /// default) or `"none"` (no fluid forces).
    #[new]
    #[pyo3(signature = (path=None))]
    fn new(path: Option<&Bound<'_, PyAny>>) -> PyResult<Model> {
        let source = match path {
            None => ModelSource::Paper,
            Some(p) => match p.extract::<String>() {
                Ok(s) => ModelSource::from_name(&s),
                Err(_) => ModelSource::File(p.extract::<PathBuf>()?),
            },
        };
        let inner = source.load().map_err(input_error)?;
        Ok(Model { inner, source })
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Its components' types, in order (`"quasi-steady"`, `"hydrostatics"` ...).
    #[getter]
    fn components(&self) -> Vec<&'static str> {
        self.inner
            .components
            .iter()
            .map(|c| c.type_name())
            .collect()
    }

    /// The file it came from, or `None` for `"paper"` and `"none"`.
    #[getter]
    fn source(&self) -> Option<PathBuf> {
        self.source.file().map(std::path::Path::to_path_buf)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({:?}, {} components)",
            self.inner.name,
            self.inner.components.len()
        )
    }
}

/// A gait with every layer applied: the built-in defaults, the model's gait defaults, a
/// gait file and the keywords given, checked against the robot's joints.
#[pyclass(module = "tursiops._native", frozen)]
pub struct Gait {
    params: tursiops::GaitParams,
}

#[pymethods]
impl Gait {
    /// The gait of the simulating functions' keywords (`pattern`, `freq`, `head_deg`,
    /// ..., and `robot`, `model`, `gait` for the layers under them).
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Gait> {
        let (loaded, _) = crate::load(kwargs, "Gait")?;
        Ok(Gait {
            params: loaded.gait.params,
        })
    }

    /// Its settings in the gait file's keys and units (degrees where the key says so).
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.params;
        let d = PyDict::new(py);
        d.set_item("pattern", p.pattern.label())?;
        d.set_item("direction", p.direction.label())?;
        for key in tursiops::gait::GaitOverrides::numeric_keys() {
            d.set_item(key, tursiops::gait::GaitSpec::value(p, key))?;
        }
        Ok(d)
    }

    /// `"straight"`, `"I"` ... `"IV"`.
    #[getter]
    fn pattern(&self) -> &'static str {
        self.params.pattern.label()
    }

    fn __repr__(&self) -> String {
        format!(
            "Gait(pattern={:?}, direction={:?}, freq={}, head_deg={})",
            self.params.pattern.label(),
            self.params.direction.label(),
            self.params.pectoral_frequency_hz,
            tursiops::spec::rounded_deg(self.params.head_offset_rad)
        )
    }
}
