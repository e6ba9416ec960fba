//! Integrators on the flat state vector, keeping the attitude on the unit quaternions
//! (renormalised after every step).

use nalgebra::{Quaternion, UnitQuaternion};
use tursiops_robot::Vec3;

use crate::error::DynamicsError;
use crate::state::StateVector;

/// A first-order system `dy/dt = f(t, y)` on the rigid-body state vector.
pub trait OdeSystem {
    /// `f(t, y)`. Must not allocate.
    fn derivative(&mut self, t: f64, y: &StateVector) -> StateVector;

    /// Whether the motion is restricted to the horizontal plane (heave, roll and pitch
    /// held at zero).
    fn planar(&self) -> bool {
        false
    }
}

/// A one-step integration method.
pub trait Integrator {
    /// Advances `y` from `t` by `dt`.
    fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &mut StateVector, dt: f64);

    /// A short name ("rk4", ...).
    fn name(&self) -> &'static str;
}

impl<I: Integrator + ?Sized> Integrator for &mut I {
    #[inline]
    fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &mut StateVector, dt: f64) {
        (**self).step(sys, t, y, dt);
    }

    fn name(&self) -> &'static str {
        (**self).name()
    }
}

/// The classical fourth-order Runge-Kutta method (fixed step).
#[derive(Clone, Copy, Debug, Default)]
pub struct Rk4;

impl Integrator for Rk4 {
    #[inline]
    fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &mut StateVector, dt: f64) {
        let k1 = sys.derivative(t, y);
        let k2 = sys.derivative(t + 0.5 * dt, &(*y + k1 * (0.5 * dt)));
        let k3 = sys.derivative(t + 0.5 * dt, &(*y + k2 * (0.5 * dt)));
        let k4 = sys.derivative(t + dt, &(*y + k3 * dt));
        *y += (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
        finish_step(sys, y);
    }

    fn name(&self) -> &'static str {
        IntegratorKind::Rk4.name()
    }
}

/// Semi-implicit (symplectic) Euler: velocities first, then position and attitude with
/// the new velocities; the attitude advances by the exact exponential map of the new
/// angular velocity. First order, one force evaluation per step.
#[derive(Clone, Copy, Debug, Default)]
pub struct SemiImplicitEuler;

impl Integrator for SemiImplicitEuler {
    #[inline]
    fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &mut StateVector, dt: f64) {
        let d = sys.derivative(t, y);
        for i in 7..13 {
            y[i] += dt * d[i];
        }
        let v = Vec3::new(y[7], y[8], y[9]);
        let w = Vec3::new(y[10], y[11], y[12]);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(y[3], y[4], y[5], y[6]));
        let dx = q * v;
        let q1 = q * UnitQuaternion::from_scaled_axis(w * dt);
        for i in 0..3 {
            y[i] += dt * dx[i];
        }
        let c = q1.quaternion();
        y[3] = c.w;
        y[4] = c.i;
        y[5] = c.j;
        y[6] = c.k;
        finish_step(sys, y);
    }

    fn name(&self) -> &'static str {
        IntegratorKind::Euler.name()
    }
}

/// Ends a step as every built-in method does: heave, roll and pitch held at zero for a
/// planar system, and the attitude quaternion renormalised. A user's [`Integrator`] calls
/// it last in its `step`.
#[inline]
pub fn finish_step<S: OdeSystem + ?Sized>(sys: &S, y: &mut StateVector) {
    if sys.planar() {
        // Hold heave, roll and pitch: z, the quaternion's x/y parts, w, p, q.
        y[2] = 0.0;
        y[4] = 0.0;
        y[5] = 0.0;
        y[9] = 0.0;
        y[10] = 0.0;
        y[11] = 0.0;
    }
    let n = (y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6]).sqrt();
    if n > 0.0 && n.is_finite() {
        for i in 3..7 {
            y[i] /= n;
        }
    }
}

/// The integrators selectable by name (CLI `--integrator`).
///
/// ```
/// use tursiops_dynamics::IntegratorKind;
/// let fixed = IntegratorKind::default(); // classical RK4 at the simulation's dt
/// assert_eq!(fixed, IntegratorKind::Rk4);
/// let adaptive = IntegratorKind::Dopri5 { rtol: 1e-8, atol: 1e-10 }; // error-controlled
/// assert_ne!(adaptive, fixed);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum IntegratorKind {
    /// [`Rk4`].
    #[default]
    Rk4,
    /// [`SemiImplicitEuler`].
    Euler,
    /// Adaptive [`Dopri5`](crate::Dopri5) with these tolerances; output at every record
    /// interval, hit exactly.
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
    /// The rapier3d multibody backend (crate `tursiops-rapier`): body, head and fins as
    /// rigid bodies on multibody joints, first order, fixed step. Run by the facade's
    /// `Simulation` when its `rapier` feature is on; [`integrate`] cannot run it.
    Rapier,
}

impl IntegratorKind {
    /// Every integrator, in the order the tool lists them; Dormand-Prince at its default
    /// tolerances ([`IntegratorKind::DOPRI5`]).
    ///
    /// ```
    /// use tursiops_dynamics::IntegratorKind;
    /// let names: Vec<&str> = IntegratorKind::ALL.iter().map(|k| k.name()).collect();
    /// assert_eq!(names, ["rk4", "euler", "dopri5", "rapier"]);
    /// assert!(IntegratorKind::ALL.iter().all(|k| IntegratorKind::from_name(k.name()).is_some()));
    /// ```
    pub const ALL: [IntegratorKind; 4] = [
        IntegratorKind::Rk4,
        IntegratorKind::Euler,
        IntegratorKind::DOPRI5,
        IntegratorKind::Rapier,
    ];

    /// Dormand-Prince at the tool's default tolerances (rtol 1e-8, atol 1e-10).
    pub const DOPRI5: IntegratorKind = IntegratorKind::Dopri5 {
        rtol: 1e-8,
        atol: 1e-10,
    };

    /// The integrator's short name, as the CLI's `--integrator` and every JSON result
    /// spell it: `rk4`, `euler`, `dopri5` or `rapier`.
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            IntegratorKind::Rk4 => "rk4",
            IntegratorKind::Euler => "euler",
            IntegratorKind::Dopri5 { .. } => "dopri5",
            IntegratorKind::Rapier => "rapier",
        }
    }

    /// The integrator of a short name ([`IntegratorKind::name`]; Dormand-Prince at its
    /// default tolerances), or `None`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<IntegratorKind> {
        IntegratorKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// The speed (any body-frame velocity component) beyond which a state has diverged, m/s.
pub const MAX_SPEED_M_S: f64 = 100.0;
/// The angular rate (any component) beyond which a state has diverged, rad/s.
pub const MAX_RATE_RAD_S: f64 = 1.0e3;
const NAMES: [&str; 13] = [
    "x position",
    "y position",
    "z position",
    "quaternion w",
    "quaternion x",
    "quaternion y",
    "quaternion z",
    "surge velocity u",
    "sway velocity v",
    "heave velocity w",
    "roll rate p",
    "pitch rate q",
    "yaw rate r",
];

/// Checks a state for divergence: any non-finite entry, a speed beyond 100 m/s or a rate
/// beyond 1000 rad/s. Every integrator, native or not, stops on its error.
///
/// # Errors
/// [`DynamicsError::Diverged`] naming the time, the variable and its value.
pub fn check_divergence(t: f64, y: &StateVector) -> Result<(), DynamicsError> {
    // Fast path, once per step: NaN fails every comparison, so one pass of `<=` finds
    // both a non-finite entry and a runaway one; the loop below names it.
    let ok = y.iter().take(7).all(|v| v.abs() < f64::INFINITY)
        && y.iter().skip(7).take(3).all(|v| v.abs() <= MAX_SPEED_M_S)
        && y.iter().skip(10).all(|v| v.abs() <= MAX_RATE_RAD_S);
    if ok {
        return Ok(());
    }
    for (i, v) in y.iter().enumerate() {
        let bound = match i {
            7..=9 => MAX_SPEED_M_S,
            10..=12 => MAX_RATE_RAD_S,
            _ => f64::INFINITY,
        };
        if !v.is_finite() {
            return Err(DynamicsError::Diverged {
                time_s: t,
                variable: NAMES[i],
                value: *v,
                reason: "not finite".into(),
            });
        }
        if v.abs() > bound {
            return Err(DynamicsError::Diverged {
                time_s: t,
                variable: NAMES[i],
                value: *v,
                reason: format!("beyond the bound {bound}"),
            });
        }
    }
    Ok(())
}

/// Integrates from `t0` for `steps` fixed steps of `dt`, calling `observe(step, t, y)`
/// after the initial state (step 0) and after every step. Stops with
/// [`DynamicsError::Diverged`] at the first non-finite or runaway state.
pub fn integrate<S, I, F>(
    sys: &mut S,
    integrator: &mut I,
    y: &mut StateVector,
    t0: f64,
    dt: f64,
    steps: usize,
    mut observe: F,
) -> Result<(), DynamicsError>
where
    S: OdeSystem + ?Sized,
    I: Integrator + ?Sized,
    F: FnMut(usize, f64, &StateVector),
{
    if !(dt.is_finite() && dt > 0.0) {
        return Err(DynamicsError::InvalidValue {
            key: "dt".into(),
            value: tursiops_robot::shown_number(dt),
            reason: "the time step must be finite and positive".into(),
        });
    }
    check_divergence(t0, y)?;
    observe(0, t0, y);
    for n in 1..=steps {
        let t = t0 + (n - 1) as f64 * dt;
        integrator.step(sys, t, y, dt);
        let t1 = t0 + n as f64 * dt;
        check_divergence(t1, y)?;
        observe(n, t1, y);
    }
    Ok(())
}
