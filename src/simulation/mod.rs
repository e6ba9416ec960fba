use tursiops_dynamics::{
    DynamicsOptions, Integrator, IntegratorKind, OdeSystem, State, StateVector,
};
use tursiops_gait::{GaitParams, JointNames, PatternGait};
use tursiops_hydro::{ForceModel, ModelSpec};
use tursiops_metrics::TurningMetrics;
use tursiops_robot::{JointId, JointMotion, JointTrajectory, Robot, Vec3};

use crate::control::{Base, Commands, JointCommand};

use crate::error::Error;

mod explain;
mod stability;
mod stepper;
pub use explain::{ComponentMean, Explanation};
pub use stability::{ComponentDerivatives, Stability};
pub use stepper::{ClipCounts, RecordedRow, RowSink, Stepper};

/// How [`Simulation::hold`] holds a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointHold {
    /// At an angle, rad.
    Angle(f64),
    /// Turning at a rate, rad/s (a continuous joint: a propeller's shaft).
    Rate(f64),
}

/// Every joint at rest: the gait of a vehicle that swims by its propeller and steers by
/// held control surfaces. Its metrics average over cycles of one second.
struct AtRest;

static AT_REST: AtRest = AtRest;

impl JointTrajectory for AtRest {
    fn sample(&self, _t_s: f64, out: &mut [JointMotion]) {
        out.fill(JointMotion::default());
    }

    fn period_s(&self) -> f64 {
        1.0
    }

    fn constant_angle(&self, _joint: JointId) -> Option<f64> {
        Some(0.0)
    }
}

/// The pattern gait of `params` on `robot` as a simulation drives it, or `None` for a
/// robot without the gait's caudal joint swimming straight: a vehicle such as the REMUS
/// 100, driven by its holds and propeller with every other joint at rest.
///
/// # Errors
/// As [`PatternGait::with_joints`]: a pattern whose joints the robot lacks, a setting
/// out of range.
pub fn pattern_gait(
    robot: &Robot,
    params: GaitParams,
    names: &JointNames,
) -> Result<Option<PatternGait>, tursiops_gait::GaitError> {
    let has_caudal = robot.joints().iter().any(|j| j.name == names.caudal);
    if !has_caudal && params.pattern == tursiops_gait::Pattern::Straight {
        return Ok(None);
    }
    PatternGait::with_joints(robot, params, names).map(Some)
}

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
    /// Roll, rad (recorded with [`Record::attitude`]; empty otherwise, as are the next four).
    pub roll_rad: Vec<f64>,
    /// Pitch, rad.
    pub pitch_rad: Vec<f64>,
    /// Body-frame heave velocity, m/s.
    pub w_m_s: Vec<f64>,
    /// Body-frame roll rate, rad/s.
    pub p_rad_s: Vec<f64>,
    /// Body-frame pitch rate, rad/s.
    pub q_rad_s: Vec<f64>,
    /// Every joint's angle, rad: one column per joint, indexed by `JointId` (recorded
    /// with [`Record::joints`]; empty otherwise).
    pub joint_angle_rad: Vec<Vec<f64>>,
    /// Every joint's rate, rad/s, as `joint_angle_rad`.
    pub joint_rate_rad_s: Vec<Vec<f64>>,
    /// The force model's wrench by component (recorded with [`Record::forces`]).
    pub forces: Vec<ForceColumn>,
}

/// One component of the force model's wrench along a trajectory.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ForceColumn {
    /// The component's name (as `ForceModel::for_each_component` gives it).
    pub name: String,
    /// Body-frame wrench about the body origin at each row: `[X, Y, Z, K, M, N]`, N and
    /// N m.
    pub wrench: Vec<[f64; 6]>,
}

/// What a trajectory records beside the planar path, velocities and energy (all off by
/// default: a long sweep keeps only what its metrics need).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Record {
    /// Roll, pitch, heave velocity, roll and pitch rates.
    pub attitude: bool,
    /// Every joint's angle and rate.
    pub joints: bool,
    /// The force model's wrench by component (one extra force evaluation per row).
    pub forces: bool,
}

impl Trajectory {
    fn with_capacity(n: usize, record: Record, joints: usize) -> Trajectory {
        let column = |on: bool| Vec::with_capacity(if on { n } else { 0 });
        let per_joint = || {
            if record.joints {
                (0..joints).map(|_| Vec::with_capacity(n)).collect()
            } else {
                Vec::new()
            }
        };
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
            roll_rad: column(record.attitude),
            pitch_rad: column(record.attitude),
            w_m_s: column(record.attitude),
            p_rad_s: column(record.attitude),
            q_rad_s: column(record.attitude),
            joint_angle_rad: per_joint(),
            joint_rate_rad_s: per_joint(),
            forces: Vec::new(),
        }
    }

    /// Drops every row, keeping the columns.
    fn clear(&mut self) {
        for c in [
            &mut self.t_s,
            &mut self.x_m,
            &mut self.y_m,
            &mut self.z_m,
            &mut self.yaw_rad,
            &mut self.u_m_s,
            &mut self.v_m_s,
            &mut self.r_rad_s,
            &mut self.kinetic_energy_j,
            &mut self.roll_rad,
            &mut self.pitch_rad,
            &mut self.w_m_s,
            &mut self.p_rad_s,
            &mut self.q_rad_s,
        ] {
            c.clear();
        }
        for c in self
            .joint_angle_rad
            .iter_mut()
            .chain(self.joint_rate_rad_s.iter_mut())
        {
            c.clear();
        }
        self.forces.clear();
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

/// A value for a message, in exponent form when huge or tiny: `1e300`, not three hundred
/// digits.
fn shown(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-5..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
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
    /// Joint commands clipped to the joints' limits (none without a controller).
    pub clipped: ClipCounts,
    /// The time step taken, s (Dormand-Prince: its output interval).
    pub step_s: f64,
    /// The duration simulated, s: the whole, or less when the run stopped once settled.
    pub duration_s: f64,
    /// Under a [`tolerance`](Simulation::tolerance): the relative error of the turning
    /// metrics estimated by step halving; `None` for a fixed step.
    pub estimated_error: Option<f64>,
}

/// The default control rate, Hz.
pub const DEFAULT_CONTROL_RATE_HZ: f64 = 50.0;

/// The relative error of the turning metrics the command line and the spec aim for.
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

/// The step of a [`Stepper`] under a tolerance, s.
const STEPPING_DT_S: f64 = 1e-3;

/// A tolerance run's first step is the fastest period over this.
const AUTO_STEPS_PER_PERIOD: f64 = 32.0;

/// Its smallest step, s: below it the check stops halving.
const MIN_AUTO_STEP_S: f64 = 1e-4;

/// The window over which a run must have settled: at least ten gait cycles and 20 s,
/// in whole cycles.
pub(super) fn settle_window_s(period_s: f64) -> f64 {
    (20.0 / period_s).ceil().max(10.0) * period_s
}

/// The largest relative change between two runs' turning metrics: the yaw rate (on the
/// scale of a hundredth of the speed over the body length at least, a circle of a hundred
/// body lengths, so that a straight run's zero is not divided by), the speed and surge,
/// and the radius of a turn.
fn metrics_change(a: &TurningMetrics, b: &TurningMetrics, robot: &Robot) -> f64 {
    let length = robot.body_length_m();
    let speed = b
        .speed_m_s
        .abs()
        .max(tursiops_metrics::MIN_SWIMMING_SPEED_M_S);
    let straight = tursiops_metrics::STRAIGHT_YAW_SCALE * speed / length;
    let mut change =
        (a.yaw_rate_rad_s - b.yaw_rate_rad_s).abs() / b.yaw_rate_rad_s.abs().max(straight);
    change = change.max((a.speed_m_s - b.speed_m_s).abs() / speed);
    change = change.max((a.surge_m_s - b.surge_m_s).abs() / speed);
    if a.radius_m.is_finite() && b.radius_m.is_finite() {
        change = change.max((a.radius_m - b.radius_m).abs() / b.radius_m);
    } else if a.radius_m.is_finite() != b.radius_m.is_finite() {
        // One straight, one turning: only a small turn can be either.
        change = change.max((a.yaw_rate_rad_s - b.yaw_rate_rad_s).abs() / straight);
    }
    change
}

/// A time step and how often its rows are recorded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Grid {
    pub dt_s: f64,
    pub record_every: usize,
}

impl Grid {
    /// `dt_s` recorded at 100 Hz or every step, whichever is finer.
    fn auto(dt_s: f64) -> Grid {
        Grid {
            dt_s,
            record_every: ((0.01 / dt_s).floor() as usize).max(1),
        }
    }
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
    holds: Vec<(JointId, JointHold)>,
    duration_s: f64,
    dt_s: f64,
    /// Whether `run` picks the step itself, by step halving to `tolerance`.
    auto_step: bool,
    /// Relative error of the turning metrics the run aims for.
    tolerance: f64,
    /// Whether `run` stops once the metrics have settled to `tolerance`.
    stop_when_settled: bool,
    integrator: IntegratorKind,
    dynamics: DynamicsOptions,
    initial_twist: [f64; 6],
    initial_heading_rad: f64,
    initial_position_m: [f64; 2],
    record_every: usize,
    record: Record,
    control_rate_hz: f64,
    metrics_window_s: Option<f64>,
    #[cfg(feature = "rapier")]
    tank: Option<tursiops_rapier::Tank>,
}

impl Simulation {
    /// The embedded dolphin under the embedded paper model, with the defaults of
    /// [`new`](Simulation::new).
    pub fn dolphin() -> Result<Simulation, Error> {
        let robot = Robot::dolphin()?;
        let model = ModelSpec::paper()?.build(&robot)?;
        Ok(Simulation::new(robot, Box::new(model)))
    }

    /// A simulation of `robot` under `model` with the default settings: straight gait,
    /// 300 s at 1 ms with RK4, in the paper's planar mode (eq. 50: surge, sway, yaw) with
    /// the Munk moment, from rest at the origin heading along x, control at 50 Hz. Use
    /// [`dynamics`](Simulation::dynamics) for the full 6-DOF motion.
    #[must_use]
    pub fn new(robot: Robot, model: Box<dyn ForceModel>) -> Simulation {
        Simulation {
            robot,
            model,
            gait: GaitParams::default(),
            joint_names: JointNames::default(),
            custom_gait: None,
            holds: Vec::new(),
            duration_s: 300.0,
            dt_s: 1e-3,
            auto_step: false,
            tolerance: DEFAULT_TOLERANCE,
            stop_when_settled: false,
            integrator: IntegratorKind::Rk4,
            dynamics: DynamicsOptions {
                munk_moment: true,
                planar: true,
            },
            initial_twist: [0.0; 6],
            initial_heading_rad: 0.0,
            initial_position_m: [0.0; 2],
            record_every: 10,
            record: Record::default(),
            control_rate_hz: DEFAULT_CONTROL_RATE_HZ,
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

    /// Fixed time step, s (default 0.001), in place of a step chosen for a
    /// [`tolerance`](Simulation::tolerance) (the last of the two called decides).
    #[must_use]
    pub fn dt_s(mut self, dt: f64) -> Simulation {
        self.dt_s = dt;
        self.auto_step = false;
        self
    }

    /// Aim the turning metrics of [`run`](Simulation::run) at a relative error of `tol`
    /// (the CLI's default is [`DEFAULT_TOLERANCE`]): `run` takes the largest step a
    /// step-halving check accepts (the error of RK4's or Euler's metrics estimated by
    /// Richardson from three steps `dt`, `dt/2`, `dt/4`, with the order the two changes
    /// show, starting from a 32nd of the gait's fastest period)
    /// and stops once the metrics have settled to `tol` over whole cycles (see
    /// [`full_duration`](Simulation::full_duration)), the duration its most. The result
    /// says which step it took and the error it estimated. Dormand-Prince takes its own
    /// steps and is run once; a [`Stepper`] (closed loop, streamed output) takes 1 ms
    /// ([`step_s`](Simulation::step_s)), or a fixed step from [`dt_s`](Simulation::dt_s).
    ///
    /// ```
    /// use tursiops::{GaitParams, Pattern, Simulation};
    /// let sim = Simulation::dolphin()?
    ///     .gait(GaitParams { pattern: Pattern::HeadOffset, head_offset_rad: 0.5, ..GaitParams::default() })
    ///     .tolerance(1e-4);
    /// let r = sim.run()?;
    /// assert!(r.step_s > 0.005 && r.estimated_error.unwrap() <= 1e-4); // not 1 ms
    /// assert!(r.duration_s < 300.0); // stopped once settled
    /// # Ok::<(), tursiops::Error>(())
    /// ```
    #[must_use]
    pub fn tolerance(mut self, tol: f64) -> Simulation {
        self.tolerance = tol;
        self.auto_step = true;
        self.stop_when_settled = true;
        self
    }

    /// Whether [`run`](Simulation::run) integrates the whole duration (`true`, the
    /// default of [`new`](Simulation::new)) or stops once the turning metrics have settled
    /// to the tolerance over three windows of at least ten gait cycles and 20 s (see
    /// `tursiops_metrics::settled_to`: the last window's cycles repeat, and what is left
    /// of the transient, extrapolated from the windows' means, is within the tolerance),
    /// and a turn has gone half round (for its tactical diameter) or never will within
    /// the duration. A stopped run averages its metrics over its last window.
    #[must_use]
    pub fn full_duration(mut self, full: bool) -> Simulation {
        self.stop_when_settled = !full;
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

    /// Initial world position of the centre of mass in the horizontal plane `[x, y]`, m;
    /// default the origin.
    #[must_use]
    pub fn initial_position_m(mut self, xy: [f64; 2]) -> Simulation {
        self.initial_position_m = xy;
        self
    }

    /// What the trajectory records beside the planar path (default: nothing more).
    #[must_use]
    pub fn record(mut self, record: Record) -> Simulation {
        self.record = record;
        self
    }

    /// How often a controller is called, Hz (default 50): a [`Stepper`] step is one
    /// control interval, rounded to a whole number of time steps.
    #[must_use]
    pub fn control_rate_hz(mut self, hz: f64) -> Simulation {
        self.control_rate_hz = hz;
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

    /// The robot.
    #[must_use]
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// Holds `joint` from the start: at an angle (its servo moves it there with the hydro
    /// file's lag and holds it) or turning at a rate (a propeller's shaft, which spins up
    /// with its lag), whatever the gait does with it. A later hold of the same joint
    /// replaces this one. A propeller the robot's files give turns at their `rate_rpm`
    /// unless held otherwise.
    ///
    /// ```
    /// use tursiops::{JointHold, Robot, Simulation};
    /// let robot = Robot::load("robots/remus100.urdf")?;
    /// let model = tursiops::ModelSpec::load(robot.model_path().unwrap())?.build(&robot)?;
    /// let rudder = robot.joint_id("rudder")?;
    /// let sim = Simulation::new(robot, Box::new(model))
    ///     .hold(rudder, JointHold::Angle(10f64.to_radians()))
    ///     .dynamics(tursiops::DynamicsOptions { planar: false, ..Default::default() })
    ///     .dt_s(0.01)
    ///     .duration_s(40.0);
    /// let result = sim.run()?;
    /// assert!(result.metrics.yaw_rate_rad_s < -0.05); // trailing edge to starboard: a right turn
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn hold(mut self, joint: JointId, hold: JointHold) -> Simulation {
        self.holds.retain(|(j, _)| *j != joint);
        self.holds.push((joint, hold));
        self
    }

    /// The commands every run starts with: the holds, and a propeller at its rate.
    fn initial_commands(&self) -> Commands {
        let mut commands = Commands::new(self.robot.joints().len());
        if let Some(p) = self.robot.propeller() {
            commands.set(p.joint, JointCommand::track(0.0, p.rate_rad_s));
        }
        for (joint, hold) in &self.holds {
            let command = match *hold {
                JointHold::Angle(a) => JointCommand::hold(a),
                JointHold::Rate(r) => JointCommand::track(0.0, r),
            };
            commands.set(*joint, command);
        }
        commands
    }

    /// The gait the joints follow when not commanded: the pattern, or, for a robot
    /// without the gait's caudal joint swimming straight (a vehicle driven by its holds
    /// and propeller), every joint at rest.
    fn base_gait(&self) -> Result<Base<'_>, Error> {
        Ok(match &self.custom_gait {
            Some(g) => Base::Custom(g.as_ref()),
            None => match pattern_gait(&self.robot, self.gait, &self.joint_names)? {
                Some(g) => Base::Pattern(Box::new(g)),
                None => Base::Custom(&AT_REST),
            },
        })
    }

    /// Runs the simulation and computes the turning metrics: [`start`](Simulation::start)
    /// and [`Stepper::step`] to the end, every joint on the gait.
    pub fn run(&self) -> Result<SimulationResult, Error> {
        if !self.auto_step {
            return self.run_on(self.grid());
        }
        let order = match self.integrator {
            IntegratorKind::Rk4 => 4,
            IntegratorKind::Euler | IntegratorKind::Rapier => 1,
            // Dormand-Prince controls its own error: one run on the output grid.
            IntegratorKind::Dopri5 { .. } => return self.run_on(self.grid()),
        };
        // Step halving: Richardson's estimate of the finest run's error from three steps,
        // with the order observed from the two changes (at most the method's: a gait
        // whose forcing is not smooth in time converges more slowly than RK4's fourth
        // order), e = |d2| / (2^p - 1).
        let mut dt = self.fastest_period_s()? / AUTO_STEPS_PER_PERIOD;
        let coarse = self.run_on(Grid::auto(dt))?;
        let mut middle = self.run_on(Grid::auto(dt / 2.0))?;
        let mut d1 = metrics_change(&coarse.metrics, &middle.metrics, &self.robot);
        loop {
            let mut fine = self.run_on(Grid::auto(dt / 4.0))?;
            let d2 = metrics_change(&middle.metrics, &fine.metrics, &self.robot);
            let observed = if d2 > 0.0 && d1 > d2 {
                (d1 / d2).log2().min(f64::from(order))
            } else {
                1.0
            };
            let error = d2 / (2f64.powf(observed.max(1.0)) - 1.0);
            if error <= self.tolerance || dt / 4.0 <= MIN_AUTO_STEP_S {
                fine.estimated_error = Some(error);
                return Ok(fine);
            }
            dt /= 2.0;
            middle = fine;
            d1 = d2;
        }
    }

    /// One open-loop run on `grid`, stopped once settled where the simulation says so.
    fn run_on(&self, grid: Grid) -> Result<SimulationResult, Error> {
        let mut run = self.start_impl(None::<tursiops_dynamics::Rk4>, grid)?;
        if !self.stop_when_settled {
            run.run(&mut ())?;
            return run.finish();
        }
        let window = settle_window_s(run.period_s());
        let mut next = 3.0 * window;
        while !run.is_finished() {
            run.control(&mut ())?;
            run.step()?;
            if run.time_s() >= next && !run.is_finished() {
                next = run.time_s() + window / 4.0;
                if run.settled(window, self.tolerance, self.duration_s) {
                    return run.finish_settled(window);
                }
            }
        }
        run.finish()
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
        let mut run = self.start_with(integrator)?;
        run.run(&mut ())?;
        run.finish()
    }

    /// The time step a [`Stepper`] takes, s (for adaptive methods, the output interval's
    /// unit): the fixed step, or under a [`tolerance`](Simulation::tolerance) 1 ms (rows
    /// recorded at 100 Hz).
    #[must_use]
    pub fn step_s(&self) -> f64 {
        self.grid().dt_s
    }

    /// The grid a [`Stepper`] runs on: the fixed step and its recording interval, or (a
    /// tolerance) 1 ms recorded at 100 Hz.
    pub(super) fn grid(&self) -> Grid {
        if self.auto_step {
            // Stepping (closed loop, a streamed trajectory) is not checked against the
            // tolerance: it keeps the 1 ms step it was tuned at, rows at 100 Hz.
            Grid {
                dt_s: STEPPING_DT_S,
                record_every: 10,
            }
        } else {
            Grid {
                dt_s: self.dt_s,
                record_every: self.record_every,
            }
        }
    }

    /// The checks every run makes before its first step, which the CLI makes too: the
    /// initial conditions are finite, the control rate is positive, a fixed step resolves
    /// the gait's fastest oscillation (at most an eighth of its period: a longer step
    /// aliases the forcing), and tank walls have the rapier backend.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the setting and its value.
    pub fn check(&self) -> Result<(), Error> {
        self.check_grid(self.grid())
    }

    fn check_grid(&self, grid: Grid) -> Result<(), Error> {
        let invalid = |key: &str, v: f64, reason: String| Error::InvalidValue {
            key: key.into(),
            value: shown(v),
            reason,
        };
        if self.auto_step
            && !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0)
        {
            return Err(invalid(
                "tolerance",
                self.tolerance,
                "must be between 0 and 1".into(),
            ));
        }
        simulation_size(self.duration_s, grid.dt_s, grid.record_every)?;
        for (i, v) in self.initial_twist.iter().enumerate() {
            if !v.is_finite() {
                return Err(invalid(
                    &format!("initial_twist[{i}]"),
                    *v,
                    "must be finite".into(),
                ));
            }
        }
        for (i, v) in self.initial_position_m.iter().enumerate() {
            if !v.is_finite() {
                return Err(invalid(
                    &format!("initial_position_m[{i}]"),
                    *v,
                    "must be finite".into(),
                ));
            }
        }
        if !self.initial_heading_rad.is_finite() {
            return Err(invalid(
                "initial_heading_rad",
                self.initial_heading_rad,
                "must be finite".into(),
            ));
        }
        if let IntegratorKind::Dopri5 { rtol, atol } = self.integrator {
            for (key, v) in [("rtol", rtol), ("atol", atol)] {
                if !(v.is_finite() && v > 0.0 && v < 1.0) {
                    return Err(invalid(
                        key,
                        v,
                        "must be between 0 and 1 (a tolerance of 1 or more controls nothing)"
                            .into(),
                    ));
                }
            }
        }
        if self.dynamics.planar
            && let Some(i) = [2, 3, 4]
                .into_iter()
                .find(|&i| self.initial_twist[i] != 0.0)
        {
            return Err(invalid(
                "initial_twist",
                self.initial_twist[i],
                format!(
                    "component {} (heave, roll or pitch) must be 0 in a planar run, which holds them there: use the six-DOF dynamics",
                    i + 1
                ),
            ));
        }
        if !(self.control_rate_hz.is_finite() && self.control_rate_hz > 0.0) {
            return Err(invalid(
                "control_rate_hz",
                self.control_rate_hz,
                "must be finite and positive".into(),
            ));
        }
        if !matches!(self.integrator, IntegratorKind::Dopri5 { .. }) {
            let fastest = self.fastest_period_s()?;
            let limit = fastest / 8.0;
            if grid.dt_s > limit {
                return Err(invalid(
                    "dt_s",
                    grid.dt_s,
                    format!(
                        "too coarse for the gait: at most {limit:.4} s (an eighth of the fastest period, {fastest:.4} s)"
                    ),
                ));
            }
        }
        #[cfg(feature = "rapier")]
        if self.tank.is_some() && self.integrator != IntegratorKind::Rapier {
            return Err(Error::InvalidValue {
                key: "tank".into(),
                value: "walls".into(),
                reason: "tank walls need the rapier integrator (the native ones have no contacts)"
                    .into(),
            });
        }
        Ok(())
    }

    /// The period of the gait's fastest oscillation, s.
    fn fastest_period_s(&self) -> Result<f64, Error> {
        Ok(self.base_gait()?.trajectory().fastest_period_s())
    }

    /// The control interval in time steps (at least one).
    fn control_every(&self, dt_s: f64) -> Result<usize, Error> {
        let every = (1.0 / (self.control_rate_hz * dt_s)).round();
        Ok(if every.is_finite() && every >= 1.0 {
            // At most the whole run: a slower rate is one interval.
            every.min(MAX_STEPS as f64) as usize
        } else {
            1
        })
    }

    /// The state at t = 0: the initial pose and twist (heave, roll and pitch zeroed in
    /// the planar mode).
    fn initial_state(&self) -> Result<State, Error> {
        let [u, v, w, p, q, r] = self.initial_twist;
        let mut lin = Vec3::new(u, v, w);
        let mut ang = Vec3::new(p, q, r);
        if self.dynamics.planar {
            lin.z = 0.0;
            ang.x = 0.0;
            ang.y = 0.0;
        }
        let heading =
            nalgebra::UnitQuaternion::from_axis_angle(&Vec3::z_axis(), self.initial_heading_rad);
        let [x, y] = self.initial_position_m;
        Ok(State::new(Vec3::new(x, y, 0.0), heading, lin, ang))
    }

    /// What to try when this simulation diverges.
    fn divergence_advice(&self) -> &'static str {
        match self.integrator {
            IntegratorKind::Dopri5 { .. } => {
                "the adaptive step controls the integration error, so the force model drives the body away: check its coefficients"
            }
            _ => {
                "try a shorter time step (dt_s) or the adaptive dopri5; if it diverges at every step, the force model drives the body away: check its coefficients"
            }
        }
    }
}
