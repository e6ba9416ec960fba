use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix6, Rotation3, Unit, UnitQuaternion, Vector3};

use crate::error::RobotError;
use crate::{Mat3, Vec3};

mod load;
pub use load::MAX_URDF_DEPTH;
mod urdf_fast;

/// Handle of a link: an index into [`Robot::links`], resolved once at load time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LinkId(pub usize);

/// Handle of a joint: an index into [`Robot::joints`] and into every joint-motion slice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JointId(pub usize);

/// The kinds of joint tursiops drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// A hinge with position limits in rad.
    Revolute {
        /// Lower limit, rad.
        lower_rad: f64,
        /// Upper limit, rad.
        upper_rad: f64,
    },
    /// A hinge without limits.
    Continuous,
    /// A rigid connection.
    Fixed,
}

/// A joint of the kinematic tree.
#[derive(Clone, Debug)]
pub struct Joint {
    /// URDF name.
    pub name: String,
    /// Kind and limits.
    pub kind: JointKind,
    /// Parent link.
    pub parent: LinkId,
    /// Child link.
    pub child: LinkId,
    /// Pose of the joint frame in the parent link frame (URDF `origin`).
    pub origin: Isometry3<f64>,
    /// Rotation axis in the joint frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// The URDF `<limit velocity>`, rad/s: the fastest the joint's actuator turns.
    /// `None` for a fixed joint and for a velocity of 0 (no limit given).
    pub velocity_limit_rad_s: Option<f64>,
}

impl Joint {
    /// Position limits in rad, `None` for continuous and fixed joints.
    #[must_use]
    pub fn limits_rad(&self) -> Option<(f64, f64)> {
        match self.kind {
            JointKind::Revolute {
                lower_rad,
                upper_rad,
            } => Some((lower_rad, upper_rad)),
            _ => None,
        }
    }

    /// Whether `angle_rad` lies within the joint's limits (to 1e-12 rad); always true for
    /// continuous and fixed joints. The one limit check of the workspace.
    #[must_use]
    pub fn within_limits(&self, angle_rad: f64) -> bool {
        self.limits_rad()
            .is_none_or(|(lo, hi)| angle_rad >= lo - 1e-12 && angle_rad <= hi + 1e-12)
    }

    /// Whether the joint moves at all.
    #[must_use]
    pub fn is_movable(&self) -> bool {
        !matches!(self.kind, JointKind::Fixed)
    }
}

/// A rigid link.
#[derive(Clone, Debug)]
pub struct Link {
    /// URDF name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the link frame, m.
    pub com_m: Vec3,
    /// Inertia about the centre of mass in link axes, kg m^2.
    pub inertia_kg_m2: Mat3,
    /// The joint that connects this link to its parent (`None` for the root).
    pub parent_joint: Option<JointId>,
    /// Collision shapes: (pose in link frame, geometry).
    pub(crate) collision: Vec<(Isometry3<f64>, urdf_rs::Geometry)>,
}

/// Fluid properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid {
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// Kinematic viscosity, m^2/s.
    pub kinematic_viscosity_m2_s: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity_m_s2: f64,
}

/// Added mass in the body frame: diagonal about a point (paper eq. 45, mapped to REP-103
/// axes; for a body of revolution, diagonal about its centre of volume).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AddedMass {
    /// Diagonal `[surge, sway, heave]` in kg and `[roll, pitch, yaw]` in kg m^2.
    pub diagonal: [f64; 6],
    /// The point the diagonal is about, body frame, m (the origin for the dolphin; the
    /// hull's centre for the REMUS 100, whose centre of mass sits below it).
    pub centre_m: Vec3,
    /// Whether the Coriolis and centripetal terms of the added mass drop their Munk terms
    /// in pitch and yaw, as Fossen's REMUS 100 model does (see docs/MODEL.md, "Added-mass
    /// Coriolis terms"); `false` keeps the full Kirchhoff equations.
    pub zero_munk_terms: bool,
}

impl AddedMass {
    /// A diagonal about the body origin with every Kirchhoff term kept.
    #[must_use]
    pub fn diagonal(diagonal: [f64; 6]) -> AddedMass {
        AddedMass {
            diagonal,
            centre_m: Vec3::zeros(),
            zero_munk_terms: false,
        }
    }

    /// The 6x6 added-mass matrix about its centre ([`centre_m`](AddedMass::centre_m)):
    /// the diagonal.
    #[must_use]
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        for (i, v) in self.diagonal.iter().enumerate() {
            m[(i, i)] = *v;
        }
        m
    }

    /// The 6x6 added-mass matrix about the body origin, `H(c)^T M_c H(c)` (Fossen 2021,
    /// eq. 3.34; [`twist_transfer`]); the diagonal itself for a centre at the origin.
    #[must_use]
    pub fn matrix_about_origin(&self) -> Matrix6<f64> {
        let at_centre = self.matrix();
        if self.centre_m == Vec3::zeros() {
            return at_centre;
        }
        let h = twist_transfer(&self.centre_m);
        h.transpose() * at_centre * h
    }
}

/// Fossen's `H(r)` (2021, eq. 3.29), `[[I, S(r)^T], [0, I]]`: it takes a body's twist at
/// the origin to its twist at the body point `r`, and moves a mass matrix from `r` to the
/// origin as `M_O = H(r)^T M_r H(r)`.
#[must_use]
pub fn twist_transfer(r: &Vec3) -> Matrix6<f64> {
    let mut h = Matrix6::identity();
    // S(r)^T = -S(r).
    let s_t = Mat3::new(0.0, r.z, -r.y, -r.z, 0.0, r.x, r.y, -r.x, 0.0);
    h.fixed_view_mut::<3, 3>(0, 3).copy_from(&s_t);
    h
}

/// A control surface (a rudder or a stern plane): an all-moving fin on a revolute joint
/// whose angle is its deflection. Its lift is linear in the deflection and its drag in
/// the deflection's square (see docs/MODEL.md, "Control surfaces").
#[derive(Clone, Debug, PartialEq)]
pub struct ControlSurface {
    /// The joint whose angle is the deflection.
    pub joint: JointId,
    /// The hinge axis in the body frame in the rest pose (the joint's axis), unit.
    pub hinge_axis: Vec3,
    /// The centre of pressure in the body frame in the rest pose, m.
    pub centre_m: Vec3,
    /// Planform area, m^2 (both halves of a pair sharing one joint).
    pub area_m2: f64,
    /// Lift slope per radian of deflection, `C_L_delta`.
    pub lift_slope_per_rad: f64,
}

/// A propeller spun by a continuous joint, with a thrust and torque coefficient linear in
/// the advance ratio (see docs/MODEL.md, "Propeller").
#[derive(Clone, Debug, PartialEq)]
pub struct Propeller {
    /// The continuous joint whose rate is the shaft's.
    pub joint: JointId,
    /// The shaft axis in the body frame (the joint's axis, pointing where it thrusts), unit.
    pub axis: Vec3,
    /// Where the thrust acts, body frame, m (the joint's origin in the rest pose).
    pub position_m: Vec3,
    /// Diameter, m.
    pub diameter_m: f64,
    /// `K_T` and `K_Q` at an advance ratio of zero (bollard pull).
    pub thrust_coefficient_at_rest: f64,
    /// See `thrust_coefficient_at_rest`.
    pub torque_coefficient_at_rest: f64,
    /// The advance ratio `J` of the second point of the linear fit.
    pub advance_ratio_fit: f64,
    /// `K_T` at `advance_ratio_fit`.
    pub thrust_coefficient_at_fit: f64,
    /// `K_Q` at `advance_ratio_fit`.
    pub torque_coefficient_at_fit: f64,
    /// Wake fraction `w`: the advance speed is `(1 - w) U`.
    pub wake_fraction: f64,
    /// Thrust deduction `t`: the hull feels `(1 - t) T`.
    pub thrust_deduction: f64,
    /// The fraction of the shaft torque that rolls the vehicle (Fossen's REMUS model
    /// keeps a tenth, "to match experimental results").
    pub torque_factor: f64,
    /// The shaft rate the propeller turns at unless held otherwise, rad/s.
    pub rate_rad_s: f64,
    /// The fastest the shaft turns, rad/s.
    pub max_rate_rad_s: f64,
}

/// What a lifting surface is for; force models may treat roles differently.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceRole {
    /// The caudal fin (fluke), the main propulsor.
    Caudal,
    /// A pectoral fin.
    Pectoral,
    /// A dorsal or other median fin.
    Dorsal,
}

/// Side of a paired fin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// +y.
    Left,
    /// -y.
    Right,
}

/// A fin modelled as a flat lifting surface.
#[derive(Clone, Debug)]
pub struct Surface {
    /// The link the surface is fixed to.
    pub link: LinkId,
    /// Role.
    pub role: SurfaceRole,
    /// Side for paired fins.
    pub side: Option<Side>,
    /// Planform area, m^2.
    pub area_m2: f64,
    /// Centroid in the link frame, m.
    pub centroid_m: Vec3,
    /// Unit normal in the link frame.
    pub normal: Vec3,
    /// Unit spanwise axis in the link frame (perpendicular to the normal).
    pub span_axis: Vec3,
    /// Unit chordwise axis in the link frame, pointing from the trailing edge to the
    /// leading edge: `span_axis x normal`, or its opposite, whichever points forward
    /// (`x >= 0`) in the link frame. Derived at load, not read from the file.
    pub leading_edge_axis: Vec3,
    /// Mean chord, m.
    pub chord_m: f64,
    /// Aspect ratio span^2 / area.
    pub aspect_ratio: f64,
    /// Length in the Reynolds number of the drag law, m.
    pub reynolds_length_m: f64,
}

/// The head, a bluff body that only feels drag (paper Section III.B.3).
#[derive(Clone, Debug)]
pub struct Head {
    /// The link of the head.
    pub link: LinkId,
    /// Reference area S_h, m^2.
    pub area_m2: f64,
    /// Length in the Reynolds number, m (L0 + L1).
    pub reynolds_length_m: f64,
    /// Centroid in the head link frame, m.
    pub centroid_m: Vec3,
}

/// The hull's planform, for strip forces along the body: stations along the body link's
/// x axis from the tail stock's end to the head joint (or the nose, for a robot without a
/// head), each with its width and height, and the tail stock ahead of the fluke.
#[derive(Clone, Debug, PartialEq)]
pub struct Hull {
    /// Stations `(x, width, height)`, m, in increasing x (tail first).
    pub stations: Vec<[f64; 3]>,
    /// The nose's x in the body frame, m (the head's tip, or the foremost station).
    pub nose_x_m: f64,
    /// The tail stock, if the robot has one.
    pub tail_stock: Option<TailStock>,
}

impl Hull {
    /// The width and height at `x` by linear interpolation between the stations (zero
    /// outside them).
    #[must_use]
    pub fn section(&self, x: f64) -> (f64, f64) {
        let s = &self.stations;
        let (first, last) = match (s.first(), s.last()) {
            (Some(f), Some(l)) => (f, l),
            _ => return (0.0, 0.0),
        };
        if !(x >= first[0] && x <= last[0]) {
            return (0.0, 0.0);
        }
        let k = s.partition_point(|p| p[0] <= x).clamp(1, s.len() - 1);
        let (a, b) = (s[k - 1], s[k]);
        let t = if b[0] > a[0] {
            (x - a[0]) / (b[0] - a[0])
        } else {
            0.0
        };
        (a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]))
    }

    /// The aftmost and foremost stations' x, m.
    #[must_use]
    pub fn extent_m(&self) -> (f64, f64) {
        match (self.stations.first(), self.stations.last()) {
            (Some(f), Some(l)) => (f[0], l[0]),
            _ => (0.0, 0.0),
        }
    }
}

/// The tail stock (caudal peduncle): a laterally flattened, sharp-edged part of the hull
/// ahead of the fluke, a low-aspect-ratio lifting surface standing vertically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TailStock {
    /// Its trailing edge's x in the body frame (the fluke's root), m.
    pub trailing_edge_x_m: f64,
    /// Its length along x, m.
    pub length_m: f64,
    /// Its height (the lifting surface's span) at the trailing edge, m.
    pub height_m: f64,
}

/// Body data that URDF cannot hold.
#[derive(Clone, Debug)]
pub struct BodyData {
    /// Overall length, m (the body length of "BL").
    pub length_m: f64,
    /// Overall width, m.
    pub width_m: f64,
    /// Overall height, m.
    pub height_m: f64,
    /// Wetted area S, m^2.
    pub wetted_area_m2: f64,
    /// Displaced volume, m^3.
    pub buoyancy_volume_m3: f64,
    /// Centre of buoyancy in the body frame, m.
    pub centre_of_buoyancy_m: Vec3,
}

/// Composite rigid-body properties of the whole robot in its rest pose, about the body
/// frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Composite centre of mass in the body frame, m (zero for a well-posed description).
    pub com_m: Vec3,
    /// Composite inertia about the body-frame origin, body axes, kg m^2.
    pub inertia_kg_m2: Mat3,
}

impl RigidBody {
    /// The 6x6 rigid-body mass matrix about the body origin: the mass on the first three
    /// diagonal entries, the inertia about the origin below them (the centre of mass is
    /// the origin, so there is no coupling block).
    #[must_use]
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        for i in 0..3 {
            m[(i, i)] = self.mass_kg;
        }
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.inertia_kg_m2);
        m
    }

    /// The inertia about the centre of mass instead of the origin (body axes, kg m^2):
    /// the parallel-axis theorem of [`Robot::composite_of`] undone.
    #[must_use]
    pub fn inertia_about_com(&self) -> Mat3 {
        let c = self.com_m;
        self.inertia_kg_m2 - self.mass_kg * (Mat3::identity() * c.dot(&c) - c * c.transpose())
    }
}

/// A validated robot description: links, joints and limits from a URDF, fins, head, added
/// mass and fluid from its hydro annotations, resolved to typed handles once. Nothing of
/// it changes after loading.
///
/// ```
/// use tursiops_robot::{Robot, SurfaceRole};
/// let robot = Robot::dolphin()?; // or Robot::load("robots/fish.hydro.toml")
/// let caudal = robot.joint_id("caudal")?;
/// assert!(robot.joints()[caudal.0].limits_rad().is_some());
/// let pectorals = robot.surfaces().iter().filter(|s| s.role == SurfaceRole::Pectoral).count();
/// assert_eq!(pectorals, 2);
/// assert!((robot.fluid().density_kg_m3 - 1000.0).abs() < 1e-12);
/// # Ok::<(), tursiops_robot::RobotError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) source: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    fluid: Fluid,
    body: BodyData,
    added_mass: AddedMass,
    head: Option<Head>,
    hull: Option<Hull>,
    surfaces: Vec<Surface>,
    control_surfaces: Vec<ControlSurface>,
    propeller: Option<Propeller>,
    /// The model file named by the hydro file, resolved against its folder.
    model_path: Option<PathBuf>,
    /// The first-order lag of each joint's servo, s (indexed by `JointId`; 0 for none).
    servo_lag_s: Vec<f64>,
    /// The files read: the hydro file and its URDF (none for texts given directly).
    files: Vec<PathBuf>,
    /// Identity of this description: unique per load, shared by clones (which cannot
    /// differ, as nothing of a robot changes after loading).
    id: u64,
}

/// The next [`Robot::id`].
static NEXT_ROBOT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

impl Robot {
    /// The time constant of `joint`'s servo, s: a commanded joint follows its target as a
    /// first-order lag with it (the hydro file's `[[servo]]` tables; 0, the default, is
    /// an ideal servo, limited only by the URDF velocity).
    #[must_use]
    pub fn servo_lag_s(&self, joint: JointId) -> f64 {
        self.servo_lag_s.get(joint.0).copied().unwrap_or(0.0)
    }

    /// The control surfaces (rudders, stern planes), in the hydro file's order.
    #[must_use]
    pub fn control_surfaces(&self) -> &[ControlSurface] {
        &self.control_surfaces
    }

    /// The propeller, if the robot has one.
    #[must_use]
    pub fn propeller(&self) -> Option<&Propeller> {
        self.propeller.as_ref()
    }

    /// The model file the hydro file names (key `model`) as this robot's own, resolved
    /// against the hydro file's folder; `None` when it names none (the dolphin's and the
    /// fish's fins take the default model).
    #[must_use]
    pub fn model_path(&self) -> Option<&Path> {
        self.model_path.as_deref()
    }

    /// The fluid the robot swims in.
    #[must_use]
    pub fn fluid(&self) -> &Fluid {
        &self.fluid
    }

    /// The body's dimensions, wetted area and centre of buoyancy.
    #[must_use]
    pub fn body(&self) -> &BodyData {
        &self.body
    }

    /// The added mass of the body, body axes at the origin.
    #[must_use]
    pub fn added_mass(&self) -> &AddedMass {
        &self.added_mass
    }

    /// The head, if the robot has one.
    #[must_use]
    pub fn head(&self) -> Option<&Head> {
        self.head.as_ref()
    }

    /// The hull's planform and tail stock (the hydro file's `[hull]`), if given.
    #[must_use]
    pub fn hull(&self) -> Option<&Hull> {
        self.hull.as_ref()
    }

    /// The lifting surfaces (fins), in the hydro file's order.
    #[must_use]
    pub fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }

    /// This description's identity: unique per load, the same for clones. A force model
    /// that folds a robot's constants once (`QuasiSteady::prepared_for`) recognises the robot
    /// by it, so that nothing prepared is used for another robot.
    #[must_use]
    pub fn id(&self) -> u64 {
        self.id
    }

    /// The same robot with another added mass (a new identity: a model prepared for the
    /// original is not used for it).
    #[must_use]
    pub fn with_added_mass(mut self, added_mass: AddedMass) -> Robot {
        self.added_mass = added_mass;
        self.id = NEXT_ROBOT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self
    }

    /// The URDF robot name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the description came from (a path, or "embedded dolphin").
    #[must_use]
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The files this description was read from by [`Robot::load`]: the hydro file and
    /// the URDF it names. Empty for [`Robot::dolphin`] and [`Robot::from_strs`]. A tool
    /// that writes files can refuse to write over them.
    #[must_use]
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// Links in topological order: the root (the body) first, every parent before its
    /// children.
    #[must_use]
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Joints; `JointId(i)` indexes this slice and every joint-motion slice.
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The joint with this URDF name.
    pub fn joint_id(&self, name: &str) -> Result<JointId, RobotError> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .map(JointId)
            .ok_or_else(|| RobotError::MissingJoint {
                path: PathBuf::from(&self.source),
                joint: name.to_string(),
            })
    }

    /// The link with this URDF name.
    #[must_use]
    pub fn link_id(&self, name: &str) -> Option<LinkId> {
        self.links.iter().position(|l| l.name == name).map(LinkId)
    }

    /// Pose of every link frame in the body frame for the given joint angles (rad,
    /// indexed by `JointId`; missing entries count as zero).
    #[must_use]
    pub fn link_poses(&self, angles_rad: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        for (i, link) in self.links.iter().enumerate().skip(1) {
            if let Some(j) = link.parent_joint {
                let joint = &self.joints[j.0];
                let q = angles_rad.get(j.0).copied().unwrap_or(0.0);
                let rot = UnitQuaternion::from_axis_angle(&joint.axis, q);
                poses[i] = poses[joint.parent.0] * joint.origin * rot;
            }
        }
        poses
    }

    /// Composite mass, centre of mass and inertia (about the body origin) in the rest pose,
    /// by the parallel-axis theorem over every link.
    #[must_use]
    pub fn rigid_body(&self) -> RigidBody {
        self.composite(self.link_poses(&[]))
    }

    /// Composite mass, centre of mass and inertia about the origin of the frame in which
    /// `poses` (one per link, indexed by `LinkId`) place the link frames, by the
    /// parallel-axis theorem. Allocation-free.
    #[must_use]
    pub fn composite(&self, poses: impl IntoIterator<Item = Isometry3<f64>>) -> RigidBody {
        self.composite_of((0..self.links.len()).map(LinkId).zip(poses))
    }

    /// [`composite`](Robot::composite) over some links only: each `(link, pose)` places
    /// one link frame; the inertia is about the frame's origin. Allocation-free.
    #[must_use]
    pub fn composite_of(
        &self,
        parts: impl IntoIterator<Item = (LinkId, Isometry3<f64>)>,
    ) -> RigidBody {
        let mut mass = 0.0;
        let mut first = Vec3::zeros();
        let mut inertia = Mat3::zeros();
        for (id, pose) in parts {
            let link = &self.links[id.0];
            let r: Rotation3<f64> = pose.rotation.to_rotation_matrix();
            let c = pose * nalgebra::Point3::from(link.com_m);
            let c = c.coords;
            mass += link.mass_kg;
            first += link.mass_kg * c;
            let rot = r.matrix();
            inertia += rot * link.inertia_kg_m2 * rot.transpose()
                + link.mass_kg * (Mat3::identity() * c.dot(&c) - c * c.transpose());
        }
        RigidBody {
            mass_kg: mass,
            com_m: if mass > 0.0 { first / mass } else { first },
            inertia_kg_m2: inertia,
        }
    }

    /// The generalised mass matrix, rigid body and added mass, about the body point `p`:
    /// `H(-p)^T M_O H(-p)` (see [`twist_transfer`]).
    #[must_use]
    pub fn mass_matrix_about(&self, p: &Vec3) -> Matrix6<f64> {
        let about_origin = self.rigid_body().mass_matrix() + self.added_mass.matrix_about_origin();
        // The twist at p from the twist at the origin is H(p); the origin's from p's, H(-p).
        let h = twist_transfer(&(-p));
        h.transpose() * about_origin * h
    }

    /// The body length used for "BL", m.
    #[must_use]
    pub fn body_length_m(&self) -> f64 {
        self.body.length_m
    }
}
