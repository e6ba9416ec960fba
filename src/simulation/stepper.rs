//! The stepping simulation: one control interval per step, joint commands between steps.

use tursiops_dynamics::{
    AdaptiveRun, BodyDynamics, Dopri5, DynamicsError, Integrator, IntegratorKind, Rk4,
    SemiImplicitEuler, Simulator, State, StateVector, check_divergence,
};

use tursiops_hydro::{BodyState, ForceInput, ForceModel, Wrench};
use tursiops_metrics::{MetricsOptions, Path2, turning_metrics};
use tursiops_robot::{JointId, JointMotion, JointTrajectory, Kinematics, Vec3};

use super::{
    Counted, ForceColumn, Grid, Record, Simulation, SimulationResult, Trajectory, simulation_size,
};
use crate::control::{Commands, ControlInput, Controller, Drive, JointCommand, Pending};
use crate::error::Error;

/// How the state advances.
enum Method<I> {
    Rk4,
    Euler,
    Dopri { dopri: Dopri5, run: AdaptiveRun },
    Custom(I),
}

enum Backend<'a, I> {
    Native {
        sim: Box<Simulator<'a, dyn ForceModel, Drive<'a>>>,
        method: Method<I>,
    },
    #[cfg(feature = "rapier")]
    Rapier(Box<tursiops_rapier::RapierSimulator<'a, dyn ForceModel, Drive<'a>>>),
}

/// Commands clipped to the joints' limits so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClipCounts {
    /// Targets moved inside the angle limits.
    pub angle: u64,
    /// Rates cut to the velocity limit.
    pub rate: u64,
}

impl ClipCounts {
    /// Both counts together.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.angle + self.rate
    }
}

/// A simulation advancing one control interval per [`step`](Stepper::step), with joint
/// commands taken between steps: the closed-loop form of
/// [`Simulation::run`](Simulation::run), which is a loop over it. Start one with
/// [`Simulation::start`].
///
/// ```
/// use tursiops::control::JointCommand;
/// use tursiops::Simulation;
/// let sim = Simulation::dolphin()?.duration_s(6.0).control_rate_hz(25.0);
/// let head = sim.robot().joint_id("head_yaw")?;
/// let mut run = sim.start()?;
/// while run.time_s() < 3.0 {
///     run.step()?; // 40 ms
/// }
/// run.command(head, JointCommand::hold(0.4))?; // head to the left from t = 3 s
/// while run.step()? {}
/// assert!(run.joints()[head.0].angle_rad > 0.3); // the servo got there
/// let result = run.finish()?;
/// assert!(result.trajectory.yaw_rad.last().unwrap() > &0.0); // turning left
/// # Ok::<(), tursiops::Error>(())
/// ```
pub struct Stepper<'a, I: Integrator = Rk4> {
    sim: &'a Simulation,
    dynamics: BodyDynamics,
    backend: Backend<'a, I>,
    start: State,
    y: StateVector,
    /// Fixed steps done (the grid index; for Dormand-Prince the grid of output times).
    n: usize,
    steps: usize,
    control_every: usize,
    commands: Commands,
    joints: Vec<JointMotion>,
    recorder: Recorder<'a>,
    evaluations: u64,
    clipped: ClipCounts,
    /// The output interval of Dormand-Prince, s (`dt * every`).
    dt_out: f64,
    /// The time step, s.
    dt_s: f64,
}

impl Simulation {
    /// Starts a stepping run of this simulation at `t = 0`, every joint on the gait.
    ///
    /// # Errors
    /// The same as [`run`](Simulation::run) before its first step: a setting out of
    /// range, a gait the robot cannot follow, a mass matrix that is not positive definite.
    pub fn start(&self) -> Result<Stepper<'_>, Error> {
        self.start_impl(None::<Rk4>, self.grid())
    }

    /// [`start`](Simulation::start) with a user's fixed-step [`Integrator`] at the
    /// simulation's time step (see [`run_with`](Simulation::run_with)).
    ///
    /// # Errors
    /// As [`start`](Simulation::start).
    pub fn start_with<I: Integrator>(&self, integrator: I) -> Result<Stepper<'_, I>, Error> {
        self.start_impl(Some(integrator), self.grid())
    }

    pub(super) fn start_impl<I: Integrator>(
        &self,
        custom: Option<I>,
        grid: Grid,
    ) -> Result<Stepper<'_, I>, Error> {
        self.check_grid(grid)?;
        let (steps, rows) = simulation_size(self.duration_s, grid.dt_s, grid.record_every)?;
        let control_every = self.control_every(grid.dt_s)?;
        let base = self.base_gait()?;
        let drive = Drive::new(&self.robot, base);
        let dynamics = BodyDynamics::from_robot(&self.robot, self.dynamics)?;
        let start = self.initial_state()?;
        let backend = match (custom, self.integrator) {
            (None, IntegratorKind::Rapier) => self.rapier_backend(drive, &start, grid.dt_s)?,
            (custom, kind) => {
                let method = match (custom, kind) {
                    (Some(i), _) => Method::Custom(i),
                    (None, IntegratorKind::Euler) => Method::Euler,
                    (None, IntegratorKind::Dopri5 { rtol, atol }) => {
                        let mut dopri = Dopri5 {
                            rtol,
                            atol,
                            ..Dopri5::default()
                        };
                        let run =
                            dopri.start(0.0, grid.dt_s * grid.record_every as f64, &start.0)?;
                        Method::Dopri { dopri, run }
                    }
                    (None, _) => Method::Rk4,
                };
                let model: &dyn ForceModel = self.model.as_ref();
                Backend::Native {
                    sim: Box::new(Simulator::new(&self.robot, model, drive, dynamics.clone())),
                    method,
                }
            }
        };
        check_divergence(0.0, &start.0)?;
        let n_joints = self.robot.joints().len();
        let mut stepper = Stepper {
            sim: self,
            dynamics: dynamics.clone(),
            backend,
            start,
            y: start.0,
            n: 0,
            steps,
            control_every,
            commands: self.initial_commands(),
            joints: vec![JointMotion::default(); n_joints],
            recorder: Recorder {
                // Grown as rows arrive beyond the first 2^16, so that a long run that
                // fails early never held its whole size.
                trajectory: Trajectory::with_capacity(rows.min(1 << 16), self.record, n_joints),
                options: self.record,
                every: grid.record_every,
                steps,
                dynamics,
                motions: vec![JointMotion::default(); n_joints],
                kinematics: Kinematics::new(&self.robot),
                sink: None,
                sink_error: None,
                forces: Vec::new(),
            },
            evaluations: 0,
            clipped: ClipCounts::default(),
            dt_out: grid.dt_s * grid.record_every as f64,
            dt_s: grid.dt_s,
        };
        stepper.sample_joints();
        stepper.record_start();
        Ok(stepper)
    }

    #[cfg(feature = "rapier")]
    fn rapier_backend<'a, I>(
        &'a self,
        drive: Drive<'a>,
        start: &State,
        dt_s: f64,
    ) -> Result<Backend<'a, I>, Error> {
        let options = tursiops_rapier::RapierOptions {
            dt_s,
            planar: self.dynamics.planar,
            munk_moment: self.dynamics.munk_moment,
            tank: self.tank,
        };
        let model: &dyn ForceModel = self.model.as_ref();
        Ok(Backend::Rapier(Box::new(
            tursiops_rapier::RapierSimulator::new(&self.robot, model, drive, options, start)?,
        )))
    }

    #[cfg(not(feature = "rapier"))]
    fn rapier_backend<'a, I>(
        &'a self,
        _drive: Drive<'a>,
        _start: &State,
        _dt_s: f64,
    ) -> Result<Backend<'a, I>, Error> {
        Err(Error::InvalidValue {
            key: "integrator".into(),
            value: IntegratorKind::Rapier.name().into(),
            reason: "this build of tursiops has no rapier backend (enable the `rapier` feature)"
                .into(),
        })
    }

    /// Runs the simulation under `controller`, called at every control tick (see
    /// [`control_rate_hz`](Simulation::control_rate_hz)), and computes the turning
    /// metrics. [`run`](Simulation::run) is this with `()`.
    ///
    /// # Errors
    /// As [`run`](Simulation::run), and a command that is not finite.
    pub fn run_controlled(
        &self,
        controller: &mut dyn Controller,
    ) -> Result<SimulationResult, Error> {
        let mut run = self.start()?;
        run.run(controller)?;
        run.finish()
    }
}

impl<'a, I: Integrator> Stepper<'a, I> {
    /// Simulation time, s.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.n as f64 * self.dt_s
    }

    /// Whether the run has reached its duration.
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.n >= self.steps
    }

    /// The body's state now.
    #[must_use]
    pub fn state(&self) -> State {
        State(self.y)
    }

    /// Every joint's angle and rate now (indexed by [`JointId`]).
    #[must_use]
    pub fn joints(&self) -> &[JointMotion] {
        &self.joints
    }

    /// The commands clipped to the joints' limits so far.
    #[must_use]
    pub fn clipped(&self) -> ClipCounts {
        self.clipped
    }

    /// The trajectory recorded so far.
    #[must_use]
    pub fn trajectory(&self) -> &Trajectory {
        &self.recorder.trajectory
    }

    /// The simulation being stepped.
    #[must_use]
    pub fn simulation(&self) -> &'a Simulation {
        self.sim
    }

    /// Commands `joint` from now on (taken at the next [`step`](Stepper::step)).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for an id beyond the robot's joints or a command that is
    /// not finite.
    pub fn command(&mut self, joint: JointId, command: JointCommand) -> Result<(), Error> {
        let name = self
            .sim
            .robot
            .joints()
            .get(joint.0)
            .map(|j| j.name.as_str())
            .ok_or_else(|| Error::InvalidValue {
                key: "joint".into(),
                value: format!("{}", joint.0),
                reason: format!("the robot has {} joints", self.joints.len()),
            })?;
        finite_command(name, &command)?;
        self.commands.set(joint, command);
        Ok(())
    }

    /// Gives `joint` back to the gait from the next step on.
    pub fn release(&mut self, joint: JointId) {
        self.commands.release(joint);
    }

    /// Calls `controller` at the current time and takes its commands.
    ///
    /// # Errors
    /// A command that is not finite.
    pub fn control(&mut self, controller: &mut dyn Controller) -> Result<(), Error> {
        let input = ControlInput {
            time_s: self.time_s(),
            state: State(self.y),
            joints: &self.joints,
            robot: &self.sim.robot,
        };
        controller.command(&input, &mut self.commands);
        for (joint, p) in self.sim.robot.joints().iter().zip(&self.commands.pending) {
            if let Pending::Set(c) = p {
                finite_command(&joint.name, c)?;
            }
        }
        Ok(())
    }

    /// Steps until the end under `controller`, called before every step.
    ///
    /// # Errors
    /// As [`step`](Stepper::step) and [`control`](Stepper::control).
    pub fn run(&mut self, controller: &mut dyn Controller) -> Result<(), Error> {
        while !self.is_finished() {
            self.control(controller)?;
            self.step()?;
        }
        Ok(())
    }

    /// Advances one control interval (the last may be shorter), first taking the commands
    /// given since the last step. Returns whether the run goes on.
    ///
    /// # Errors
    /// [`Error::Diverged`] naming the time and variable when the state stops being finite
    /// or runs away.
    pub fn step(&mut self) -> Result<bool, Error> {
        if self.is_finished() {
            return Ok(false);
        }
        self.apply_commands()?;
        let end = (self.n + self.control_every).min(self.steps);
        let advice = self.sim.divergence_advice();
        self.advance(end).map_err(|e| match e {
            Error::Dynamics(source @ DynamicsError::Diverged { .. }) => {
                Error::Diverged { source, advice }
            }
            e => e,
        })?;
        self.sample_joints();
        Ok(!self.is_finished())
    }

    /// Back to the start: time 0, the initial state, every joint on the gait, nothing
    /// recorded beyond the first row.
    ///
    /// # Errors
    /// As [`Simulation::start`] (the rapier world is built anew).
    pub fn reset(&mut self) -> Result<(), Error> {
        self.n = 0;
        self.y = self.start.0;
        self.evaluations = 0;
        self.clipped = ClipCounts::default();
        self.commands = self.sim.initial_commands();
        self.recorder.trajectory.clear();
        let dt_out = self.dt_out;
        let start = self.start;
        match &mut self.backend {
            Backend::Native { sim, method } => {
                sim.gait_mut().clear();
                if let Method::Dopri { dopri, run } = method {
                    *run = dopri.start(0.0, dt_out, &start.0)?;
                }
            }
            #[cfg(feature = "rapier")]
            Backend::Rapier(r) => {
                let mut drive = r.gait_mut().clone();
                drive.clear();
                **r = tursiops_rapier::RapierSimulator::new(
                    &self.sim.robot,
                    self.sim.model.as_ref(),
                    drive,
                    *r.options(),
                    &start,
                )?;
            }
        }
        self.sample_joints();
        self.record_start();
        Ok(())
    }

    fn record_start(&mut self) {
        let y = self.y;
        let drive = match &self.backend {
            Backend::Native { sim, .. } => sim.gait(),
            #[cfg(feature = "rapier")]
            Backend::Rapier(r) => r.gait(),
        };
        self.recorder.record(self.sim, drive, 0.0, &y);
    }

    /// Calls `sink` with each named component of the force model's wrench (body frame,
    /// about the body origin) at the current time, state and joint motion.
    pub fn for_each_force(&mut self, sink: &mut dyn FnMut(&str, Wrench)) {
        let t = self.time_s();
        let s = State(self.y);
        let r = &mut self.recorder;
        r.kinematics.update(&self.sim.robot, &self.joints);
        let body = BodyState {
            linear_velocity_m_s: s.linear_velocity(),
            angular_velocity_rad_s: s.angular_velocity(),
            attitude: s.attitude(),
        };
        let input = ForceInput::new(&self.sim.robot, &r.kinematics, &body, t);
        self.sim.model.for_each_component(&input, sink);
    }

    /// Streams the recorded rows: from now on each row goes to `sink` as it is made, with
    /// the columns [`Record`] asks for, and the trajectory keeps only the path,
    /// velocities and energy (what the metrics need), so that a long run's memory does
    /// not grow with the record's width. The start row is handed over at once.
    /// [`finish`](Stepper::finish) reports the sink's first failure.
    ///
    /// ```
    /// use tursiops::{Record, Simulation};
    /// let sim = Simulation::dolphin()?.duration_s(2.0).record(Record { forces: true, ..Record::default() });
    /// let mut rows = 0;
    /// let mut run = sim.start()?;
    /// run.stream(Box::new(|row| {
    ///     assert!(!row.forces.is_empty());
    ///     rows += 1;
    ///     Ok(())
    /// }))?;
    /// run.run(&mut ())?;
    /// let result = run.finish()?;
    /// assert!(result.trajectory.forces.is_empty());
    /// # drop(result);
    /// # Ok::<(), tursiops::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidValue`] once the run has taken a step.
    pub fn stream(&mut self, sink: RowSink<'a>) -> Result<(), Error> {
        if self.n > 0 {
            return Err(Error::InvalidValue {
                key: "stream".into(),
                value: format!("at step {}", self.n),
                reason: "rows stream from the start: call it before the first step".into(),
            });
        }
        self.recorder.sink = Some(sink);
        self.recorder.sink_error = None;
        self.recorder.trajectory.clear();
        self.record_start();
        Ok(())
    }

    /// The gait's cycle, s (the metrics' averaging window).
    #[must_use]
    pub fn period_s(&self) -> f64 {
        self.drive().period_s()
    }

    /// Ends the run with the trajectory alone (no metrics: a path too short for them,
    /// or one they do not describe, such as a course of waypoints).
    ///
    /// # Errors
    /// [`Error::Output`] when a row [`stream`](Stepper::stream)ed to a sink failed.
    pub fn into_trajectory(mut self) -> Result<Trajectory, Error> {
        if let Some((t_s, source)) = self.recorder.sink_error.take() {
            return Err(Error::Output { t_s, source });
        }
        Ok(std::mem::take(&mut self.recorder.trajectory))
    }

    /// Ends the run: the trajectory, its turning metrics and the cost.
    ///
    /// # Errors
    /// [`Error::Metrics`] when the path is too short for the metrics.
    pub fn finish(mut self) -> Result<SimulationResult, Error> {
        if let Some((t_s, source)) = self.recorder.sink_error.take() {
            return Err(Error::Output { t_s, source });
        }
        let traj = std::mem::take(&mut self.recorder.trajectory);
        self.result_of(traj, self.sim.metrics_window_s)
    }

    /// The result of a run stopped once settled: its metrics over the last `window_s`
    /// (unless the simulation fixes its own window).
    pub(super) fn finish_settled(mut self, window_s: f64) -> Result<SimulationResult, Error> {
        if let Some((t_s, source)) = self.recorder.sink_error.take() {
            return Err(Error::Output { t_s, source });
        }
        let traj = std::mem::take(&mut self.recorder.trajectory);
        self.result_of(traj, Some(self.sim.metrics_window_s.unwrap_or(window_s)))
    }

    /// Whether the run so far has settled to `tolerance` over two windows of `window_s`
    /// (see `tursiops_metrics::settled_to`), and has turned half round or will not within
    /// `duration_s` (its tactical diameter is then what a full run would report).
    pub(super) fn settled(&self, window_s: f64, tolerance: f64, duration_s: f64) -> bool {
        let t = &self.recorder.trajectory;
        let path = Path2 {
            t: &t.t_s,
            x: &t.x_m,
            y: &t.y_m,
            yaw: Some(&t.yaw_rad),
        };
        let length = self.sim.robot.body_length_m();
        if !tursiops_metrics::settled_to(&path, self.period_s(), window_s, tolerance, length) {
            return false;
        }
        let (start, end) = (t.t_s[0], t.t_s[t.t_s.len() - 1]);
        let turned = tursiops_metrics::heading_change_rad(&path, start, end).abs();
        if turned >= std::f64::consts::PI {
            return true;
        }
        // The last window's rate carries it the rest of the way, or not.
        let rate =
            tursiops_metrics::heading_change_rad(&path, end - window_s, end).abs() / window_s;
        rate * (duration_s - self.time_s()) < std::f64::consts::PI - turned
    }

    /// What [`finish`](Stepper::finish) would return now, the run going on (a copy of
    /// the trajectory so far).
    ///
    /// # Errors
    /// [`Error::Metrics`] when the path is too short for the metrics.
    pub fn result(&self) -> Result<SimulationResult, Error> {
        self.result_of(self.recorder.trajectory.clone(), self.sim.metrics_window_s)
    }

    fn result_of(
        &self,
        traj: Trajectory,
        window_s: Option<f64>,
    ) -> Result<SimulationResult, Error> {
        let final_state = State(self.y);
        let e0 = self.dynamics.kinetic_energy(
            &self.start.linear_velocity(),
            &self.start.angular_velocity(),
        );
        let e1 = self.dynamics.kinetic_energy(
            &final_state.linear_velocity(),
            &final_state.angular_velocity(),
        );
        let period = self.period_s();
        let metrics = turning_metrics(
            &Path2 {
                t: &traj.t_s,
                x: &traj.x_m,
                y: &traj.y_m,
                yaw: Some(&traj.yaw_rad),
            },
            &MetricsOptions {
                window_s,
                ..MetricsOptions::new(period, self.sim.robot.body_length_m())
            },
        )?;
        let (steps, evaluations) = match &self.backend {
            Backend::Native {
                method: Method::Dopri { dopri, .. },
                ..
            } => (dopri.accepted, self.evaluations),
            #[cfg(feature = "rapier")]
            Backend::Rapier(_) => (self.n, self.n as u64),
            Backend::Native { .. } => (self.n, self.evaluations),
        };
        Ok(SimulationResult {
            trajectory: traj,
            metrics,
            period_s: period,
            kinetic_energy_start_j: e0,
            kinetic_energy_end_j: e1,
            final_state,
            steps,
            evaluations,
            clipped: self.clipped,
            step_s: self.dt_s,
            duration_s: self.time_s(),
            estimated_error: None,
        })
    }

    /// Hands the commands taken since the last step to the servos.
    fn apply_commands(&mut self) -> Result<(), Error> {
        if self
            .commands
            .pending
            .iter()
            .all(|p| matches!(p, Pending::Keep))
        {
            return Ok(());
        }
        let t = self.time_s();
        let horizon = self.control_every as f64 * self.dt_s;
        #[cfg(feature = "rapier")]
        let first = !self.drive().commanded();
        let pending = &mut self.commands.pending;
        let drive = match &mut self.backend {
            Backend::Native { sim, method } => {
                if let Method::Dopri { run, .. } = method {
                    run.system_changed();
                }
                sim.gait_mut()
            }
            #[cfg(feature = "rapier")]
            Backend::Rapier(r) => r.gait_mut(),
        };
        for (j, p) in pending.iter_mut().enumerate() {
            match std::mem::replace(p, Pending::Keep) {
                Pending::Keep => {}
                Pending::Release => drive.release(JointId(j)),
                Pending::Set(c) => {
                    let c = drive.command(t, JointId(j), c, horizon);
                    self.clipped.angle += u64::from(c.angle);
                    self.clipped.rate += u64::from(c.rate);
                }
            }
        }
        #[cfg(feature = "rapier")]
        if first && let Backend::Rapier(r) = &mut self.backend {
            // Joints the gait held still were merged into their parents: drive them.
            r.rebuild()?;
        }
        Ok(())
    }

    fn drive(&self) -> &Drive<'a> {
        match &self.backend {
            Backend::Native { sim, .. } => sim.gait(),
            #[cfg(feature = "rapier")]
            Backend::Rapier(r) => r.gait(),
        }
    }

    fn sample_joints(&mut self) {
        let t = self.time_s();
        let mut joints = std::mem::take(&mut self.joints);
        self.drive().sample(t, &mut joints);
        self.joints = joints;
    }

    /// Advances to grid step `end`, recording on the way.
    fn advance(&mut self, end: usize) -> Result<(), Error> {
        let dt = self.dt_s;
        let Stepper {
            sim,
            backend,
            y,
            n,
            steps,
            recorder,
            evaluations,
            dt_out,
            ..
        } = self;
        let (from, steps, every) = (*n, *steps, recorder.every);
        match backend {
            Backend::Native {
                sim: native,
                method,
            } => {
                let mut counted = Counted {
                    inner: native.as_mut(),
                    evaluations: 0,
                };
                let result = (|| -> Result<(), Error> {
                    match method {
                        Method::Rk4 => {
                            fixed(&mut counted, &mut Rk4, y, from, end, dt, recorder, sim)
                        }
                        Method::Euler => fixed(
                            &mut counted,
                            &mut SemiImplicitEuler,
                            y,
                            from,
                            end,
                            dt,
                            recorder,
                            sim,
                        ),
                        Method::Custom(i) => {
                            fixed(&mut counted, i, y, from, end, dt, recorder, sim)
                        }
                        Method::Dopri { dopri, run } => {
                            for k in from + 1..=end {
                                let recorded = k.is_multiple_of(every) || k == steps;
                                if !(recorded || k == end) {
                                    continue;
                                }
                                // Record times as multiples of the output interval (the
                                // adaptive driver's own grid), others as multiples of dt.
                                let target = if k.is_multiple_of(every) {
                                    (k / every) as f64 * *dt_out
                                } else {
                                    k as f64 * dt
                                };
                                let t = dopri.advance(run, &mut counted, y, target)?;
                                if recorded {
                                    recorder.record(sim, counted.inner.gait(), t, y);
                                }
                            }
                            Ok(())
                        }
                    }
                })();
                *evaluations += counted.evaluations;
                result?;
            }
            #[cfg(feature = "rapier")]
            Backend::Rapier(r) => {
                for k in from + 1..=end {
                    r.step()?;
                    if k.is_multiple_of(every) || k == steps {
                        let s = r.state();
                        recorder.record(sim, r.gait(), r.time_s(), &s.0);
                    }
                }
                *y = r.state().0;
                *evaluations += (end - from) as u64;
            }
        }
        *n = end;
        Ok(())
    }
}

/// A command's target angle and rate must be finite.
fn finite_command(joint: &str, command: &JointCommand) -> Result<(), Error> {
    for (key, v) in [
        ("angle_rad", command.angle_rad),
        ("rate_rad_s", command.rate_rad_s),
    ] {
        if !v.is_finite() {
            return Err(Error::InvalidValue {
                key: format!("command to `{joint}`: {key}"),
                value: tursiops_robot::shown_number(v),
                reason: "must be finite".into(),
            });
        }
    }
    Ok(())
}

/// Fixed steps from grid step `from` to `to`, recording on the way.
#[allow(clippy::too_many_arguments)]
fn fixed<I: Integrator + ?Sized>(
    sys: &mut Counted<'_, Simulator<'_, dyn ForceModel, Drive<'_>>>,
    integrator: &mut I,
    y: &mut StateVector,
    from: usize,
    to: usize,
    dt: f64,
    recorder: &mut Recorder,
    sim: &Simulation,
) -> Result<(), Error> {
    for n in from + 1..=to {
        // As `tursiops_dynamics::integrate` computes the times.
        let t = (n - 1) as f64 * dt;
        integrator.step(sys, t, y, dt);
        let t1 = n as f64 * dt;
        check_divergence(t1, y)?;
        if n.is_multiple_of(recorder.every) || n == recorder.steps {
            recorder.record(sim, sys.inner.gait(), t1, y);
        }
    }
    Ok(())
}

/// One recorded row as a streaming run hands it out ([`Stepper::stream`]): the path,
/// velocities and energy, and the columns [`Record`] asks for.
#[derive(Clone, Copy, Debug)]
pub struct RecordedRow<'r> {
    /// Time, s.
    pub t_s: f64,
    /// World position of the centre of mass, m.
    pub position_m: [f64; 3],
    /// Heading, rad, in (-pi, pi].
    pub yaw_rad: f64,
    /// Body-frame surge and sway velocities, m/s, and yaw rate, rad/s.
    pub u_m_s: f64,
    /// Body-frame sway velocity, m/s.
    pub v_m_s: f64,
    /// Body-frame yaw rate, rad/s.
    pub r_rad_s: f64,
    /// Kinetic energy of body and added mass, J.
    pub kinetic_energy_j: f64,
    /// Roll, pitch (rad), heave velocity (m/s), roll and pitch rates (rad/s), with
    /// [`Record::attitude`].
    pub attitude: Option<[f64; 5]>,
    /// Every joint's angle and rate (indexed by joint), with [`Record::joints`]; empty
    /// otherwise.
    pub joints: &'r [JointMotion],
    /// Each force component's name and body-frame wrench about the body origin
    /// `[X, Y, Z, K, M, N]`, with [`Record::forces`]; empty otherwise.
    pub forces: &'r [(String, [f64; 6])],
}

/// Where a streaming run's rows go ([`Stepper::stream`]).
pub type RowSink<'a> = Box<dyn FnMut(&RecordedRow<'_>) -> std::io::Result<()> + Send + 'a>;

/// Writes the trajectory's rows.
struct Recorder<'a> {
    trajectory: Trajectory,
    options: Record,
    every: usize,
    steps: usize,
    dynamics: BodyDynamics,
    /// Joint motions and kinematics at a row's time (for the joint and force columns).
    motions: Vec<JointMotion>,
    kinematics: Kinematics,
    /// Where the rows go as they are made ([`Stepper::stream`]), and the first failure.
    sink: Option<RowSink<'a>>,
    sink_error: Option<(f64, std::io::Error)>,
    /// The force columns of the row being streamed (the names kept from the first).
    forces: Vec<(String, [f64; 6])>,
}

impl Recorder<'_> {
    fn record(&mut self, sim: &Simulation, drive: &Drive<'_>, t: f64, y: &StateVector) {
        if self.sink.is_some() {
            self.stream(sim, drive, t, y);
            return;
        }
        let (s, lin, ang, _) = self.push_path(t, y);
        let traj = &mut self.trajectory;
        let o = self.options;
        if o.attitude {
            let (roll, pitch, _) = s.attitude().euler_angles();
            traj.roll_rad.push(roll);
            traj.pitch_rad.push(pitch);
            traj.w_m_s.push(lin.z);
            traj.p_rad_s.push(ang.x);
            traj.q_rad_s.push(ang.y);
        }
        if o.joints || o.forces {
            drive.sample(t, &mut self.motions);
        }
        if o.joints {
            for (j, m) in self.motions.iter().enumerate() {
                traj.joint_angle_rad[j].push(m.angle_rad);
                traj.joint_rate_rad_s[j].push(m.rate_rad_s);
            }
        }
        if o.forces {
            self.evaluate_forces(sim, t, &s);
            let traj = &mut self.trajectory;
            if traj.forces.is_empty() || traj.t_s.len() == 1 {
                traj.forces = self
                    .forces
                    .iter()
                    .map(|(name, _)| ForceColumn {
                        name: name.clone(),
                        wrench: Vec::new(),
                    })
                    .collect();
            }
            for (c, (_, row)) in traj.forces.iter_mut().zip(&self.forces) {
                c.wrench.push(*row);
            }
        }
    }

    /// Each force component's name and wrench at this row into `forces` (the names kept
    /// from the first row, no allocation after it).
    fn evaluate_forces(&mut self, sim: &Simulation, t: f64, s: &State) {
        self.kinematics.update(&sim.robot, &self.motions);
        let body = BodyState {
            linear_velocity_m_s: s.linear_velocity(),
            angular_velocity_rad_s: s.angular_velocity(),
            attitude: s.attitude(),
        };
        let input = ForceInput::new(&sim.robot, &self.kinematics, &body, t);
        let forces = &mut self.forces;
        let mut i = 0;
        sim.model.for_each_component(&input, &mut |name, w| {
            let row = [
                w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z,
            ];
            match forces.get_mut(i) {
                Some(c) => c.1 = row,
                None => forces.push((name.to_string(), row)),
            }
            i += 1;
        });
        forces.truncate(i);
    }

    /// Pushes a row's path, velocities and energy (what the metrics need); returns the
    /// state, its body-frame linear and angular velocities and the kinetic energy.
    fn push_path(&mut self, t: f64, y: &StateVector) -> (State, Vec3, Vec3, f64) {
        let s = State(*y);
        let (lin, ang) = (s.linear_velocity(), s.angular_velocity());
        let kinetic_energy_j = self.dynamics.kinetic_energy(&lin, &ang);
        let traj = &mut self.trajectory;
        traj.t_s.push(t);
        traj.x_m.push(y[0]);
        traj.y_m.push(y[1]);
        traj.z_m.push(y[2]);
        traj.yaw_rad.push(s.yaw());
        traj.u_m_s.push(lin.x);
        traj.v_m_s.push(lin.y);
        traj.r_rad_s.push(ang.z);
        traj.kinetic_energy_j.push(kinetic_energy_j);
        (s, lin, ang, kinetic_energy_j)
    }

    /// A row to the sink: the path columns kept for the metrics, the rest handed out.
    fn stream(&mut self, sim: &Simulation, drive: &Drive<'_>, t: f64, y: &StateVector) {
        let (s, lin, ang, kinetic_energy_j) = self.push_path(t, y);
        if self.sink_error.is_some() {
            return;
        }
        let o = self.options;
        let attitude = o.attitude.then(|| {
            let (roll, pitch, _) = s.attitude().euler_angles();
            [roll, pitch, lin.z, ang.x, ang.y]
        });
        if o.joints || o.forces {
            drive.sample(t, &mut self.motions);
        }
        if o.forces {
            self.evaluate_forces(sim, t, &s);
        }
        let row = RecordedRow {
            t_s: t,
            position_m: [y[0], y[1], y[2]],
            yaw_rad: s.yaw(),
            u_m_s: lin.x,
            v_m_s: lin.y,
            r_rad_s: ang.z,
            kinetic_energy_j,
            attitude,
            joints: if o.joints { &self.motions } else { &[] },
            forces: if o.forces { &self.forces } else { &[] },
        };
        if let Some(sink) = self.sink.as_mut()
            && let Err(e) = sink(&row)
        {
            self.sink_error = Some((t, e));
        }
    }
}
