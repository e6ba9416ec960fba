//! A simulation described as data: [`SimulationSpec`] names the robot, the force model and
//! the gait in layers, and the integrator, duration, step, initial state and control
//! rate. The command line, calibration and the Python package build their simulations
//! from it, so that a setting means the same wherever it is given.
//!
//! The gait is layered: the built-in defaults ([`GaitParams::default`]), then the
//! model's `[gait_defaults]`, then the gait file, then [`SimulationSpec::gait`], each
//! layer a [`GaitOverrides`] (the one reader of the gait keys).
//!
//! ```
//! use tursiops::spec::SimulationSpec;
//! use tursiops::Pattern;
//! let mut spec = SimulationSpec::default();
//! spec.gait.pattern = Some(Pattern::HeadOffset);
//! spec.gait.head_offset_deg = Some(20.0);
//! spec.duration_s = 30.0;
//! let loaded = spec.load()?;
//! assert_eq!(loaded.gait.params.pattern, Pattern::HeadOffset);
//! let result = loaded.simulation()?.run()?;
//! assert!(result.metrics.yaw_rate_rad_s > 0.0); // head to the left: turning left
//!
//! // The same spec as TOML (or JSON): every field optional.
//! let spec: SimulationSpec = toml::from_str("duration_s = -1.0")?;
//! assert!(spec.validate().is_err());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use tursiops_dynamics::{DynamicsOptions, IntegratorKind};
use tursiops_gait::{GaitOverrides, GaitParams, GaitSpec};
use tursiops_hydro::ModelSpec;
use tursiops_robot::{JointId, Robot, shown_number, shown_text};

use tursiops_gait::Pattern;
use tursiops_metrics::heading_response;

use crate::control::{HeadingController, HeadingGains};
use crate::{Error, JointHold, Simulation, SimulationResult};

/// Where the force model comes from.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum ModelSource {
    /// The embedded, calibrated default (`models/paper-quasi-steady.toml`); written `"paper"`.
    #[default]
    Paper,
    /// No fluid forces at all; written `"none"`.
    None,
    /// A model file; written as its path.
    File(PathBuf),
}

impl ModelSource {
    /// `"paper"`, `"none"`, or anything else as a file's path (as `--model` takes it).
    #[must_use]
    pub fn from_name(s: &str) -> ModelSource {
        match s {
            "paper" => ModelSource::Paper,
            "none" => ModelSource::None,
            path => ModelSource::File(PathBuf::from(path)),
        }
    }

    /// The model file it names, if it names one.
    #[must_use]
    pub fn file(&self) -> Option<&Path> {
        match self {
            ModelSource::File(p) => Some(p),
            _ => None,
        }
    }

    /// Reads the model.
    ///
    /// # Errors
    /// [`Error::Hydro`] for a file that cannot be read or is not a valid model.
    pub fn load(&self) -> Result<ModelSpec, Error> {
        Ok(match self {
            ModelSource::Paper => ModelSpec::paper()?,
            ModelSource::None => ModelSpec::none(),
            ModelSource::File(p) => ModelSpec::load(p)?,
        })
    }
}

impl std::fmt::Display for ModelSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelSource::Paper => f.write_str("paper"),
            ModelSource::None => f.write_str("none"),
            ModelSource::File(p) => write!(f, "{}", p.display()),
        }
    }
}

impl Serialize for ModelSource {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ModelSource::Paper => s.serialize_str("paper"),
            ModelSource::None => s.serialize_str("none"),
            ModelSource::File(p) => p.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for ModelSource {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<ModelSource, D::Error> {
        Ok(ModelSource::from_name(&String::deserialize(d)?))
    }
}

/// Integrators by name (`"rk4"`, `"euler"`, `"dopri5"`, `"rapier"`), as
/// [`IntegratorKind::name`] spells them; Dormand-Prince's tolerances are the spec's own.
mod integrator_name {
    use serde::{Deserialize, Deserializer, Serializer};
    use tursiops_dynamics::IntegratorKind;

    pub fn serialize<S: Serializer>(k: &IntegratorKind, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(k.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<IntegratorKind, D::Error> {
        let name = String::deserialize(d)?;
        IntegratorKind::from_name(&name).ok_or_else(|| {
            let names: Vec<&str> = IntegratorKind::ALL.iter().map(|k| k.name()).collect();
            serde::de::Error::custom(format!(
                "integrator {name:?}: expected one of {}",
                names.join(", ")
            ))
        })
    }
}

/// A simulation as data (serde: TOML or JSON, every field optional). Build it with
/// [`load`](SimulationSpec::load) and [`LoadedSpec::simulation`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSpec {
    /// The robot: a `*.hydro.toml` (naming its URDF) or a `*.urdf` with a sibling
    /// `*.hydro.toml`; `None` for the embedded dolphin.
    pub robot: Option<PathBuf>,
    /// The force model (default: the embedded `paper` model, or the robot's own where
    /// its hydro file names one with the key `model`, as the REMUS 100's does).
    pub model: ModelSource,
    /// A gait file, layered over the model's `[gait_defaults]`.
    pub gait_file: Option<PathBuf>,
    /// Gait settings over the files' (the last layer).
    pub gait: GaitOverrides,
    /// The integrator (default RK4).
    #[serde(with = "integrator_name")]
    pub integrator: IntegratorKind,
    /// Relative tolerance of Dormand-Prince (default 1e-8).
    pub rtol: f64,
    /// Absolute tolerance of Dormand-Prince (default 1e-10).
    pub atol: f64,
    /// Simulated duration, s (default 300).
    pub duration_s: f64,
    /// Fixed time step, s. `None` (the default) takes the largest RK4 or Euler step a
    /// step-halving check accepts for `tolerance` (see [`Simulation::tolerance`]); a
    /// closed-loop run (`heading_deg`) then takes 1 ms.
    pub dt_s: Option<f64>,
    /// Relative error of the turning metrics to aim for (default
    /// [`DEFAULT_TOLERANCE`](crate::DEFAULT_TOLERANCE), 1e-4): it picks the step when
    /// `dt_s` is `None` and tells when a run has settled.
    pub tolerance: f64,
    /// Integrate the whole duration instead of stopping once the metrics have settled to
    /// the tolerance (see [`Simulation::full_duration`]).
    pub full_duration: bool,
    /// Full 6-DOF motion instead of the paper's planar surge-sway-yaw model (eq. 50).
    pub six_dof: bool,
    /// The Munk moment in the rotational equations (default on; off is the paper's
    /// truncated eq. 48).
    pub munk_moment: bool,
    /// Initial body-frame twist `[u, v, w, p, q, r]`, m/s and rad/s (default at rest).
    pub initial_twist: [f64; 6],
    /// Tank walls (the rapier integrator only): inner length, width and depth, m, centred
    /// on the start point; the paper's tank is `[6.0, 4.0, 1.5]`.
    pub tank_size_m: Option<[f64; 3]>,
    /// Controller calls per second (default 50).
    pub control_rate_hz: f64,
    /// Turn to this world heading and hold it, degrees counter-clockwise from the start
    /// heading's x axis, under the [`HeadingController`] (which moves the head and the
    /// pectoral fins, with the gait's fin stroke, over the gait's caudal beat); `None`
    /// (the default) runs the gait open loop.
    pub heading_deg: Option<f64>,
    /// Joints held from the start, whatever the gait does with them (see
    /// [`Simulation::hold`]): a rudder at an angle, a propeller at a rate.
    pub holds: Vec<HoldSpec>,
}

/// A joint held from the start: at `angle_deg` or turning at `rate_rpm` (one of them).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HoldSpec {
    /// The joint's name in the URDF.
    pub joint: String,
    /// The angle to hold, deg.
    pub angle_deg: Option<f64>,
    /// The rate to turn at, rev/min (a continuous joint).
    pub rate_rpm: Option<f64>,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            robot: None,
            model: ModelSource::Paper,
            gait_file: None,
            gait: GaitOverrides::default(),
            integrator: IntegratorKind::Rk4,
            rtol: 1e-8,
            atol: 1e-10,
            duration_s: 300.0,
            dt_s: None,
            tolerance: crate::DEFAULT_TOLERANCE,
            full_duration: false,
            six_dof: false,
            munk_moment: true,
            initial_twist: [0.0; 6],
            tank_size_m: None,
            control_rate_hz: crate::DEFAULT_CONTROL_RATE_HZ,
            heading_deg: None,
            holds: Vec::new(),
        }
    }
}

/// A [`SimulationSpec`] with its files read and every value checked.
#[derive(Clone, Debug)]
pub struct LoadedSpec {
    /// The spec it came from.
    pub spec: SimulationSpec,
    /// The robot.
    pub robot: Robot,
    /// The force model.
    pub model: ModelSpec,
    /// The gait, every layer applied.
    pub gait: GaitSpec,
    /// The integrator, Dormand-Prince with the spec's tolerances.
    pub integrator: IntegratorKind,
    /// The files read (robot, model, gait), which a program should never write over.
    pub files: Vec<PathBuf>,
}

/// The step of a closed-loop run when the spec fixes none, s.
pub const CLOSED_LOOP_DT_S: f64 = 1e-3;

/// An invalid value of a spec field.
fn invalid(key: &str, v: f64, reason: &str) -> Error {
    Error::InvalidValue {
        key: key.into(),
        value: shown_number(v),
        reason: reason.into(),
    }
}

/// A positive, finite value of field `key`.
fn positive(key: &str, v: f64) -> Result<f64, Error> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(key, v, "must be a finite positive number"))
    }
}

/// The gait of `model` over the built-in defaults: its `[gait_defaults]` read by
/// [`GaitOverrides`], the one reader of the gait keys.
///
/// # Errors
/// [`Error::Gait`] for a `[gait_defaults]` key that is unknown or out of its range.
pub fn model_gait(model: &ModelSpec) -> Result<GaitSpec, Error> {
    let layer = match &model.gait_defaults {
        Some(g) => GaitOverrides::from_table(g, model.path())?,
        None => GaitOverrides::default(),
    };
    Ok(layer.apply(GaitSpec::default(), Some(model.path()))?)
}

impl SimulationSpec {
    /// Reads the files and checks every value, as [`load`](SimulationSpec::load) does.
    ///
    /// # Errors
    /// As [`load`](SimulationSpec::load).
    pub fn validate(&self) -> Result<(), Error> {
        self.load().map(|_| ())
    }

    /// The gait layers over the model's: the gait file's, if any, then
    /// [`gait`](SimulationSpec::gait). Errors from the last layer are
    /// [`GaitError::InvalidValue`](tursiops_gait::GaitError::InvalidValue) keyed by the
    /// gait-file key.
    fn layered_gait(&self, model: &ModelSpec) -> Result<GaitSpec, Error> {
        let mut gait = model_gait(model)?;
        if let Some(p) = &self.gait_file {
            gait = GaitOverrides::load(p)?.apply(gait, Some(p))?;
        }
        Ok(self.gait.apply(gait, None)?)
    }

    /// A positive duration and step, the step at most the duration, positive tolerances.
    fn check_numbers(&self) -> Result<(), Error> {
        let duration_s = positive("duration_s", self.duration_s)?;
        if let Some(dt_s) = self.dt_s {
            let dt_s = positive("dt_s", dt_s)?;
            if dt_s > duration_s {
                return Err(invalid(
                    "dt_s",
                    dt_s,
                    &format!("longer than duration_s {}", shown_number(duration_s)),
                ));
            }
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(invalid(
                "tolerance",
                self.tolerance,
                "must be between 0 and 1",
            ));
        }
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        Ok(())
    }

    /// Reads the robot, model and gait files, layers the gait, and checks every value:
    /// a positive duration and step (the step at most the duration, the run within
    /// [`MAX_STEPS`](crate::MAX_STEPS)), the model buildable on the robot, the gait within
    /// the robot's joint limits, and everything [`Simulation::check`] checks. Errors name
    /// the spec's field (`duration_s`, `dt_s`, ...) or the file and key.
    ///
    /// # Errors
    /// The first problem found.
    pub fn load(&self) -> Result<LoadedSpec, Error> {
        // The spec's own numbers before any file is read.
        self.check_numbers()?;
        let robot = match &self.robot {
            Some(p) => Robot::load(p)?,
            None => Robot::dolphin()?,
        };
        // The default stands for the robot's own model where its hydro file names one.
        let own = match (&self.model, robot.model_path()) {
            (ModelSource::Paper, Some(p)) => Some(p.to_path_buf()),
            _ => None,
        };
        let model = match &own {
            Some(p) => ModelSpec::load(p)?,
            None => self.model.load()?,
        };
        let mut files: Vec<PathBuf> = Vec::new();
        files.extend(self.robot.iter().cloned());
        files.extend(robot.files().iter().cloned());
        files.extend(self.gait_file.iter().cloned());
        files.extend(self.model.file().map(Path::to_path_buf));
        files.extend(own);
        let mut loaded = self.load_with(robot, model)?;
        loaded.files = files;
        Ok(loaded)
    }

    /// As [`load`](SimulationSpec::load), with a robot and model already in hand (built
    /// in code, or a model being calibrated) instead of the spec's `robot` and `model`;
    /// the gait file, if any, is still read.
    ///
    /// # Errors
    /// As [`load`](SimulationSpec::load).
    pub fn load_with(&self, robot: Robot, model: ModelSpec) -> Result<LoadedSpec, Error> {
        self.check_numbers()?;
        model.build(&robot)?;
        let gait = self.layered_gait(&model)?;
        let integrator = match self.integrator {
            IntegratorKind::Dopri5 { .. } => IntegratorKind::Dopri5 {
                rtol: self.rtol,
                atol: self.atol,
            },
            other => other,
        };
        let loaded = LoadedSpec {
            spec: self.clone(),
            robot,
            model,
            gait,
            integrator,
            files: self.gait_file.iter().cloned().collect(),
        };
        loaded.check()?;
        Ok(loaded)
    }
}

impl LoadedSpec {
    /// The checks of a built simulation: the library's own ([`Simulation::check`]) and
    /// the gait against the robot's joints.
    fn check(&self) -> Result<(), Error> {
        self.simulation_with(self.gait.params)?.check()?;
        crate::simulation::pattern_gait(&self.robot, self.gait.params, &self.gait.joints)?;
        if let Some(deg) = self.spec.heading_deg {
            self.check_heading(deg)?;
        }
        Ok(())
    }

    /// A heading within half a turn, no pattern or head offset for the controller to
    /// ignore, at least ten controller calls, and a robot the controller can drive.
    fn check_heading(&self, deg: f64) -> Result<(), Error> {
        if !deg.is_finite() {
            return Err(invalid("heading_deg", deg, "must be finite"));
        }
        if deg.abs() > 180.0 {
            let same = (deg + 180.0).rem_euclid(360.0) - 180.0;
            return Err(invalid(
                "heading_deg",
                deg,
                &format!(
                    "outside -180..180 (the same heading is {})",
                    shown_number(same)
                ),
            ));
        }
        if let Some(reason) = self.ignored_by_controller() {
            return Err(invalid(
                "heading_deg",
                deg,
                &format!("{reason}; leave out the pattern and head offset"),
            ));
        }
        let rate = self.spec.control_rate_hz;
        let duration = self.spec.duration_s;
        if rate * duration < 10.0 {
            return Err(invalid(
                "control_rate_hz",
                rate,
                &format!(
                    "fewer than ten controller calls in the {} s run; at least {} Hz",
                    shown_number(duration),
                    // Rounded up to three decimals, so that the rate shown is enough.
                    shown_number((10_000.0 / duration).ceil() / 1000.0)
                ),
            ));
        }
        self.heading_controller(0.0)?;
        Ok(())
    }

    /// Why a controller that steers with the head and the pectoral fins (the heading and
    /// waypoint controllers) would ignore this gait's pattern or head offset, if it would:
    /// only straight swimming with the head straight leaves them to it.
    #[must_use]
    pub fn ignored_by_controller(&self) -> Option<String> {
        let p = &self.gait.params;
        (p.pattern != Pattern::Straight || p.head_offset_rad != 0.0).then(|| {
            format!(
                "the controller steers with the head and the pectoral fins itself, so pattern {} with a head offset of {} deg would be ignored",
                p.pattern,
                shown_number(rounded_deg(p.head_offset_rad))
            )
        })
    }

    /// The heading controller to `target_rad` on this robot, with the spec's joint names
    /// and fin stroke.
    ///
    /// # Errors
    /// [`Error::Gait`] when the robot lacks the joints the controller drives.
    pub fn heading_controller(&self, target_rad: f64) -> Result<HeadingController, Error> {
        Ok(HeadingController::with_joints(
            &self.robot,
            target_rad,
            HeadingGains::default(),
            &self.gait.joints,
            self.gait.params,
        )?)
    }

    /// The open-loop record of a run of `params` (the spec's gait, or a sweep's case of
    /// it) that ended in `result`.
    #[must_use]
    pub fn summary(&self, params: &GaitParams, result: &SimulationResult) -> RunSummary {
        let m = &result.metrics;
        let finite = |v: f64| v.is_finite().then_some(v);
        RunSummary {
            pattern: params.pattern.label().to_string(),
            direction: params.direction.label().to_string(),
            model: self.model.name.clone(),
            integrator: self.integrator.name().to_string(),
            pectoral_frequency_hz: params.pectoral_frequency_hz,
            head_offset_deg: head_deg(params),
            yaw_rate_rad_s: m.yaw_rate_rad_s,
            radius_m: finite(m.radius_m),
            radius_bl: finite(m.radius_bl),
            speed_m_s: m.speed_m_s,
            surge_m_s: m.surge_m_s,
            time_to_90_deg_s: m.time_to_90_deg_s,
            tactical_diameter_m: m.tactical_diameter_m,
            settled: m.settled,
            transient_s: m.transient_s,
            cycles: m.cycles,
            period_s: result.period_s,
            duration_s: result.duration_s,
            dt_s: result.step_s,
            estimated_error: result.estimated_error,
            kinetic_energy_start_j: result.kinetic_energy_start_j,
            kinetic_energy_end_j: result.kinetic_energy_end_j,
        }
    }

    /// The closed-loop record of a run to `heading_deg` that ended in `result`.
    #[must_use]
    pub fn heading_summary(&self, heading_deg: f64, result: &SimulationResult) -> HeadingSummary {
        let t = &result.trajectory;
        let target = heading_deg.to_radians();
        let h = heading_response(&t.t_s, &t.yaw_rad, target, HEADING_BAND_DEG.to_radians());
        let m = &result.metrics;
        HeadingSummary {
            model: self.model.name.clone(),
            integrator: self.integrator.name().to_string(),
            pectoral_frequency_hz: self.gait.params.pectoral_frequency_hz,
            speed_m_s: m.speed_m_s,
            surge_m_s: m.surge_m_s,
            duration_s: result.duration_s,
            dt_s: result.step_s,
            kinetic_energy_start_j: result.kinetic_energy_start_j,
            kinetic_energy_end_j: result.kinetic_energy_end_j,
            heading_target_deg: heading_deg,
            heading_error_deg: h.final_error_rad.to_degrees(),
            settling_time_s: h.settling_time_s,
            overshoot_deg: h.overshoot_rad.to_degrees(),
            clipped_commands: result.clipped.total(),
            control_rate_hz: self.spec.control_rate_hz,
        }
    }

    /// The record of a run of `params` that failed with `message`: its settings and the
    /// message.
    #[must_use]
    pub fn failure(&self, params: &GaitParams, message: &str) -> FailedRun {
        FailedRun {
            pattern: params.pattern.label().to_string(),
            direction: params.direction.label().to_string(),
            model: self.model.name.clone(),
            integrator: self.integrator.name().to_string(),
            pectoral_frequency_hz: params.pectoral_frequency_hz,
            head_offset_deg: head_deg(params),
            duration_s: self.spec.duration_s,
            dt_s: self.spec.dt_s,
            error: message.to_string(),
        }
    }

    /// Runs the spec, recording `record`: the gait open loop, or under the heading
    /// controller when the spec has a heading.
    ///
    /// # Errors
    /// As [`Simulation::run`].
    pub fn run(&self, record: crate::Record) -> Result<Outcome, Error> {
        self.run_as(record, false)
    }

    /// Runs the spec as a trajectory output does (`simulate --out`): the whole duration
    /// at [`Simulation::step_s`] (1 ms unless `dt_s`, rows at 100 Hz), the gait open loop
    /// or under the heading controller.
    ///
    /// # Errors
    /// As [`Simulation::run`].
    pub fn run_trajectory(&self, record: crate::Record) -> Result<Outcome, Error> {
        self.run_as(record, true)
    }

    fn run_as(&self, record: crate::Record, stepping: bool) -> Result<Outcome, Error> {
        let sim = self.simulation()?.record(record);
        match self.spec.heading_deg {
            None => {
                let result = if stepping {
                    sim.run_controlled(&mut ())?
                } else {
                    sim.run()?
                };
                Ok(Outcome {
                    summary: Summary::Open(self.summary(&self.gait.params, &result)),
                    result,
                })
            }
            Some(deg) => {
                let mut controller = self.heading_controller(deg.to_radians())?;
                let result = sim.run_controlled(&mut controller)?;
                Ok(Outcome {
                    summary: Summary::Heading(self.heading_summary(deg, &result)),
                    result,
                })
            }
        }
    }

    /// The simulation this spec describes.
    ///
    /// # Errors
    /// [`Error::Hydro`] when the model does not build on the robot (checked by
    /// [`SimulationSpec::load`]), [`Error::InvalidValue`] for tank walls in a build
    /// without the `rapier` feature.
    pub fn simulation(&self) -> Result<Simulation, Error> {
        self.simulation_with(self.gait.params)
    }

    /// The simulation with `params` in place of the spec's gait parameters (a sweep's
    /// case); the joint names stay the spec's.
    ///
    /// # Errors
    /// As [`simulation`](LoadedSpec::simulation).
    pub fn simulation_with(&self, params: GaitParams) -> Result<Simulation, Error> {
        let s = &self.spec;
        let sim = Simulation::new(self.robot.clone(), Box::new(self.model.build(&self.robot)?))
            .gait(params)
            .joint_names(self.gait.joints.clone())
            .integrator(self.integrator)
            .dynamics(DynamicsOptions {
                munk_moment: s.munk_moment,
                planar: !s.six_dof,
            })
            .initial_twist(s.initial_twist)
            .duration_s(s.duration_s)
            .tolerance(s.tolerance)
            .control_rate_hz(s.control_rate_hz);
        // A fixed step records its rows at 100 Hz (every step, for a step of 10 ms or more).
        let fixed = |sim: Simulation, dt: f64| {
            sim.dt_s(dt)
                .record_every(((0.01 / dt).round() as usize).max(1))
        };
        let mut sim = match (s.dt_s, s.heading_deg) {
            (Some(dt), _) => fixed(sim, dt),
            // A controller's interval is a whole number of steps: the 1 ms it was tuned at.
            (None, Some(_)) => fixed(sim, CLOSED_LOOP_DT_S),
            (None, None) => sim,
        }
        .full_duration(s.full_duration);
        for (joint, hold) in self.holds()? {
            sim = sim.hold(joint, hold);
        }
        self.with_tank(sim)
    }

    /// The spec's holds on this robot: each joint named once and known, exactly one of
    /// an angle (within the joint's limits) and a rate (a continuous joint, within a
    /// propeller's top rate), every number finite. Errors are keyed `holds[i].FIELD`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the hold.
    pub fn holds(&self) -> Result<Vec<(JointId, JointHold)>, Error> {
        let mut out = Vec::with_capacity(self.spec.holds.len());
        for (i, h) in self.spec.holds.iter().enumerate() {
            let key = |field: &str| format!("holds[{i}].{field}");
            let bad = |field: &str, value: String, reason: String| Error::InvalidValue {
                key: key(field),
                value,
                reason,
            };
            let shown_name = shown_text(&h.joint);
            let Ok(joint) = self.robot.joint_id(&h.joint) else {
                let names: Vec<&str> = self
                    .robot
                    .joints()
                    .iter()
                    .filter(|j| j.is_movable())
                    .map(|j| j.name.as_str())
                    .collect();
                return Err(bad(
                    "joint",
                    shown_name,
                    format!(
                        "no such joint in robot `{}` (its joints: {})",
                        shown_text(self.robot.name()),
                        names.join(", ")
                    ),
                ));
            };
            if self.spec.holds[..i].iter().any(|o| o.joint == h.joint) {
                return Err(bad("joint", shown_name, "is held twice".into()));
            }
            let j = &self.robot.joints()[joint.0];
            if !j.is_movable() {
                return Err(bad("joint", shown_name, "is a fixed joint".into()));
            }
            // A hold's value as `--hold` writes it: `rudder=10`, `propeller=1200rpm`.
            let held = |v: f64, unit: &str| format!("{shown_name}={}{unit}", shown_number(v));
            let hold = match (h.angle_deg, h.rate_rpm) {
                (Some(deg), None) => {
                    if !deg.is_finite() {
                        return Err(bad("angle_deg", held(deg, ""), "must be finite".into()));
                    }
                    if !j.within_limits(deg.to_radians()) {
                        let (lo, hi) = j.limits_rad().unwrap_or((0.0, 0.0));
                        return Err(bad(
                            "angle_deg",
                            held(deg, ""),
                            format!(
                                "outside the joint's limits, {} to {} deg",
                                shown_number(rounded_deg(lo)),
                                shown_number(rounded_deg(hi))
                            ),
                        ));
                    }
                    JointHold::Angle(deg.to_radians())
                }
                (None, Some(rpm)) => {
                    if !rpm.is_finite() {
                        return Err(bad("rate_rpm", held(rpm, "rpm"), "must be finite".into()));
                    }
                    if j.limits_rad().is_some() {
                        return Err(bad(
                            "rate_rpm",
                            held(rpm, "rpm"),
                            "has angle limits: hold it at an angle (a rate is for a continuous joint)".into(),
                        ));
                    }
                    let rate = rpm * std::f64::consts::TAU / 60.0;
                    if let Some(p) = self.robot.propeller().filter(|p| p.joint == joint)
                        && rate.abs() > p.max_rate_rad_s * (1.0 + 1e-12)
                    {
                        let top = p.max_rate_rad_s * 60.0 / std::f64::consts::TAU;
                        return Err(bad(
                            "rate_rpm",
                            held(rpm, "rpm"),
                            format!(
                                "faster than the propeller's top rate, {} rpm",
                                shown_number((top * 1e6).round() / 1e6)
                            ),
                        ));
                    }
                    JointHold::Rate(rate)
                }
                _ => {
                    return Err(bad(
                        "angle_deg",
                        "both or neither".into(),
                        "give exactly one of angle_deg and rate_rpm".into(),
                    ));
                }
            };
            out.push((joint, hold));
        }
        Ok(out)
    }

    #[cfg(feature = "rapier")]
    fn with_tank(&self, sim: Simulation) -> Result<Simulation, Error> {
        Ok(
            sim.tank(self.spec.tank_size_m.map(|size_m| tursiops_rapier::Tank {
                size_m,
                ..tursiops_rapier::Tank::paper()
            })),
        )
    }

    #[cfg(not(feature = "rapier"))]
    fn with_tank(&self, sim: Simulation) -> Result<Simulation, Error> {
        match self.spec.tank_size_m {
            None => Ok(sim),
            Some(_) => Err(Error::InvalidValue {
                key: "tank_size_m".into(),
                value: "walls".into(),
                reason:
                    "this build of tursiops has no rapier backend (enable the `rapier` feature)"
                        .into(),
            }),
        }
    }
}

/// The band a heading must enter for good to count as settled, degrees.
pub const HEADING_BAND_DEG: f64 = 3.0;

/// An angle in degrees as a user wrote it: `rad` converted and rounded to 1e-9 deg, so
/// that 30 deg reads `30`, not the `29.999999999999996` of the round trip through radians.
#[must_use]
pub fn rounded_deg(rad: f64) -> f64 {
    let deg = rad.to_degrees();
    let rounded = (deg * 1e9).round() / 1e9;
    if rounded.is_finite() { rounded } else { deg }
}

/// The head offset a run of `params` holds, deg: 0 for a pattern that holds the head
/// straight, whatever the parameter says.
fn head_deg(params: &GaitParams) -> f64 {
    if params.pattern.uses_head() {
        rounded_deg(params.head_offset_rad)
    } else {
        0.0
    }
}

/// What an open-loop run reports (the record `tursiops simulate --json` prints): the
/// case and its turning metrics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// `"straight"`, `"I"` ... `"IV"`.
    pub pattern: String,
    /// `"left"` or `"right"`.
    pub direction: String,
    /// The model's name.
    pub model: String,
    /// The integrator's name.
    pub integrator: String,
    /// Pectoral fin frequency, Hz.
    pub pectoral_frequency_hz: f64,
    /// Head offset, deg (0 for a pattern that holds the head straight).
    pub head_offset_deg: f64,
    /// Mean yaw rate over the steady cycles, rad/s.
    pub yaw_rate_rad_s: f64,
    /// Turning radius, m; `None` (JSON null) for a straight path.
    pub radius_m: Option<f64>,
    /// Turning radius in body lengths; `None` for a straight path.
    pub radius_bl: Option<f64>,
    /// Mean speed along the path, m/s.
    pub speed_m_s: f64,
    /// Signed mean surge: negative when the robot swims tail first, m/s.
    pub surge_m_s: f64,
    /// When the heading first changed by 90 deg, s; `None` if it never did.
    pub time_to_90_deg_s: Option<f64>,
    /// The path's distance across the start heading when the heading first changed by
    /// 180 deg, m; `None` if it never did.
    pub tactical_diameter_m: Option<f64>,
    /// Whether the yaw rate and speed settled (else the metrics are the run's last half).
    pub settled: bool,
    /// When the steady cycles begin, s.
    pub transient_s: f64,
    /// Cycles averaged.
    pub cycles: usize,
    /// The gait's cycle, s.
    pub period_s: f64,
    /// Simulated duration, s: the whole, or less for a run stopped once settled.
    pub duration_s: f64,
    /// Time step taken, s.
    pub dt_s: f64,
    /// The relative error of the turning metrics estimated by step halving; `None` for
    /// a fixed step.
    pub estimated_error: Option<f64>,
    /// Kinetic energy at the start, J.
    pub kinetic_energy_start_j: f64,
    /// Kinetic energy at the end, J.
    pub kinetic_energy_end_j: f64,
}

/// What a run under the heading controller reports: the closed-loop results only.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadingSummary {
    /// The model's name.
    pub model: String,
    /// The integrator's name.
    pub integrator: String,
    /// The frequency of the fins' stroke while the controller flaps them, Hz.
    pub pectoral_frequency_hz: f64,
    /// Mean speed over the run's settled part, m/s.
    pub speed_m_s: f64,
    /// Signed mean surge over the same part, m/s.
    pub surge_m_s: f64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Time step, s.
    pub dt_s: f64,
    /// Kinetic energy at the start, J.
    pub kinetic_energy_start_j: f64,
    /// Kinetic energy at the end, J.
    pub kinetic_energy_end_j: f64,
    /// The target heading, deg.
    pub heading_target_deg: f64,
    /// Target minus final heading, the short way, deg.
    pub heading_error_deg: f64,
    /// When the heading entered the [`HEADING_BAND_DEG`] band for good; `None` if it
    /// never did.
    pub settling_time_s: Option<f64>,
    /// The largest excursion past the target, deg.
    pub overshoot_deg: f64,
    /// Commands clipped to the joints' limits.
    pub clipped_commands: u64,
    /// Controller calls per second.
    pub control_rate_hz: f64,
}

/// The record of a run that failed: its settings and the message.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailedRun {
    /// `"straight"`, `"I"` ... `"IV"`.
    pub pattern: String,
    /// `"left"` or `"right"`.
    pub direction: String,
    /// The model's name.
    pub model: String,
    /// The integrator's name.
    pub integrator: String,
    /// Pectoral fin frequency, Hz.
    pub pectoral_frequency_hz: f64,
    /// Head offset, deg.
    pub head_offset_deg: f64,
    /// The duration asked for, s.
    pub duration_s: f64,
    /// The fixed time step, s; `None` for a step chosen by the tolerance.
    pub dt_s: Option<f64>,
    /// Why it failed, one line.
    pub error: String,
}

/// A run's record: open loop or closed loop (serialised as the one it is).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Summary {
    /// The gait open loop.
    Open(RunSummary),
    /// Under the heading controller.
    Heading(HeadingSummary),
}

/// A finished run of a spec: its record and the run itself.
#[derive(Debug)]
pub struct Outcome {
    /// The record.
    pub summary: Summary,
    /// The trajectory, metrics and cost.
    pub result: SimulationResult,
}
