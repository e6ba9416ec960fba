//! Keyword arguments onto the library's [`SimulationSpec`]: one table of the keywords,
//! the spec field each sets and its help, read both ways (a keyword's value into its
//! field, a library error's field back to its keyword).

use std::path::PathBuf;

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use tursiops::gait::GaitError;
use tursiops::spec::{ModelSource, SimulationSpec};
use tursiops::{IntegratorKind, Record};

/// What a keyword sets.
#[derive(Clone, Copy)]
enum Field {
    Robot,
    Model,
    GaitFile,
    Pattern,
    Direction,
    /// A numeric gait key (the gait file's name).
    Gait(&'static str),
    Integrator,
    /// A numeric spec field.
    Number(&'static str),
    SixDof,
    NoMunk,
    Tank,
    InitialTwist,
    Record,
    /// Joints held at angles, deg.
    Hold,
    /// Integrate the whole duration.
    FullDuration,
    /// Joints held turning, rpm.
    HoldRpm,
}

/// Every keyword the simulating functions take: its name, what it sets, its help.
const KEYWORDS: [(&str, Field, &str); 32] = [
    (
        "robot",
        Field::Robot,
        "robot description: a *.hydro.toml or *.urdf (default: the embedded dolphin)",
    ),
    (
        "model",
        Field::Model,
        "force model: a model file, \"paper\" (the embedded default) or \"none\"",
    ),
    (
        "gait",
        Field::GaitFile,
        "a gait file, layered over the model's gait defaults",
    ),
    (
        "pattern",
        Field::Pattern,
        "turning pattern: \"straight\", \"I\", \"II\", \"III\" or \"IV\"",
    ),
    (
        "direction",
        Field::Direction,
        "turn direction: \"left\" or \"right\"",
    ),
    (
        "freq",
        Field::Gait("pectoral_frequency_hz"),
        "pectoral fin frequency, Hz (Patterns I, II, IV)",
    ),
    (
        "head_deg",
        Field::Gait("head_offset_deg"),
        "head offset, deg (Patterns III, IV)",
    ),
    (
        "caudal_freq",
        Field::Gait("caudal_frequency_hz"),
        "caudal beat frequency, Hz",
    ),
    (
        "caudal_amp_deg",
        Field::Gait("caudal_amplitude_deg"),
        "caudal beat amplitude, deg",
    ),
    (
        "caudal_bias_deg",
        Field::Gait("caudal_bias_deg"),
        "caudal offset, deg (mirrored for a right turn)",
    ),
    (
        "flap_amp_deg",
        Field::Gait("flap_amplitude_deg"),
        "flap amplitude of the inner fin, deg",
    ),
    (
        "swing_amp_deg",
        Field::Gait("swing_amplitude_deg"),
        "swing amplitude of the inner fin, deg",
    ),
    (
        "posture_deg",
        Field::Gait("pectoral_posture_deg"),
        "posture of both pectoral fins in the fin patterns, deg",
    ),
    (
        "outer_ratio",
        Field::Gait("outer_amplitude_ratio"),
        "outer fin amplitude over the inner fin's",
    ),
    (
        "phase_deg",
        Field::Gait("pectoral_phase_deg"),
        "phase of the outer fin behind the inner, deg",
    ),
    (
        "ramp",
        Field::Gait("ramp_s"),
        "ramp-in of every amplitude and offset, s",
    ),
    (
        "duration",
        Field::Number("duration_s"),
        "simulated duration, s (default 300)",
    ),
    (
        "dt",
        Field::Number("dt_s"),
        "fixed time step, s (default: the largest step the tolerance allows; 1 ms under heading control)",
    ),
    (
        "tolerance",
        Field::Number("tolerance"),
        "relative error of the turning metrics to aim for (default 1e-4)",
    ),
    (
        "full_duration",
        Field::FullDuration,
        "integrate the whole duration instead of stopping once settled",
    ),
    (
        "integrator",
        Field::Integrator,
        "\"rk4\" (default), \"euler\", \"dopri5\" or \"rapier\"",
    ),
    (
        "rtol",
        Field::Number("rtol"),
        "relative tolerance of dopri5 (default 1e-8)",
    ),
    (
        "atol",
        Field::Number("atol"),
        "absolute tolerance of dopri5 (default 1e-10)",
    ),
    (
        "six_dof",
        Field::SixDof,
        "full 6-DOF motion instead of the planar surge-sway-yaw model",
    ),
    (
        "no_munk",
        Field::NoMunk,
        "drop the Munk moment (the paper's truncated eq. 48)",
    ),
    (
        "tank",
        Field::Tank,
        "tank walls (rapier only): \"paper\" or (length, width, depth) in m",
    ),
    (
        "initial_twist",
        Field::InitialTwist,
        "initial body-frame twist (u, v, w, p, q, r), m/s and rad/s",
    ),
    (
        "heading_deg",
        Field::Number("heading_deg"),
        "turn to this heading under the heading controller, deg",
    ),
    (
        "control_rate",
        Field::Number("control_rate_hz"),
        "controller calls per second (default 50)",
    ),
    (
        "hold",
        Field::Hold,
        "joints held from the start at angles: {name: deg} (for the REMUS 100, {\"rudder\": 10})",
    ),
    (
        "hold_rpm",
        Field::HoldRpm,
        "continuous joints held turning: {name: rpm} (a propeller)",
    ),
    (
        "record",
        Field::Record,
        "trajectory columns beyond the path: \"attitude\", \"joints\", \"forces\"",
    ),
];

/// The keywords and their help.
pub fn keywords() -> Vec<(&'static str, &'static str)> {
    KEYWORDS.iter().map(|(k, _, h)| (*k, *h)).collect()
}

/// The keyword that sets spec field or gait key `key`.
fn keyword_of(key: &str) -> Option<&'static str> {
    let field = key.split('[').next().unwrap_or(key);
    KEYWORDS.iter().find_map(|(k, f, _)| match f {
        Field::Gait(g) | Field::Number(g) if *g == field => Some(*k),
        Field::Tank if field == "tank" || field == "tank_size_m" => Some(*k),
        Field::InitialTwist if field == "initial_twist" => Some(*k),
        Field::Hold if field == "holds" => Some(*k),
        Field::SixDof if field == "dynamics" => Some(*k),
        Field::Pattern if field == "pattern" => Some(*k),
        Field::Direction if field == "direction" => Some(*k),
        _ => None,
    })
}

/// A library error as a Python exception, its field named as the keyword that set it:
/// `ValueError` for refused input.
pub fn input_error(e: tursiops::Error) -> PyErr {
    let keyed = |key: &str, value: &str, reason: &str| match keyword_of(key) {
        Some(k) => format!("{k}={value}: {reason}"),
        None => format!("`{key}` = {value}: {reason}"),
    };
    let message = match &e {
        tursiops::Error::InvalidValue { key, value, reason } => keyed(key, value, reason),
        tursiops::Error::Gait(GaitError::InvalidValue { key, value, reason }) => {
            keyed(key, value, reason)
        }
        e => e.to_string(),
    };
    PyValueError::new_err(one_line(&message))
}

/// A library error of a run as a Python `RuntimeError`.
pub fn run_error(e: &tursiops::Error) -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err(one_line(&e.to_string()))
}

/// A message on one line, control characters escaped.
pub fn one_line(message: &str) -> String {
    tursiops::robot::shown_text(&message.replace('\n', " "))
}

/// A number, refusing `True` and `False` (Python's booleans are integers).
fn number(key: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{key}: expected a number, got {v}"
        )));
    }
    v.extract::<f64>().map_err(|_| {
        let kind = v
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        PyTypeError::new_err(format!("{key}: expected a number, got a {kind} ({v})"))
    })
}

/// A string (not a path).
fn text(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    v.extract::<String>()
        .map_err(|_| PyTypeError::new_err(format!("{key}: expected a string, got {v}")))
}

/// A path: a string or an `os.PathLike`.
fn path(key: &str, v: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    v.extract::<PathBuf>()
        .map_err(|_| PyTypeError::new_err(format!("{key}: expected a path, got {v}")))
}

/// A switch: `True` or `False`.
fn switch(key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    if !v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{key}: a switch takes True or False, got {v}"
        )));
    }
    v.extract::<bool>()
}

/// `n` numbers from a sequence.
fn numbers<const N: usize>(key: &str, v: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    if v.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(format!(
            "{key}: expected {N} numbers, got {v}"
        )));
    }
    let items: Vec<Bound<'_, PyAny>> = v
        .try_iter()
        .map_err(|_| PyTypeError::new_err(format!("{key}: expected {N} numbers, got {v}")))?
        .collect::<PyResult<_>>()?;
    if items.len() != N {
        return Err(PyValueError::new_err(format!(
            "{key}: expected {N} numbers, got {}",
            items.len()
        )));
    }
    let mut out = [0.0; N];
    for (o, item) in out.iter_mut().zip(&items) {
        *o = number(key, item)?;
    }
    Ok(out)
}

/// A numeric spec field.
fn spec_number<'a>(s: &'a mut SimulationSpec, key: &str) -> &'a mut f64 {
    match key {
        "duration_s" => &mut s.duration_s,
        "rtol" => &mut s.rtol,
        "atol" => &mut s.atol,
        _ => &mut s.control_rate_hz,
    }
}

/// The spec and the recorded columns of `kwargs` (`None` values left at their defaults);
/// `caller` names the function in a `TypeError` for an unknown keyword.
pub fn spec_of(
    kwargs: Option<&Bound<'_, PyDict>>,
    caller: &str,
) -> PyResult<(SimulationSpec, Record)> {
    let mut spec = SimulationSpec::default();
    let mut record = Record::default();
    let Some(kwargs) = kwargs else {
        return Ok((spec, record));
    };
    for (k, v) in kwargs.iter() {
        let key: String = k.extract()?;
        let Some((_, field, _)) = KEYWORDS.iter().find(|(name, _, _)| *name == key) else {
            return Err(PyTypeError::new_err(format!(
                "{caller}() got an unexpected keyword argument '{key}'"
            )));
        };
        if v.is_none() {
            continue;
        }
        match *field {
            Field::Robot => {
                spec.robot = match v.extract::<PyRef<'_, crate::objects::Robot>>() {
                    Ok(r) => r.source.clone(),
                    Err(_) => Some(path(&key, &v)?),
                };
            }
            Field::Model => {
                spec.model = if let Ok(m) = v.extract::<PyRef<'_, crate::objects::Model>>() {
                    m.source.clone()
                } else if v.is_instance_of::<PyString>() {
                    ModelSource::from_name(&text(&key, &v)?)
                } else {
                    ModelSource::File(path(&key, &v)?)
                };
            }
            Field::GaitFile => spec.gait_file = Some(path(&key, &v)?),
            Field::Pattern => {
                spec.gait.pattern = Some(
                    text(&key, &v)?
                        .parse()
                        .map_err(|e: GaitError| input_error(e.into()))?,
                );
            }
            Field::Direction => {
                spec.gait.direction = Some(
                    text(&key, &v)?
                        .parse()
                        .map_err(|e: GaitError| input_error(e.into()))?,
                );
            }
            Field::Gait(g) => {
                if v.is_instance_of::<pyo3::types::PyList>()
                    || v.is_instance_of::<pyo3::types::PyTuple>()
                {
                    return Err(PyValueError::new_err(format!(
                        "{key}: one value per case; tursiops.sweep runs a list of cases"
                    )));
                }
                let value = number(&key, &v)?;
                if let Some(field) = spec.gait.number_mut(g) {
                    *field = Some(value);
                }
            }
            Field::Integrator => {
                let name = text(&key, &v)?;
                spec.integrator = IntegratorKind::from_name(&name).ok_or_else(|| {
                    let names: Vec<&str> = IntegratorKind::ALL.iter().map(|k| k.name()).collect();
                    PyValueError::new_err(format!(
                        "integrator={name:?}: expected one of {}",
                        names.join(", ")
                    ))
                })?;
            }
            Field::Number("heading_deg") => spec.heading_deg = Some(number(&key, &v)?),
            Field::Number("dt_s") => spec.dt_s = Some(number(&key, &v)?),
            Field::Number("tolerance") => spec.tolerance = number(&key, &v)?,
            Field::FullDuration => spec.full_duration = switch(&key, &v)?,
            Field::Number(n) => *spec_number(&mut spec, n) = number(&key, &v)?,
            Field::SixDof => spec.six_dof = switch(&key, &v)?,
            Field::NoMunk => spec.munk_moment = !switch(&key, &v)?,
            Field::Tank => {
                spec.tank_size_m = Some(if v.is_instance_of::<PyString>() {
                    match text(&key, &v)?.as_str() {
                        "paper" => tursiops::rapier::Tank::paper().size_m,
                        other => {
                            return Err(PyValueError::new_err(format!(
                                "tank={other:?}: expected \"paper\" or (length, width, depth) in m"
                            )));
                        }
                    }
                } else {
                    numbers::<3>(&key, &v)?
                });
            }
            Field::InitialTwist => spec.initial_twist = numbers::<6>(&key, &v)?,
            Field::Hold | Field::HoldRpm => {
                let dict = v.cast::<pyo3::types::PyDict>().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "{key}: expected a dict of joint names to numbers, got {v}"
                    ))
                })?;
                for (name, value) in dict.iter() {
                    let joint = text(&key, &name)?;
                    let value = number(&format!("{key}[{joint:?}]"), &value)?;
                    let rpm = matches!(field, Field::HoldRpm);
                    spec.holds.push(tursiops::spec::HoldSpec {
                        joint,
                        angle_deg: (!rpm).then_some(value),
                        rate_rpm: rpm.then_some(value),
                    });
                }
            }
            Field::Record => {
                if v.is_instance_of::<PyString>() {
                    return Err(PyTypeError::new_err(format!(
                        "record: expected a list of column groups, got {v}"
                    )));
                }
                for item in v.try_iter()? {
                    match text(&key, &item?)?.as_str() {
                        "attitude" => record.attitude = true,
                        "joints" => record.joints = true,
                        "forces" => record.forces = true,
                        other => {
                            return Err(PyValueError::new_err(format!(
                                "record: {other:?}: expected \"attitude\", \"joints\" or \"forces\""
                            )));
                        }
                    }
                }
            }
        }
    }
    Ok((spec, record))
}
