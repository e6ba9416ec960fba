//! From flags to a validated simulation case.

use std::path::PathBuf;

use anyhow::bail;
use tursiops::dynamics::{DynamicsOptions, IntegratorKind};
use tursiops::gait::{Direction, GaitParams, GaitSpec, JointNames, PatternGait};
use tursiops::hydro::{ForceModel, ModelSpec};
use tursiops::rapier::Tank;
use tursiops::robot::Robot;
use tursiops::{Simulation, SimulationResult};

use crate::args::{DirectionArg, GaitArgs, IntegratorArg, SetupArgs};
use crate::output::{RunRecord, angle_deg, finite, num};
use crate::values::{ModelArg, TankArg};

pub fn load_robot(path: Option<&PathBuf>) -> anyhow::Result<Robot> {
    Ok(match path {
        Some(p) => Robot::load(p)?,
        None => Robot::dolphin()?,
    })
}

pub fn load_model_spec(model: &ModelArg) -> anyhow::Result<ModelSpec> {
    Ok(match model {
        ModelArg::Paper => ModelSpec::paper()?,
        ModelArg::None => ModelSpec::none(),
        ModelArg::File(p) => ModelSpec::load(p)?,
    })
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

/// Everything a simulating subcommand needs, validated.
#[derive(Clone)]
pub struct Case {
    pub robot: Robot,
    pub model: ModelSpec,
    pub params: GaitParams,
    pub joints: JointNames,
    pub integrator: IntegratorKind,
    pub integrator_name: &'static str,
    pub dynamics: DynamicsOptions,
    pub twist: [f64; 6],
    pub tank: Option<Tank>,
    pub duration_s: f64,
    pub dt_s: f64,
    /// The files this case read (never written over).
    pub inputs: Vec<PathBuf>,
}

/// The swept values of `--freq` and `--head-deg` (one value each for a single run).
pub struct Lists {
    pub freq_hz: Vec<f64>,
    pub head_deg: Vec<f64>,
}

/// Builds the base case and the value lists from the flags.
pub fn case(a: &GaitArgs) -> anyhow::Result<(Case, Lists)> {
    let (robot, model) = a.setup.load()?;
    model.build(&robot)?;
    // Gait parameters: defaults, then the model's calibrated `[gait_defaults]`, then a gait
    // file, then flags.
    let mut base = GaitParams::default();
    if let Some(g) = &model.gait_defaults {
        base = GaitSpec::from_table(g, model.path(), base)?.params;
    }
    let (mut params, joints) = match &a.gait {
        Some(p) => {
            let spec = GaitSpec::load_over(p, base)?;
            (spec.params, spec.joints)
        }
        None => (base, JointNames::default()),
    };
    if let Some(p) = a.pattern {
        params.pattern = p;
    }
    if let Some(d) = a.direction {
        params.direction = match d {
            DirectionArg::Left => Direction::Left,
            DirectionArg::Right => Direction::Right,
        };
    }
    let duration_s = positive("--duration", a.duration_s)?;
    let dt_s = positive("--dt", a.dt_s)?;
    if dt_s > duration_s {
        bail!(
            "--dt {}: longer than --duration {}",
            num(dt_s),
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
    if let Some(v) = a.caudal_freq_hz {
        params.caudal_frequency_hz = positive("--caudal-freq", v)?;
    }
    // Each flag checked in its own units, so that the message names what was typed.
    let set = |flag: &str, v: Option<f64>, target: &mut f64, scale: f64, amplitude: bool| {
        if let Some(v) = v {
            if !v.is_finite() || (amplitude && v < 0.0) {
                bail!(
                    "{flag} {}: must be finite{}",
                    num(v),
                    if amplitude { " and not negative" } else { "" }
                );
            }
            *target = v * scale;
        }
        Ok(())
    };
    let rad = std::f64::consts::PI / 180.0;
    set(
        "--caudal-amp-deg",
        a.caudal_amp_deg,
        &mut params.caudal_amplitude_rad,
        rad,
        true,
    )?;
    set(
        "--caudal-bias-deg",
        a.caudal_bias_deg,
        &mut params.caudal_bias_rad,
        rad,
        false,
    )?;
    set(
        "--flap-amp-deg",
        a.flap_amp_deg,
        &mut params.flap_amplitude_rad,
        rad,
        true,
    )?;
    set(
        "--swing-amp-deg",
        a.swing_amp_deg,
        &mut params.swing_amplitude_rad,
        rad,
        true,
    )?;
    set(
        "--posture-deg",
        a.posture_deg,
        &mut params.pectoral_posture_rad,
        rad,
        false,
    )?;
    set(
        "--phase-deg",
        a.phase_deg,
        &mut params.pectoral_phase_rad,
        rad,
        false,
    )?;
    set(
        "--outer-ratio",
        a.outer_ratio,
        &mut params.outer_amplitude_ratio,
        1.0,
        true,
    )?;
    set("--ramp", a.ramp_s, &mut params.ramp_s, 1.0, true)?;
    if let Some(ramp) = a.ramp_s
        && ramp > duration_s
    {
        bail!(
            "--ramp {}: longer than the run (--duration {} s): the gait would never reach its amplitudes",
            num(ramp),
            num(duration_s)
        );
    }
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
    positive("--rtol", a.rtol)?;
    positive("--atol", a.atol)?;
    let integrator = match a.integrator {
        IntegratorArg::Dopri5 => IntegratorKind::Dopri5 {
            rtol: a.rtol,
            atol: a.atol,
        },
        other => other.kind(),
    };
    let integrator_name = integrator.name();
    let tank = match a.tank {
        None => None,
        Some(_) if integrator != IntegratorKind::Rapier => {
            bail!(
                "--tank: tank walls need --integrator rapier (the native integrators have no contacts)"
            )
        }
        Some(TankArg::Paper) => Some(Tank::paper()),
        Some(TankArg::Size(size_m)) => Some(Tank {
            size_m,
            ..Tank::paper()
        }),
    };
    let twist = a.initial_twist.map_or([0.0; 6], |t| t.0);
    let mut inputs: Vec<PathBuf> = Vec::new();
    inputs.extend(a.setup.robot.iter().cloned());
    inputs.extend(robot.files().iter().cloned());
    inputs.extend(a.gait.iter().cloned());
    inputs.extend(a.setup.model.file().cloned());
    let base = Case {
        robot,
        model,
        params,
        joints,
        integrator,
        integrator_name,
        dynamics: DynamicsOptions {
            munk_moment: !a.no_munk,
            planar: !a.six_dof,
        },
        twist,
        tank,
        duration_s,
        dt_s,
        inputs,
    };
    // Validate every combination against the robot now, so that errors name the values.
    // A frequency that is not a flag's came from the gait file or the model's defaults.
    let freq_source = match (&a.freq, &a.gait) {
        (Some(_), _) => "--freq".to_string(),
        (None, Some(g)) => format!("{}: pectoral_frequency_hz", g.display()),
        (None, None) => format!("{}: pectoral_frequency_hz", base.model.path().display()),
    };
    check_size(duration_s, dt_s)?;
    for &f in &freq_hz {
        for &h in &head_deg {
            base.with(f, h).check(&freq_source)?;
        }
    }
    Ok((base, Lists { freq_hz, head_deg }))
}

impl Case {
    /// This case at pectoral frequency `freq_hz` and head offset `head_deg`.
    #[must_use]
    pub fn with(&self, freq_hz: f64, head_deg: f64) -> Case {
        let mut c = self.clone();
        c.params.pectoral_frequency_hz = freq_hz;
        c.params.head_offset_rad = if c.params.pattern.uses_head() {
            head_deg.to_radians()
        } else {
            0.0
        };
        c
    }

    /// The checks of a single case before it runs: a positive pectoral frequency (named
    /// `freq_source` in the message) for the patterns that move the fins, a fixed time
    /// step that resolves the gait, and a gait the robot's joints can follow.
    pub fn check(&self, freq_source: &str) -> anyhow::Result<()> {
        let p = &self.params;
        if p.pattern.uses_fins() {
            positive(freq_source, p.pectoral_frequency_hz)?;
        }
        // The library's checks before a run (the time step against the gait's fastest
        // oscillation among them), with its keys named as the flags that set them.
        if let Err(e) = self.simulation()?.check() {
            return Err(match e {
                tursiops::Error::InvalidValue { key, value, reason } => {
                    let flag = match key.as_str() {
                        "dt_s" => "--dt",
                        "duration_s" => "--duration",
                        "initial_twist" => "--initial-twist",
                        "rtol" => "--rtol",
                        "atol" => "--atol",
                        "tank" => "--tank",
                        other => other,
                    };
                    anyhow::anyhow!("{flag} {value}: {reason}")
                }
                e => e.into(),
            });
        }
        self.gait()?;
        Ok(())
    }

    fn gait(&self) -> anyhow::Result<PatternGait> {
        Ok(PatternGait::with_joints(
            &self.robot,
            self.params,
            &self.joints,
        )?)
    }

    pub fn build_model(&self) -> anyhow::Result<Box<dyn ForceModel>> {
        Ok(Box::new(self.model.build(&self.robot)?))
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
        let rate = positive("--control-rate", control_rate_hz)?;
        Ok(self.simulation()?.control_rate_hz(rate).record(record))
    }

    pub fn simulation(&self) -> anyhow::Result<Simulation> {
        let sim = Simulation::new(self.robot.clone(), self.build_model()?)
            .gait(self.params)
            .joint_names(self.joints.clone())
            .integrator(self.integrator)
            .dynamics(self.dynamics)
            .initial_twist(self.twist)
            .tank(self.tank)
            .duration_s(self.duration_s)
            .dt_s(self.dt_s);
        Ok(sim)
    }

    pub fn record(&self, r: &SimulationResult) -> RunRecord {
        let m = &r.metrics;
        RunRecord {
            pattern: self.params.pattern.label().to_string(),
            direction: format!("{:?}", self.params.direction).to_lowercase(),
            model: self.model.name.clone(),
            integrator: self.integrator_name.to_string(),
            pectoral_frequency_hz: self.params.pectoral_frequency_hz,
            head_offset_deg: angle_deg(self.params.head_offset_rad),
            yaw_rate_rad_s: m.yaw_rate_rad_s,
            radius_m: finite(m.radius_m),
            radius_bl: finite(m.radius_bl),
            speed_m_s: m.speed_m_s,
            surge_m_s: m.surge_m_s,
            settled: m.settled,
            transient_s: m.transient_s,
            cycles: m.cycles,
            period_s: r.period_s,
            duration_s: self.duration_s,
            dt_s: self.dt_s,
            kinetic_energy_start_j: r.kinetic_energy_start_j,
            kinetic_energy_end_j: r.kinetic_energy_end_j,
        }
    }
}
