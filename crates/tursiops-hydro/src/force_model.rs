use nalgebra::UnitQuaternion;
use tursiops_robot::{Kinematics, Robot, Vec3};

use crate::validity::FlowConditions;

/// A force and a torque about the centre of mass, both in the body frame (N, N m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force, N.
    pub force: Vec3,
    /// Torque about the centre of mass, N m.
    pub torque: Vec3,
}

impl Wrench {
    /// The zero wrench.
    #[inline]
    #[must_use]
    pub fn zero() -> Wrench {
        Wrench::default()
    }

    /// A force `f` acting at the point `r` (body frame): torque `r x f` (eqs. 17, 26, 29).
    #[inline]
    #[must_use]
    pub fn at_point(f: Vec3, r: Vec3) -> Wrench {
        Wrench {
            force: f,
            torque: r.cross(&f),
        }
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.force
            .iter()
            .chain(self.torque.iter())
            .all(|v| v.is_finite())
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    #[inline]
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            torque: self.torque + o.torque,
        }
    }
}

impl std::ops::AddAssign for Wrench {
    #[inline]
    fn add_assign(&mut self, o: Wrench) {
        self.force += o.force;
        self.torque += o.torque;
    }
}

/// The body's motion at one instant: velocities in the body frame, attitude body-to-world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Linear velocity of the centre of mass in the body frame, m/s.
    pub linear_velocity_m_s: Vec3,
    /// Angular velocity in the body frame, rad/s.
    pub angular_velocity_rad_s: Vec3,
    /// Attitude, rotating body-frame vectors into the world frame.
    pub attitude: UnitQuaternion<f64>,
}

impl Default for BodyState {
    fn default() -> Self {
        BodyState {
            linear_velocity_m_s: Vec3::zeros(),
            angular_velocity_rad_s: Vec3::zeros(),
            attitude: UnitQuaternion::identity(),
        }
    }
}

impl BodyState {
    /// Velocity through the (still) fluid of a point at `r` that moves at `v_rel` relative
    /// to the body: the paper's eq. 1, `V_i = V + omega x r_i + v_0^i`.
    #[inline]
    #[must_use]
    pub fn point_velocity(&self, r: &Vec3, v_rel: &Vec3) -> Vec3 {
        self.linear_velocity_m_s + self.angular_velocity_rad_s.cross(r) + v_rel
    }
}

/// A fin's motion through the fluid in its own axes, with the time derivatives the
/// unsteady theories need: the fin's velocity and acceleration relative to the body and
/// the rotating-frame terms of the body's velocity, the body's own acceleration left out
/// (it is the fin's added mass, which belongs to the mass matrix).
pub(crate) struct FinMotion {
    /// The centroid's velocity through the fluid (body axes).
    pub velocity: Vec3,
    /// The fin's total angular velocity.
    pub omega: Vec3,
    /// The nose-up axis `chord x normal`.
    pub pitch_axis: Vec3,
    /// `V . n` at the centroid and its rate along the motion.
    pub w: f64,
    pub w_dot: f64,
    /// The pitch rate `Omega . (chord x normal)` and its rate.
    pub q: f64,
    pub q_dot: f64,
    /// The rate of the roll rate `Omega . chord` (a rotation about the chord, such as an
    /// upright pectoral fin's flap).
    pub roll_dot: f64,
}

impl FinMotion {
    /// The motion of the element `k` on a body moving as `body`.
    pub(crate) fn of(body: &BodyState, k: &tursiops_robot::ElementKinematics) -> FinMotion {
        let omega_b = body.angular_velocity_rad_s;
        let r = k.position_m;
        let v = body.point_velocity(&r, &k.velocity_m_s);
        let omega = omega_b + k.angular_velocity_rad_s;
        // omega x V + omega x (omega x r) + 2 omega x r' + r'': the centroid's acceleration
        // through the fluid in body axes, without the body's own (dV/dt, domega/dt).
        let a = omega_b.cross(&body.linear_velocity_m_s)
            + omega_b.cross(&omega_b.cross(&r))
            + 2.0 * omega_b.cross(&k.velocity_m_s)
            + k.acceleration_m_s2;
        let omega_dot = omega_b.cross(&k.angular_velocity_rad_s) + k.angular_acceleration_rad_s2;
        let n = k.normal;
        let pitch_axis = k.chord.cross(&n);
        FinMotion {
            velocity: v,
            omega,
            pitch_axis,
            w: v.dot(&n),
            w_dot: a.dot(&n) + v.dot(&omega.cross(&n)),
            q: omega.dot(&pitch_axis),
            // d/dt (chord x normal) = omega x (chord x normal), orthogonal to omega; the
            // same holds for the chord.
            q_dot: omega_dot.dot(&pitch_axis),
            roll_dot: omega_dot.dot(&k.chord),
        }
    }

    /// The apparent-mass (acceleration) reaction of the flat fin `k` (its centroid, unit
    /// normal and chord) of chord `2 b` and span `span`, whose added mass for motion
    /// normal to itself is `mass` (kg), with chordwise speed `u`.
    ///
    /// Strip theory over the span: each strip's non-circulatory normal force and couple
    /// are Theodorsen's (NACA Report 496, 1935), `-m' dw/dt` at mid-chord and
    /// `-m' (u q b / 2 + b^2 dq/dt / 8)` nose up, `m'` the added mass per unit span. A
    /// rotation about the chord (rate `p`) makes `w` vary linearly along the span; summed
    /// over the span it adds the couple `-mass (span^2 / 12) dp/dt` about the chord.
    pub(crate) fn apparent_mass(
        &self,
        mass: f64,
        b: f64,
        span: f64,
        u: f64,
        k: &tursiops_robot::ElementKinematics,
    ) -> Wrench {
        let mut w = Wrench::at_point(k.normal * (-mass * self.w_dot), k.position_m);
        w.torque += self.pitch_axis * (-mass * (0.5 * u * self.q * b + b * b * self.q_dot / 8.0))
            + k.chord * (-mass * span * span * self.roll_dot / 12.0);
        w
    }
}

/// Everything a force model may look at.
#[derive(Clone, Copy, Debug)]
pub struct ForceInput<'a> {
    /// The robot description (areas, chords, fluid).
    pub robot: &'a Robot,
    /// Body-frame kinematics of every fin and the head.
    pub kinematics: &'a Kinematics,
    /// The body's motion.
    pub body: &'a BodyState,
    /// Simulation time, s.
    pub time_s: f64,
}

impl<'a> ForceInput<'a> {
    /// The input of a force model: `robot`, its `kinematics` at this instant, the `body`'s
    /// motion, at time `time_s`.
    #[must_use]
    pub fn new(
        robot: &'a Robot,
        kinematics: &'a Kinematics,
        body: &'a BodyState,
        time_s: f64,
    ) -> ForceInput<'a> {
        ForceInput {
            robot,
            kinematics,
            body,
            time_s,
        }
    }
}

/// A hydrodynamic theory: the body-frame wrench about the centre of mass.
///
/// Implementations must be pure functions of the input, allocation-free in
/// [`wrench`](ForceModel::wrench), and finite for every finite input.
///
/// ```
/// use tursiops_hydro::{ForceInput, ForceModel, Wrench};
/// use tursiops_robot::Vec3;
///
/// /// Linear yaw damping `M_z = -c r`, N m s.
/// struct YawDamper(f64);
///
/// impl ForceModel for YawDamper {
///     fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
///         let r = input.body.angular_velocity_rad_s.z;
///         Wrench { force: Vec3::zeros(), torque: Vec3::new(0.0, 0.0, -self.0 * r) }
///     }
///     fn name(&self) -> &str {
///         "yaw-damper"
///     }
/// }
/// let model: Box<dyn ForceModel> = Box::new(YawDamper(0.5));
/// assert_eq!(model.name(), "yaw-damper");
/// ```
pub trait ForceModel: Send + Sync {
    /// The total wrench.
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench;

    /// Calls `sink` once per named component (caudal lift, body drag, ...); the components
    /// add up to [`wrench`](ForceModel::wrench). The default reports one component, the
    /// total, under the model's name.
    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        sink(self.name(), self.wrench(input));
    }

    /// A short name for tables and breakdowns.
    fn name(&self) -> &str;

    /// Whether the model reads the elements' accelerations
    /// ([`ElementKinematics::acceleration_m_s2`](tursiops_robot::ElementKinematics) and
    /// `angular_acceleration_rad_s2`). A simulation computes them only for a model that
    /// says so (they are zero otherwise); the default is no.
    fn uses_accelerations(&self) -> bool {
        false
    }

    /// Calls `note` once for every assumption of this theory that `flow` breaks on
    /// `robot` (slenderness, aspect ratio, reduced frequency, incidence), each line naming
    /// the number that fails and its limit. The default reports none.
    fn validity(&self, robot: &Robot, flow: &FlowConditions, note: &mut dyn FnMut(String)) {
        let _ = (robot, flow, note);
    }
}

impl<T: ForceModel + ?Sized> ForceModel for Box<T> {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        (**self).wrench(input)
    }
    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        (**self).for_each_component(input, sink);
    }
    fn name(&self) -> &str {
        (**self).name()
    }
    fn validity(&self, robot: &Robot, flow: &FlowConditions, note: &mut dyn FnMut(String)) {
        (**self).validity(robot, flow, note);
    }
    fn uses_accelerations(&self) -> bool {
        (**self).uses_accelerations()
    }
}

impl<T: ForceModel + ?Sized> ForceModel for &T {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        (**self).wrench(input)
    }
    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        (**self).for_each_component(input, sink);
    }
    fn name(&self) -> &str {
        (**self).name()
    }
    fn validity(&self, robot: &Robot, flow: &FlowConditions, note: &mut dyn FnMut(String)) {
        (**self).validity(robot, flow, note);
    }
    fn uses_accelerations(&self) -> bool {
        (**self).uses_accelerations()
    }
}

/// The model with no forces at all (a coasting Kirchhoff body): `--model none`.
impl ForceModel for () {
    fn wrench(&self, _: &ForceInput<'_>) -> Wrench {
        Wrench::zero()
    }
    fn for_each_component(&self, _: &ForceInput<'_>, _: &mut dyn FnMut(&str, Wrench)) {}
    fn name(&self) -> &str {
        "none"
    }
}

/// One summand of a [`Composite`]: the built-in components by value, so that the sum
/// dispatches on a tag and inlines them (the step loop's force evaluation), anything
/// else behind the trait object.
pub enum Part {
    /// The paper's quasi-steady model.
    QuasiSteady(crate::quasi_steady::PreparedQuasiSteady),
    /// Taylor's resistive theory.
    Resistive(crate::Resistive),
    /// Weight and buoyancy.
    Hydrostatics(crate::Hydrostatics),
    /// The hull's manoeuvring forces.
    Hull(crate::HullForces),
    /// Any other model.
    Other(Box<dyn ForceModel>),
}

impl Part {
    /// The model behind the tag.
    #[must_use]
    pub fn model(&self) -> &dyn ForceModel {
        match self {
            Part::QuasiSteady(m) => m,
            Part::Resistive(m) => m,
            Part::Hydrostatics(m) => m,
            Part::Hull(m) => m,
            Part::Other(m) => m.as_ref(),
        }
    }

    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        match self {
            Part::QuasiSteady(m) => m.wrench(input),
            Part::Resistive(m) => m.wrench(input),
            Part::Hydrostatics(m) => m.wrench(input),
            Part::Hull(m) => m.wrench(input),
            Part::Other(m) => m.wrench(input),
        }
    }
}

impl From<Box<dyn ForceModel>> for Part {
    fn from(m: Box<dyn ForceModel>) -> Part {
        Part::Other(m)
    }
}

/// The sum of several models: how theories and extra terms compose. Its breakdown
/// reports every part's components.
///
/// ```
/// use tursiops_hydro::{Composite, ForceModel, ModelSpec};
/// use tursiops_robot::Robot;
/// let robot = Robot::dolphin()?;
/// let paper = ModelSpec::paper()?.build(&robot)?;
/// let hull = ModelSpec::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hull.toml"))?
///     .build(&robot)?;
/// let both = Composite::new("paper + hull", vec![Box::new(paper), Box::new(hull)]);
/// assert_eq!(both.name(), "paper + hull");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Composite {
    name: String,
    parts: Vec<Part>,
}

impl Composite {
    /// A sum of `parts`, named `name`.
    #[must_use]
    pub fn new(name: impl Into<String>, parts: Vec<Box<dyn ForceModel>>) -> Composite {
        Composite::from_parts(name, parts.into_iter().map(Part::from).collect())
    }

    /// A sum of tagged parts (the built-in components by value), named `name`.
    #[must_use]
    pub fn from_parts(name: impl Into<String>, parts: Vec<Part>) -> Composite {
        Composite {
            name: name.into(),
            parts,
        }
    }

    /// The summed models.
    pub fn parts(&self) -> impl Iterator<Item = &dyn ForceModel> {
        self.parts.iter().map(Part::model)
    }
}

impl ForceModel for Composite {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let mut w = Wrench::zero();
        for p in &self.parts {
            w += p.wrench(input);
        }
        w
    }
    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        for p in &self.parts {
            p.model().for_each_component(input, sink);
        }
    }
    fn name(&self) -> &str {
        &self.name
    }
    fn validity(&self, robot: &Robot, flow: &FlowConditions, note: &mut dyn FnMut(String)) {
        for p in &self.parts {
            p.model().validity(robot, flow, note);
        }
    }
    fn uses_accelerations(&self) -> bool {
        self.parts.iter().any(|p| p.model().uses_accelerations())
    }
}
