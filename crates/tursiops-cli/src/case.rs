//! From flags to a validated simulation case.

use std::path::PathBuf;

use anyhow::bail;
use tursiops::gait::{Direction, GaitError, GaitOverrides};
use tursiops::hydro::ModelSpec;
use tursiops::rapier::Tank;
use tursiops::robot::Robot;
use tursiops::spec::{LoadedSpec, SimulationSpec};
use tursiops::{Simulation, SimulationResult};

use crate::args::{DirectionArg, GaitArgs, SetupArgs};
use crate::output::{RunRecord, angle_deg, num};
use crate::values::{ModelArg, TankArg};

pub fn load_robot(path: Option<&PathBuf>) -> anyhow::Result<Robot> {
    Ok(match path {
        Some(p) => Robot::load(p)?,
        None => Robot::dolphin()?,
    })
}

pub fn load_model_spec(model: &ModelArg) -> anyhow::Result<ModelSpec> {
    Ok(model.load()?)
}

pub fn positive(flag: &str, v: f64) -> anyhow::Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bail!("{flag} {}: must be a finite positive number", num(v))
    }
}

/// Refuses a `--duration` and `--dt` whose run would exceed the documented limits
/// ([`tursiops::MAX_STEPS`], [`tursiops::MAX_RECORDED_ROWS`]) before anything is allocated.
pub fn check_size(duration_s: f64, dt_s: f64) -> anyhow::Result<()> {
    if let Err(e) = tursiops::simulation_size(duration_s, dt_s, 10) {
        let reason = match e {
            tursiops::Error::InvalidValue { reason, .. } => reason,
            e => e.to_string(),
        };
        bail!(
            "--duration {} with --dt {}: {reason}",
            num(duration_s),
            num(dt_s)
        );
    }
    Ok(())
}

impl SetupArgs {
    /// The robot and the model file these flags name.
    pub fn load(&self) -> anyhow::Result<(Robot, ModelSpec)> {
        Ok((
            load_robot(self.robot.as_ref())?,
            load_model_spec(&self.model)?,
        ))
    }
}

/// The gait settings the flags carry and the gait-file key of each: one table, read both
/// ways (a flag's value into its key, a library error's key back to its flag).
const GAIT_FLAGS: [(&str, &str); 13] = [
    ("pattern", "--pattern"),
    ("direction", "--direction"),
    ("caudal_frequency_hz", "--caudal-freq"),
    ("caudal_amplitude_deg", "--caudal-amp-deg"),
    ("caudal_bias_deg", "--caudal-bias-deg"),
    ("pectoral_frequency_hz", "--freq"),
    ("flap_amplitude_deg", "--flap-amp-deg"),
    ("swing_amplitude_deg", "--swing-amp-deg"),
    ("outer_amplitude_ratio", "--outer-ratio"),
    ("pectoral_phase_deg", "--phase-deg"),
    ("pectoral_posture_deg", "--posture-deg"),
    ("head_offset_deg", "--head-deg"),
    ("ramp_s", "--ramp"),
];

/// The flag that sets gait-file key `key` (the key itself for one no flag sets).
fn flag_of(key: &str) -> &str {
    GAIT_FLAGS
        .iter()
        .find(|(k, _)| *k == key)
        .map_or(key, |(_, f)| f)
}

/// A gait error about the flags' layer, in the flags' words.
fn flag_error(e: GaitError) -> anyhow::Error {
    match e {
        GaitError::InvalidValue { key, value, reason } => {
            anyhow::anyhow!("{} {value}: {reason}", flag_of(&key))
        }
        e => e.into(),
    }
}

/// The spec fields the flags set that are not gait keys, and their flags.
const SPEC_FLAGS: [(&str, &str); 11] = [
    ("tolerance", "--tolerance"),
    ("holds", "--hold"),
    ("heading_deg", "--heading-deg"),
    ("duration_s", "--duration"),
    ("dt_s", "--dt"),
    ("rtol", "--rtol"),
    ("atol", "--atol"),
    ("initial_twist", "--initial-twist"),
    ("tank", "--tank"),
    ("tank_size_m", "--tank"),
    ("control_rate_hz", "--control-rate"),
];

/// A library error about a spec field or a gait key of the flags' layer, in the flags'
/// words (`--dt 0.5: ...`); any other error as it is.
pub fn spec_error(e: tursiops::Error) -> anyhow::Error {
    match e {
        tursiops::Error::InvalidValue { key, value, reason } => {
            // `initial_twist[2]` is the field `initial_twist`.
            let field = key.split('[').next().unwrap_or(&key);
            match SPEC_FLAGS.iter().find(|(k, _)| *k == field) {
                Some((_, flag)) => anyhow::anyhow!("{flag} {value}: {reason}"),
                None => tursiops::Error::InvalidValue { key, value, reason }.into(),
            }
        }
        tursiops::Error::Gait(e) => flag_error(e),
        e => e.into(),
    }
}

impl GaitArgs {
    /// The simulation these flags describe (the swept `--freq` and `--head-deg` aside),
    /// as the library's spec.
    pub fn spec(&self) -> SimulationSpec {
        SimulationSpec {
            robot: self.setup.robot.clone(),
            model: self.setup.model.clone(),
            gait_file: self.gait.clone(),
            gait: self.overrides(),
            integrator: self.integrator.kind(),
            rtol: self.rtol,
            atol: self.atol,
            duration_s: self.duration_s,
            dt_s: self.dt_s,
            tolerance: self.tolerance,
            full_duration: self.full_duration,
            six_dof: self.six_dof,
            munk_moment: !self.no_munk,
            initial_twist: self.initial_twist.map_or([0.0; 6], |t| t.0),
            tank_size_m: self.tank.map(|t| match t {
                TankArg::Paper => Tank::paper().size_m,
                TankArg::Size(size_m) => size_m,
            }),
            holds: self.hold.clone().map(|h| h.0).unwrap_or_default(),
            ..SimulationSpec::default()
        }
    }

    /// The gait settings of these flags as one layer over the files' (the swept `--freq`
    /// and `--head-deg` are set per case).
    pub fn overrides(&self) -> GaitOverrides {
        GaitOverrides {
            pattern: self.pattern,
            direction: self.direction.map(|d| match d {
                DirectionArg::Left => Direction::Left,
                DirectionArg::Right => Direction::Right,
            }),
            caudal_frequency_hz: self.caudal_freq_hz,
            caudal_amplitude_deg: self.caudal_amp_deg,
            caudal_bias_deg: self.caudal_bias_deg,
            flap_amplitude_deg: self.flap_amp_deg,
            swing_amplitude_deg: self.swing_amp_deg,
            outer_amplitude_ratio: self.outer_ratio,
            pectoral_phase_deg: self.phase_deg,
            pectoral_posture_deg: self.posture_deg,
            ramp_s: self.ramp_s,
            ..GaitOverrides::default()
        }
    }
}

/// Everything a simulating subcommand needs, validated: the library's loaded spec, its
/// gait parameters this case's (a sweep's cases differ in them).
#[derive(Clone)]
pub struct Case {
    pub loaded: LoadedSpec,
}

impl std::ops::Deref for Case {
    type Target = LoadedSpec;
    fn deref(&self) -> &LoadedSpec {
        &self.loaded
    }
}

impl std::ops::DerefMut for Case {
    fn deref_mut(&mut self) -> &mut LoadedSpec {
        &mut self.loaded
    }
}

/// The one case of a command that runs one: `--freq` and `--head-deg` with one value each.
pub fn single(lists: &Lists) -> anyhow::Result<(f64, f64)> {
    if lists.freq_hz.len() > 1 || lists.head_deg.len() > 1 {
        bail!(
            "simulate runs one case; use `tursiops sweep` for a comma list of --freq or --head-deg"
        );
    }
    Ok((lists.freq_hz[0], lists.head_deg[0]))
}

/// The swept values of `--freq` and `--head-deg` (one value each for a single run).
pub struct Lists {
    pub freq_hz: Vec<f64>,
    pub head_deg: Vec<f64>,
}

/// Builds the base case and the value lists from the flags.
pub fn case(a: &GaitArgs) -> anyhow::Result<(Case, Lists)> {
    case_of(a, a.spec())
}

/// As [`case`], from `spec` (these flags' spec, with what a command adds to it).
pub fn case_of(a: &GaitArgs, spec: SimulationSpec) -> anyhow::Result<(Case, Lists)> {
    // Files read and every value checked by the library's spec, its errors in the
    // flags' words.
    let loaded = spec.load().map_err(spec_error)?;
    let (duration_s, model) = (spec.duration_s, &loaded.model);
    let params = loaded.gait.params;
    // The layers again, for where a setting came from (the spec has checked them).
    let model_layer = match &model.gait_defaults {
        Some(g) => GaitOverrides::from_table(g, model.path())?,
        None => GaitOverrides::default(),
    };
    let file_layer = match &a.gait {
        Some(p) => GaitOverrides::load(p)?,
        None => GaitOverrides::default(),
    };
    let model_path = model.path().to_path_buf();
    // Where a setting came from, for a message about it: its flag, else the file that set
    // it; `None` for a built-in default.
    let source = |key: &str, flag: Option<f64>| -> Option<String> {
        match (flag, &a.gait) {
            (Some(v), _) => Some(format!("{} {}", flag_of(key), num(v))),
            (None, Some(g)) if file_layer.value(key).is_some() => {
                Some(format!("{}: {key}", g.display()))
            }
            _ if model_layer.value(key).is_some() => {
                Some(format!("{}: {key}", model_path.display()))
            }
            _ => None,
        }
    };
    // A ramp someone asked for that outlasts the run.
    if params.ramp_s > duration_s
        && let Some(from) = source("ramp_s", a.ramp_s)
    {
        bail!(
            "{from}: longer than the run (--duration {} s): the gait would never reach its amplitudes",
            num(duration_s)
        );
    }
    let freq_hz = match &a.freq {
        Some(v) => v.clone(),
        None => vec![params.pectoral_frequency_hz],
    };
    let head_deg = match &a.head_deg {
        Some(v) => v.clone(),
        None => vec![angle_deg(params.head_offset_rad)],
    };
    // A fin frequency given on the command line whose one cycle outlasts the run.
    if let Some(f) = a
        .freq
        .iter()
        .flatten()
        .find(|&&f| f > 0.0 && 1.0 / f > duration_s)
    {
        let cycle = 1.0 / f;
        bail!(
            "--freq {}: one fin cycle takes {} s, longer than the run (--duration {} s)",
            num(*f),
            if cycle >= 1e7 {
                format!("{cycle:.3e}")
            } else {
                format!("{cycle:.3}")
            },
            num(duration_s)
        );
    }
    let base = Case { loaded };
    // Validate every combination against the robot now, so that errors name the values
    // (the files' values were checked where they were read).
    for &f in &freq_hz {
        for &h in &head_deg {
            base.with(f, h).check()?;
        }
    }
    Ok((base, Lists { freq_hz, head_deg }))
}

impl Case {
    /// This case at pectoral frequency `freq_hz` and head offset `head_deg`.
    #[must_use]
    pub fn with(&self, freq_hz: f64, head_deg: f64) -> Case {
        let mut c = self.clone();
        let p = &mut c.loaded.gait.params;
        p.pectoral_frequency_hz = freq_hz;
        p.head_offset_rad = if p.pattern.uses_head() {
            head_deg.to_radians()
        } else {
            0.0
        };
        c
    }

    /// The library's checks of a single case before it runs (a gait the robot's joints
    /// can follow, its fin frequency in range, a fixed time step that resolves it), with
    /// their keys named as the flags that set them.
    pub fn check(&self) -> anyhow::Result<()> {
        tursiops::pattern_gait(&self.robot, self.gait.params, &self.gait.joints)
            .map_err(flag_error)?;
        self.simulation()?.check().map_err(spec_error)?;
        Ok(())
    }

    pub fn run(&self) -> anyhow::Result<SimulationResult> {
        Ok(self.simulation()?.run()?)
    }

    /// The linearised cycle-averaged dynamics about this case's steady state.
    pub fn stability(&self) -> anyhow::Result<tursiops::Stability> {
        match self.simulation()?.stability() {
            Err(tursiops::Error::InvalidValue { key, reason, .. }) if key == "dynamics" => {
                bail!("--six-dof: {reason}")
            }
            s => Ok(s?),
        }
    }

    /// The case's simulation at `--control-rate` (checked), recording `record`: what the
    /// closed-loop commands and a stepped run start from.
    pub fn controlled_simulation(
        &self,
        control_rate_hz: f64,
        record: tursiops::Record,
    ) -> anyhow::Result<Simulation> {
        let sim = self
            .simulation()?
            .control_rate_hz(control_rate_hz)
            .record(record);
        sim.check().map_err(spec_error)?;
        Ok(sim)
    }

    pub fn simulation(&self) -> anyhow::Result<Simulation> {
        Ok(self.loaded.simulation()?)
    }

    pub fn record(&self, r: &SimulationResult) -> RunRecord {
        self.summary(&self.gait.params, r)
    }
}
