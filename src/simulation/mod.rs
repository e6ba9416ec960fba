use tursiops_dynamics::{
    BodyDynamics, Dopri5, DynamicsError, DynamicsOptions, Integrator, IntegratorKind, OdeSystem,
    Rk4, SemiImplicitEuler, Simulator, State, StateVector, integrate,
};
use tursiops_gait::{GaitParams, JointNames, PatternGait};
use tursiops_hydro::{ForceModel, ModelSpec};
use tursiops_metrics::{MetricsOptions, Path2, TurningMetrics, turning_metrics};
use tursiops_robot::{JointTrajectory, Robot, Vec3};

use crate::error::Error;

mod stability;
pub use stability::{ComponentDerivatives, Stability};

/// A recorded trajectory, one row per recorded step (columns as vectors).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// World x of the centre of mass, m.
    pub x_m: Vec<f64>,
    /// World y, m.
    pub y_m: Vec<f64>,
    /// World z, m.
    pub z_m: Vec<f64>,
    /// Heading (yaw), rad, in (-pi, pi].
    pub yaw_rad: Vec<f64>,
    /// Body-frame surge velocity, m/s.
    pub u_m_s: Vec<f64>,
    /// Body-frame sway velocity, m/s.
    pub v_m_s: Vec<f64>,
    /// Body-frame yaw rate, rad/s.
    pub r_rad_s: Vec<f64>,
    /// Kinetic energy of body and added mass, J.
    pub kinetic_energy_j: Vec<f64>,
}

impl Trajectory {
    fn with_capacity(n: usize) -> Trajectory {
        Trajectory {
            t_s: Vec::with_capacity(n),
            x_m: Vec::with_capacity(n),
            y_m: Vec::with_capacity(n),
            z_m: Vec::with_capacity(n),
            yaw_rad: Vec::with_capacity(n),
            u_m_s: Vec::with_capacity(n),
            v_m_s: Vec::with_capacity(n),
            r_rad_s: Vec::with_capacity(n),
            kinetic_energy_j: Vec::with_capacity(n),
        }
    }

    /// Number of rows.
    #[must_use]
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are no rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// The most integrator steps one run takes (`duration_s / dt_s`): about an hour of
/// computing at the paper model's speed. Longer runs are refused before anything is
/// allocated.
pub const MAX_STEPS: u64 = 1_000_000_000;

/// The most trajectory rows one run keeps (`steps / record_every`): 20 million rows of
/// nine `f64` columns are 1.4 GB. Record less often for longer runs.
pub const MAX_RECORDED_ROWS: u64 = 20_000_000;

/// The number of steps of `duration_s` at `dt_s`, and of rows recorded every
/// `record_every` steps, checked against [`MAX_STEPS`] and [`MAX_RECORDED_ROWS`].
///
/// ```
/// let (steps, rows) = tursiops::simulation_size(300.0, 1e-3, 10)?;
/// assert_eq!((steps, rows), (300_000, 30_001));
/// assert!(tursiops::simulation_size(1e300, 1e-3, 10).is_err());
/// # Ok::<(), tursiops::Error>(())
/// ```
pub fn simulation_size(
    duration_s: f64,
    dt_s: f64,
    record_every: usize,
) -> Result<(usize, usize), Error> {
    // Exponent form for huge and tiny values: `1e300`, not three hundred digits.
    let shown = |v: f64| {
        if v != 0.0 && v.is_finite() && !(1e-5..1e7).contains(&v.abs()) {
            format!("{v:e}")
        } else {
            format!("{v}")
        }
    };
    let invalid = |key: &str, v: f64, reason: String| Error::InvalidValue {
        key: key.into(),
        value: shown(v),
        reason,
    };
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(invalid(
            "dt_s",
            dt_s,
            "the time step must be finite and positive".into(),
        ));
    }
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(invalid(
            "duration_s",
            duration_s,
            "the duration must be finite and positive".into(),
        ));
    }
    if dt_s > duration_s {
        return Err(invalid(
            "dt_s",
            dt_s,
            "the time step is longer than the duration".into(),
        ));
    }
    let steps = (duration_s / dt_s).round();
    // `steps` is at least 1 here (dt <= duration); compare as f64 before converting, so
    // that 1e300 steps cannot wrap.
    if steps > MAX_STEPS as f64 {
        return Err(invalid(
            "duration_s",
            duration_s,
            format!(
                "{steps:.3e} steps of {} s; at most {MAX_STEPS} steps (duration / time step) per run",
                shown(dt_s)
            ),
        ));
    }
    let steps = steps as u64;
    let every = record_every.max(1) as u64;
    // One row per `every` steps plus the start (and the last step when it falls between).
    let rows = steps / every + 1 + u64::from(!steps.is_multiple_of(every));
    if rows > MAX_RECORDED_ROWS {
        return Err(invalid(
            "duration_s",
            duration_s,
            format!(
                "{rows} recorded rows (a row every {every} steps); at most {MAX_RECORDED_ROWS}: record less often"
            ),
        ));
    }
    let to_usize = |v: u64| usize::try_from(v).unwrap_or(usize::MAX);
    Ok((to_usize(steps), to_usize(rows)))
}

/// What a simulation produced.
#[derive(Clone, Debug)]
pub struct SimulationResult {
    /// The recorded path.
    pub trajectory: Trajectory,
    /// Turning metrics of the path.
    pub metrics: TurningMetrics,
    /// Gait cycle used for averaging, s.
    pub period_s: f64,
    /// Kinetic energy (body + added mass) at the start, J.
    pub kinetic_energy_start_j: f64,
    /// Kinetic energy at the end, J.
    pub kinetic_energy_end_j: f64,
    /// The final state.
    pub final_state: State,
    /// Integrator steps taken (accepted steps for Dormand-Prince).
    pub steps: usize,
    /// Evaluations of the equations of motion (each one force-model evaluation): the
    /// cost measure of a work-precision diagram.
    pub evaluations: u64,
}

/// Counts the evaluations of the system it wraps.
struct Counted<'a, S: OdeSystem + ?Sized> {
    inner: &'a mut S,
    evaluations: u64,
}

impl<S: OdeSystem + ?Sized> OdeSystem for Counted<'_, S> {
    #[inline]
    fn derivative(&mut self, t: f64, y: &StateVector) -> StateVector {
        self.evaluations += 1;
        self.inner.derivative(t, y)
    }

    fn planar(&self) -> bool {
        self.inner.planar()
    }
}

/// A simulation: robot + force model + gait + integrator. Build it with the consuming
/// setters, then [`run`](Simulation::run).
///
/// ```
/// use tursiops::{GaitParams, IntegratorKind, Pattern, Simulation};
/// let sim = Simulation::dolphin()? // the paper's dolphin, default model, planar
///     .gait(GaitParams {
///         pattern: Pattern::Flapping,
///         pectoral_frequency_hz: 1.5,
///         ..GaitParams::default()
///     })
///     .integrator(IntegratorKind::Dopri5 { rtol: 1e-8, atol: 1e-10 })
///     .duration_s(40.0);
/// let result = sim.run()?;
/// assert!(result.metrics.surge_m_s > 0.0); // it swims forward
/// assert!(result.trajectory.len() > 0);
/// # Ok::<(), tursiops::Error>(())
/// ```
pub struct Simulation {
    robot: Robot,
    model: Box<dyn ForceModel>,
    gait: GaitParams,
    joint_names: JointNames,
    custom_gait: Option<Box<dyn JointTrajectory>>,
    duration_s: f64,
    dt_s: f64,
    integrator: IntegratorKind,
    dynamics: DynamicsOptions,
    initial_twist: [f64; 6],
    initial_heading_rad: f64,
    record_every: usize,
    metrics_window_s: Option<f64>,
    #[cfg(feature = "rapier")]
    tank: Option<tursiops_rapier::Tank>,
}

impl Simulation {
    /// The embedded dolphin under the embedded paper model, straight gait, 300 s at 1 ms
    /// with RK4, in the paper's planar mode (eq. 50: surge, sway, yaw) with the Munk
    /// moment. Use [`dynamics`](Simulation::dynamics) for the full 6-DOF motion.
    pub fn dolphin() -> Result<Simulation, Error> {
        let robot = Robot::dolphin()?;
        let model = ModelSpec::paper()?.build(&robot)?;
        Ok(
            Simulation::new(robot, Box::new(model)).dynamics(DynamicsOptions {
                munk_moment: true,
                planar: true,
            }),
        )
    }

    /// A simulation of `robot` under `model` with the default settings.
    #[must_use]
    pub fn new(robot: Robot, model: Box<dyn ForceModel>) -> Simulation {
        Simulation {
            robot,
            model,
            gait: GaitParams::default(),
            joint_names: JointNames::default(),
            custom_gait: None,
            duration_s: 300.0,
            dt_s: 1e-3,
            integrator: IntegratorKind::Rk4,
            dynamics: DynamicsOptions::default(),
            initial_twist: [0.0; 6],
            initial_heading_rad: 0.0,
            record_every: 10,
            metrics_window_s: None,
            #[cfg(feature = "rapier")]
            tank: None,
        }
    }

    /// Replaces the force model.
    #[must_use]
    pub fn model(mut self, model: Box<dyn ForceModel>) -> Simulation {
        self.model = model;
        self
    }

    /// Uses one of the paper's patterns with these parameters.
    #[must_use]
    pub fn gait(mut self, params: GaitParams) -> Simulation {
        self.gait = params;
        self.custom_gait = None;
        self
    }

    /// Names of the joints the pattern drives (default: the dolphin's).
    #[must_use]
    pub fn joint_names(mut self, names: JointNames) -> Simulation {
        self.joint_names = names;
        self
    }

    /// Uses any joint trajectory as the gait.
    #[must_use]
    pub fn custom_gait(mut self, gait: Box<dyn JointTrajectory>) -> Simulation {
        self.custom_gait = Some(gait);
        self
    }

    /// Simulated duration, s (default 300: long enough for the slowest pattern, II, to settle).
    #[must_use]
    pub fn duration_s(mut self, d: f64) -> Simulation {
        self.duration_s = d;
        self
    }

    /// Fixed time step, s (default 0.001).
    #[must_use]
    pub fn dt_s(mut self, dt: f64) -> Simulation {
        self.dt_s = dt;
        self
    }

    /// Integrator (default RK4).
    #[must_use]
    pub fn integrator(mut self, kind: IntegratorKind) -> Simulation {
        self.integrator = kind;
        self
    }

    /// Equations-of-motion options (Munk moment, planar mode).
    #[must_use]
    pub fn dynamics(mut self, options: DynamicsOptions) -> Simulation {
        self.dynamics = options;
        self
    }

    /// Initial body-frame twist `[u, v, w, p, q, r]` (m/s, rad/s); default at rest.
    #[must_use]
    pub fn initial_twist(mut self, twist: [f64; 6]) -> Simulation {
        self.initial_twist = twist;
        self
    }

    /// Initial heading (yaw) in the world frame, rad; default 0 (along world x).
    #[must_use]
    pub fn initial_heading_rad(mut self, psi: f64) -> Simulation {
        self.initial_heading_rad = psi;
        self
    }

    /// Average the metrics over a fixed final window of this length, s, instead of the
    /// steady cycles the detector finds (see `MetricsOptions::window_s`).
    #[must_use]
    pub fn metrics_window_s(mut self, w: f64) -> Simulation {
        self.metrics_window_s = Some(w);
        self
    }

    /// Record every `n`-th step (default 10: 100 Hz at 1 ms).
    #[must_use]
    pub fn record_every(mut self, n: usize) -> Simulation {
        self.record_every = n.max(1);
        self
    }

    /// Tank walls around the start point (rapier integrator only; default open water).
    #[cfg(feature = "rapier")]
    #[must_use]
    pub fn tank(mut self, tank: Option<tursiops_rapier::Tank>) -> Simulation {
        self.tank = tank;
        self
    }

    #[cfg(feature = "rapier")]
    fn run_rapier(
        &self,
        gait: &dyn JointTrajectory,
        state: &State,
        y: &mut StateVector,
        steps: usize,
        record: &mut dyn FnMut(usize, f64, &StateVector),
    ) -> Result<usize, Error> {
        let options = tursiops_rapier::RapierOptions {
            dt_s: self.dt_s,
            planar: self.dynamics.planar,
            munk_moment: self.dynamics.munk_moment,
            tank: self.tank,
        };
        let mut sim = tursiops_rapier::RapierSimulator::new(
            &self.robot,
            self.model.as_ref(),
            gait,
            options,
            state,
        )?;
        sim.run(steps, |n, t, y| record(n, t, y))?;
        *y = sim.state().0;
        Ok(steps)
    }

    #[cfg(not(feature = "rapier"))]
    fn run_rapier(
        &self,
        _gait: &dyn JointTrajectory,
        _state: &State,
        _y: &mut StateVector,
        _steps: usize,
        _record: &mut dyn FnMut(usize, f64, &StateVector),
    ) -> Result<usize, Error> {
        Err(Error::InvalidValue {
            key: "integrator".into(),
            value: "rapier".into(),
            reason: "this build of tursiops has no rapier backend (enable the `rapier` feature)"
                .into(),
        })
    }

    /// The robot.
    #[must_use]
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// Runs the simulation and computes the turning metrics.
    pub fn run(&self) -> Result<SimulationResult, Error> {
        self.run_impl::<Rk4>(None)
    }

    /// Runs the simulation with a user's fixed-step [`Integrator`] at the simulation's
    /// time step (the integrator set by [`integrator`](Simulation::integrator) is not
    /// used). Its `step` should end with [`tursiops_dynamics::finish_step`].
    ///
    /// ```
    /// use tursiops::dynamics::{Integrator, OdeSystem, StateVector, finish_step};
    /// use tursiops::Simulation;
    /// /// The explicit midpoint rule (second order).
    /// struct Midpoint;
    /// impl Integrator for Midpoint {
    ///     fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &mut StateVector, dt: f64) {
    ///         let k1 = sys.derivative(t, y);
    ///         let k2 = sys.derivative(t + 0.5 * dt, &(*y + k1 * (0.5 * dt)));
    ///         *y += k2 * dt;
    ///         finish_step(sys, y);
    ///     }
    ///     fn name(&self) -> &'static str { "midpoint" }
    /// }
    /// let r = Simulation::dolphin()?.duration_s(5.0).run_with(&mut Midpoint)?;
    /// assert_eq!(r.evaluations, 2 * r.steps as u64);
    /// # Ok::<(), tursiops::Error>(())
    /// ```
    pub fn run_with<I: Integrator>(&self, integrator: &mut I) -> Result<SimulationResult, Error> {
        self.run_impl(Some(integrator))
    }

    /// The fixed time step, s (for adaptive methods, the output interval's unit).
    #[must_use]
    pub fn step_s(&self) -> f64 {
        self.dt_s
    }

    fn run_impl<I: Integrator>(&self, custom: Option<&mut I>) -> Result<SimulationResult, Error> {
        let invalid = |key: &str, v: f64, reason: &str| Error::InvalidValue {
            key: key.into(),
            value: format!("{v}"),
            reason: reason.into(),
        };
        let (steps, rows) = simulation_size(self.duration_s, self.dt_s, self.record_every)?;
        if let Some((i, v)) = self
            .initial_twist
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(invalid(
                &format!("initial_twist[{i}]"),
                *v,
                "must be finite",
            ));
        }
        let pattern_gait;
        let gait: &dyn JointTrajectory = match &self.custom_gait {
            Some(g) => g.as_ref(),
            None => {
                pattern_gait = PatternGait::with_joints(&self.robot, self.gait, &self.joint_names)?;
                &pattern_gait
            }
        };
        let dynamics = BodyDynamics::from_robot(&self.robot, self.dynamics)?;
        let [u, v, w, p, q, r] = self.initial_twist;
        let mut lin = Vec3::new(u, v, w);
        let mut ang = Vec3::new(p, q, r);
        if self.dynamics.planar {
            lin.z = 0.0;
            ang.x = 0.0;
            ang.y = 0.0;
        }
        if !self.initial_heading_rad.is_finite() {
            return Err(invalid(
                "initial_heading_rad",
                self.initial_heading_rad,
                "must be finite",
            ));
        }
        let heading =
            nalgebra::UnitQuaternion::from_axis_angle(&Vec3::z_axis(), self.initial_heading_rad);
        let state = State::new(Vec3::zeros(), heading, lin, ang);
        let e0 = dynamics.kinetic_energy(&lin, &ang);
        let every = self.record_every;
        // Grown as rows arrive beyond the first 2^16, so that a long run that fails early
        // never held its whole size.
        let mut traj = Trajectory::with_capacity(rows.min(1 << 16));
        let mut sim = Simulator::new(&self.robot, self.model.as_ref(), gait, dynamics.clone());
        let mut y: StateVector = state.0;
        let mut record = |n: usize, t: f64, y: &StateVector| {
            if n.is_multiple_of(every) || n == steps {
                let s = State(*y);
                let (lin, ang) = (s.linear_velocity(), s.angular_velocity());
                traj.t_s.push(t);
                traj.x_m.push(y[0]);
                traj.y_m.push(y[1]);
                traj.z_m.push(y[2]);
                traj.yaw_rad.push(s.yaw());
                traj.u_m_s.push(lin.x);
                traj.v_m_s.push(lin.y);
                traj.r_rad_s.push(ang.z);
                traj.kinetic_energy_j
                    .push(dynamics.kinetic_energy(&lin, &ang));
            }
        };
        #[cfg(feature = "rapier")]
        if self.tank.is_some() && self.integrator != IntegratorKind::Rapier {
            return Err(Error::InvalidValue {
                key: "tank".into(),
                value: "walls".into(),
                reason: "tank walls need the rapier integrator (the native ones have no contacts)"
                    .into(),
            });
        }
        let custom_used = custom.is_some();
        let mut counted = Counted {
            inner: &mut sim,
            evaluations: 0,
        };
        let taken = self
            .integrate(
                custom,
                gait,
                &state,
                &mut y,
                steps,
                every,
                &mut counted,
                &mut record,
            )
            .map_err(|e| match e {
                Error::Dynamics(source @ DynamicsError::Diverged { .. }) => Error::Diverged {
                    source,
                    advice: match self.integrator {
                        IntegratorKind::Dopri5 { .. } => {
                            "the adaptive step controls the integration error, so the force model drives the body away: check its coefficients"
                        }
                        _ => {
                            "try a shorter time step (dt_s) or the adaptive dopri5; if it diverges at every step, the force model drives the body away: check its coefficients"
                        }
                    },
                },
                e => e,
            })?;
        let evaluations = counted.evaluations;
        let final_state = State(y);
        let e1 = dynamics.kinetic_energy(
            &final_state.linear_velocity(),
            &final_state.angular_velocity(),
        );
        let period = gait.period_s();
        let metrics = turning_metrics(
            &Path2 {
                t: &traj.t_s,
                x: &traj.x_m,
                y: &traj.y_m,
                yaw: Some(&traj.yaw_rad),
            },
            &MetricsOptions {
                window_s: self.metrics_window_s,
                ..MetricsOptions::new(period, self.robot.body_length_m())
            },
        )?;
        Ok(SimulationResult {
            trajectory: traj,
            metrics,
            period_s: period,
            kinetic_energy_start_j: e0,
            kinetic_energy_end_j: e1,
            final_state,
            steps: taken,
            // The rapier backend evaluates the force model once per step.
            evaluations: if self.integrator == IntegratorKind::Rapier && !custom_used {
                taken as u64
            } else {
                evaluations
            },
        })
    }

    /// Steps the chosen integrator (a user's, when given); returns the steps taken.
    #[allow(clippy::too_many_arguments)]
    fn integrate<I: Integrator, S: OdeSystem>(
        &self,
        custom: Option<&mut I>,
        gait: &dyn JointTrajectory,
        state: &State,
        y: &mut StateVector,
        steps: usize,
        every: usize,
        sim: &mut S,
        record: &mut dyn FnMut(usize, f64, &StateVector),
    ) -> Result<usize, Error> {
        if let Some(integrator) = custom {
            integrate(sim, integrator, y, 0.0, self.dt_s, steps, &mut *record)?;
            return Ok(steps);
        }
        Ok(match self.integrator {
            IntegratorKind::Rk4 => {
                integrate(sim, &mut Rk4, y, 0.0, self.dt_s, steps, &mut *record).map(|()| steps)?
            }
            IntegratorKind::Euler => integrate(
                sim,
                &mut SemiImplicitEuler,
                y,
                0.0,
                self.dt_s,
                steps,
                &mut *record,
            )
            .map(|()| steps)?,
            IntegratorKind::Rapier => self.run_rapier(gait, state, y, steps, record)?,
            IntegratorKind::Dopri5 { rtol, atol } => {
                // Output at every record interval, hit exactly; the steps in between are
                // chosen by the error control.
                let dt_out = self.dt_s * every as f64;
                let n = (self.duration_s / dt_out).round().max(1.0) as usize;
                let mut dopri = Dopri5 {
                    rtol,
                    atol,
                    ..Dopri5::default()
                };
                dopri.integrate(sim, y, 0.0, dt_out, n, |k, t, y| record(k * every, t, y))?;
                dopri.accepted
            }
        })
    }
}
