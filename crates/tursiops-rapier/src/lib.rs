//! The rapier3d-backed multibody integrator of tursiops (adapter crate, behind the
//! facade's `rapier` feature, `--integrator rapier` in the CLI).
//!
//! Every link of the robot is a rapier rigid body with the URDF's mass and inertia; the
//! links hang from the body link on rapier *multibody* joints (reduced coordinates), one
//! per URDF joint, each a kinematic degree of freedom whose velocity is set every step so
//! that it lands on the gait's angle. The fins' and the head's inertia therefore react on
//! the body, which the native integrators (one rigid body with the rest-pose composite
//! inertia, as in the paper) leave out. Links on fixed joints, or on joints the gait
//! holds still ([`JointTrajectory::constant_angle`], or from a later time on,
//! [`JointTrajectory::held_from`]), are merged into their parent's rigid body (from that
//! time on): a smaller multibody, the same motion.
//!
//! Rapier knows nothing of the fluid. This adapter adds it in two parts (details and the
//! derivation in `docs/MODEL.md`, "The rapier backend"):
//!
//! 1. The force model's wrench (about the body origin, body frame) is applied to the
//!    body link every step. The joints are rigid, so a force on a fin and the same force
//!    on the body at the same point move the multibody alike.
//! 2. The added mass enters through the conservation of the total (body + fluid)
//!    impulse, which is what the Kirchhoff equations say: after rapier's step has moved
//!    the rigid multibody, the body's twist is replaced by the one that carries the
//!    rigid momentum rapier produced plus the fluid impulse `M_A nu` of the step before,
//!    `(H + M_A) nu_new = H nu_rapier + M_A nu_old` (6x6, body axes). Being a solve with
//!    the full mass matrix, this is stable however large the added mass is compared to
//!    the body's (sway: 20.7 kg of fluid on a 15.0 kg dolphin), and the Coriolis and Munk
//!    terms of the added mass come out of it without being written down.
//!
//! Optional tank walls (the paper's 6.0 x 4.0 x 1.5 m tank) are fixed colliders; the
//! robot's URDF collision primitives collide with them.
//!
//! ```
//! use tursiops_dynamics::{BodyDynamics, DynamicsOptions, State};
//! use tursiops_rapier::{RapierOptions, RapierSimulator};
//! use tursiops_robot::{JointMotion, JointTrajectory, Robot, Vec3};
//!
//! /// Every joint held at zero.
//! struct Still;
//! impl JointTrajectory for Still {
//!     fn sample(&self, _t: f64, out: &mut [JointMotion]) {
//!         out.fill(JointMotion::default());
//!     }
//!     fn period_s(&self) -> f64 {
//!         1.0
//!     }
//! }
//!
//! let robot = Robot::dolphin()?;
//! let start = State::new(Vec3::zeros(), Default::default(), Vec3::new(0.3, 0.0, 0.0), Vec3::zeros());
//! let mut sim = RapierSimulator::new(&robot, &(), &Still, RapierOptions::default(), &start)?;
//! let e0 = sim.kinetic_energy_j();
//! for _ in 0..1000 {
//!     sim.step()?;
//! }
//! // Coasting straight ahead: nothing changes.
//! assert!((sim.kinetic_energy_j() - e0).abs() < 1e-9 * e0);
//! assert!((sim.state().position().x - 0.3).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use nalgebra::{Matrix3, Matrix6, Quaternion, UnitQuaternion, Vector6};
use rapier3d_f64::math::{Rotation, Vector};
use rapier3d_f64::prelude::{
    ColliderBuilder, GenericJointBuilder, JointAxesMask, MassProperties, MultibodyIndex,
    PhysicsWorld, Pose, RigidBodyBuilder, RigidBodyHandle,
};
use tursiops_dynamics::{DynamicsError, State, StateVector, check_divergence};
use tursiops_hydro::{BodyState, ForceInput, ForceModel, Wrench};
use tursiops_robot::{
    CollisionShape, JointKind, JointMotion, JointTrajectory, Kinematics, Robot, Vec3,
};

/// The version of rapier3d this adapter is built against.
pub const RAPIER_VERSION: &str = "0.36";

#[doc(hidden)]
pub use rapier3d_f64 as rapier;

/// Whether the rapier backend can run simulations in this build (always, since 0.1).
#[must_use]
pub fn available() -> bool {
    true
}

/// A rectangular tank with walls, floor and lid, centred at `centre_m` (world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tank {
    /// Inner length, width and depth along world x, y, z, m.
    pub size_m: [f64; 3],
    /// Centre of the water volume, m.
    pub centre_m: [f64; 3],
}

impl Tank {
    /// The paper's test tank, 6.0 x 4.0 x 1.5 m, centred on the start point.
    #[must_use]
    pub fn paper() -> Tank {
        Tank {
            size_m: [6.0, 4.0, 1.5],
            centre_m: [0.0, 0.0, 0.0],
        }
    }

    /// Whether a world point lies inside the water volume.
    #[must_use]
    pub fn contains(&self, p: &Vec3) -> bool {
        (0..3).all(|i| (p[i] - self.centre_m[i]).abs() <= 0.5 * self.size_m[i])
    }

    fn validate(&self) -> Result<(), DynamicsError> {
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let s = self.size_m[i];
            if !(s.is_finite() && s > 0.0) {
                return Err(DynamicsError::InvalidValue {
                    key: format!("tank size {axis}"),
                    value: format!("{s}"),
                    reason: "must be finite and positive".into(),
                });
            }
            if !self.centre_m[i].is_finite() {
                return Err(DynamicsError::InvalidValue {
                    key: format!("tank centre {axis}"),
                    value: format!("{}", self.centre_m[i]),
                    reason: "must be finite".into(),
                });
            }
        }
        Ok(())
    }
}

/// Options of the rapier backend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RapierOptions {
    /// Time step, s (default 0.001).
    pub dt_s: f64,
    /// Restrict the body to surge, sway and yaw (the paper's eq. 50), as the native
    /// integrators' planar mode does (default `false`).
    pub planar: bool,
    /// Keep the Munk moment (default `true`); `false` cancels it, as the paper's eq. 48.
    pub munk_moment: bool,
    /// Tank walls as colliders (default none: open water).
    pub tank: Option<Tank>,
}

impl Default for RapierOptions {
    fn default() -> Self {
        RapierOptions {
            dt_s: 1e-3,
            planar: false,
            munk_moment: true,
            tank: None,
        }
    }
}

/// Wall thickness of the tank colliders, m.
const WALL_M: f64 = 0.5;
const PASSES: usize = 3;

fn v3(v: &Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn na(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

fn rot(q: &UnitQuaternion<f64>) -> Rotation {
    let c = q.quaternion();
    Rotation::from_xyzw(c.i, c.j, c.k, c.w)
}

fn unrot(r: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z))
}

fn pose(iso: &nalgebra::Isometry3<f64>) -> Pose {
    Pose::from_parts(v3(&iso.translation.vector), rot(&iso.rotation))
}

/// The rotation that takes the x axis to `axis` (rapier measures a revolute joint's angle
/// about the x axis of its frames).
fn x_to(axis: &Vec3) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vec3::x(), axis).unwrap_or_else(|| {
        // axis = -x: half a turn about z.
        UnitQuaternion::from_axis_angle(&Vec3::z_axis(), std::f64::consts::PI)
    })
}

fn skew(r: &Vec3) -> Matrix3<f64> {
    r.cross_matrix()
}

/// A joint as rapier holds it.
#[derive(Clone, Copy, Debug)]
struct Driven {
    /// Multibody link index.
    link: usize,
    /// Index of its degree of freedom in the generalized velocity.
    dof: usize,
}

/// A robot swimming under a force model while its joints follow a gait, simulated by
/// rapier as a multibody (see the crate documentation for the method).
pub struct RapierSimulator<'a, M: ForceModel + ?Sized, G: JointTrajectory + ?Sized> {
    robot: &'a Robot,
    model: &'a M,
    gait: &'a G,
    options: RapierOptions,
    world: PhysicsWorld,
    multibody: MultibodyIndex,
    /// Rigid body of every link (indexed by `LinkId`): its own, or its host's when it is
    /// merged into its parent.
    bodies: Vec<RigidBodyHandle>,
    /// The link whose rigid body carries each link (itself unless merged).
    host: Vec<usize>,
    /// Each link's frame in its host's frame (identity unless merged).
    rel: Vec<nalgebra::Isometry3<f64>>,
    /// For every joint that moves: its multibody link and degree of freedom.
    driven: Vec<Option<Driven>>,
    /// For every joint: the links it carries (its subtree), indexed by `LinkId`.
    subtrees: Vec<Vec<usize>>,
    /// The body link's centre of mass in the body frame (the root rigid body's frame sits
    /// there, so that rapier's root velocity is unambiguous).
    root_com: Vec3,
    added: Matrix6<f64>,
    motions: Vec<JointMotion>,
    kinematics: Kinematics,
    time_s: f64,
    steps: usize,
    /// When a joint the gait ramps to a held angle comes to rest: the world is rebuilt
    /// then with that joint's links merged.
    rebuild_at: Option<f64>,
    /// Body-frame twist at the body origin.
    lin: Vec3,
    ang: Vec3,
}

impl<'a, M: ForceModel + ?Sized, G: JointTrajectory + ?Sized> RapierSimulator<'a, M, G> {
    /// Builds the rapier world: one rigid body per link, multibody joints, the tank.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidValue`] for a bad time step or tank, a joint kind rapier
    /// cannot drive (prismatic, floating), or a state that is not finite.
    pub fn new(
        robot: &'a Robot,
        model: &'a M,
        gait: &'a G,
        options: RapierOptions,
        start: &State,
    ) -> Result<Self, DynamicsError> {
        Self::build(robot, model, gait, options, start, 0.0)
    }

    /// The world at time `t0` with the body in `start`: joints at the gait's angles of
    /// `t0`, and merged into their parents the links of joints held still from `t0` on.
    /// When more joints will be held later (a ramped offset), `step` rebuilds the world
    /// then (`rebuild_at`).
    fn build(
        robot: &'a Robot,
        model: &'a M,
        gait: &'a G,
        options: RapierOptions,
        start: &State,
        t0: f64,
    ) -> Result<Self, DynamicsError> {
        let invalid = |key: &str, value: String, reason: &str| DynamicsError::InvalidValue {
            key: key.into(),
            value,
            reason: reason.into(),
        };
        if !(options.dt_s.is_finite() && options.dt_s > 0.0) {
            return Err(invalid(
                "dt",
                format!("{}", options.dt_s),
                "the time step must be finite and positive",
            ));
        }
        if let Some(tank) = &options.tank {
            tank.validate()?;
        }
        check_divergence(t0, &start.0)?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO; // weight and buoyancy are the force model's
        world.integration_parameters.dt = options.dt_s;
        // One substep per step: the fluid terms are added per step.
        world.integration_parameters.num_solver_iterations = 1;

        let links = robot.links();
        let mut motions = vec![JointMotion::default(); robot.joints().len()];
        gait.sample(t0, &mut motions);
        let angles: Vec<f64> = motions.iter().map(|m| m.angle_rad).collect();
        let start_poses = robot.link_poses(&angles);
        // Links joined to their parent by a fixed joint, or by one the gait holds still
        // for all time, ride on the parent's rigid body: `host[i]` is the link whose body
        // carries link i, `rel[i]` link i's frame in the host's frame. Fewer bodies and
        // degrees of freedom make rapier's mass matrix smaller (its assembly and
        // factorisation were half of a step). A gait that holds every joint keeps them all.
        let held_from = |j: usize| match robot.joints()[j].kind {
            JointKind::Fixed => Some(0.0),
            _ => gait.held_from(tursiops_robot::JointId(j)).map(|(t, _)| t),
        };
        let held = |j: usize| held_from(j).is_some_and(|t| t <= t0);
        // The next time a joint comes to rest, if any: the world is rebuilt then.
        let rebuild_at = (0..robot.joints().len())
            .filter_map(held_from)
            .filter(|&t| t > t0)
            .reduce(f64::min);
        let fuse = !(0..robot.joints().len()).all(held);
        let mut host: Vec<usize> = (0..links.len()).collect();
        for (i, link) in links.iter().enumerate().skip(1) {
            if let Some(jid) = link.parent_joint
                && fuse
                && held(jid.0)
            {
                host[i] = host[robot.joints()[jid.0].parent.0];
            }
        }
        // A held joint is at its constant angle from t = 0, so the start poses fix `rel`.
        let rel: Vec<nalgebra::Isometry3<f64>> = (0..links.len())
            .map(|i| start_poses[host[i]].inverse() * start_poses[i])
            .collect();
        let group = |h: usize| {
            let (host, rel) = (&host, &rel);
            robot.composite_of(
                (0..links.len())
                    .filter(move |&k| host[k] == h)
                    .map(move |k| (tursiops_robot::LinkId(k), rel[k])),
            )
        };
        // The root body's frame sits at the centre of mass of what it carries, where
        // rapier's root velocity is measured.
        let root_com = group(0).com_m;
        let body_pose = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(start.position()),
            start.attitude(),
        );
        let offset = |h: usize| if h == 0 { root_com } else { Vec3::zeros() };
        let mut handles: Vec<Option<RigidBodyHandle>> = vec![None; links.len()];
        for h in (0..links.len()).filter(|&k| host[k] == k) {
            let frame = body_pose * start_poses[h] * nalgebra::Translation3::from(offset(h));
            let g = group(h);
            let inertia = g.inertia_about_com();
            let props = MassProperties::with_inertia_matrix(
                v3(&(g.com_m - offset(h))),
                g.mass_kg,
                rapier3d_f64::math::Matrix::from_cols(
                    v3(&inertia.column(0).into_owned()),
                    v3(&inertia.column(1).into_owned()),
                    v3(&inertia.column(2).into_owned()),
                ),
            );
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(&frame))
                .additional_mass_properties(props)
                .can_sleep(false)
                .build();
            handles[h] = Some(world.insert_body(rb));
        }
        let bodies: Vec<RigidBodyHandle> =
            (0..links.len()).filter_map(|i| handles[host[i]]).collect();
        for (i, link) in links.iter().enumerate() {
            // Collision shapes matter only against tank walls.
            let shapes = link.collision_shapes().filter(|_| options.tank.is_some());
            for (shape_pose, shape) in shapes {
                let builder = match shape {
                    CollisionShape::Box { half_extents_m: h } => {
                        ColliderBuilder::cuboid(h.x, h.y, h.z)
                    }
                    CollisionShape::Sphere { radius_m } => ColliderBuilder::ball(radius_m),
                    // URDF cylinders and capsules lie along z, rapier's cylinder along y.
                    CollisionShape::Cylinder { radius_m, length_m } => {
                        ColliderBuilder::cylinder(0.5 * length_m, radius_m)
                    }
                    CollisionShape::Capsule { radius_m, length_m } => {
                        ColliderBuilder::capsule_z(0.5 * length_m, radius_m)
                    }
                };
                let mut local =
                    nalgebra::Translation3::from(-offset(host[i])) * rel[i] * shape_pose;
                if matches!(shape, CollisionShape::Cylinder { .. }) {
                    local *= UnitQuaternion::from_axis_angle(
                        &Vec3::x_axis(),
                        std::f64::consts::FRAC_PI_2,
                    );
                }
                let collider = builder
                    .position(pose(&local))
                    .density(0.0)
                    .friction(0.1)
                    .restitution(0.0)
                    .build();
                world.insert_collider(collider, Some(bodies[i]));
            }
        }

        let mut driven = vec![None; robot.joints().len()];
        for (j, joint) in robot.joints().iter().enumerate() {
            if host[joint.child.0] != joint.child.0 {
                continue; // merged into its parent's body
            }
            let parent_host = host[joint.parent.0];
            let b = x_to(&joint.axis);
            let frame1 = nalgebra::Translation3::from(-offset(parent_host))
                * rel[joint.parent.0]
                * joint.origin
                * b;
            let frame2 = nalgebra::Translation3::from(-offset(joint.child.0))
                * nalgebra::Isometry3::from_parts(nalgebra::Translation3::identity(), b);
            let locked = match joint.kind {
                JointKind::Fixed => JointAxesMask::all(),
                JointKind::Revolute { .. } | JointKind::Continuous => {
                    JointAxesMask::LOCKED_REVOLUTE_AXES
                }
                #[allow(unreachable_patterns)]
                _ => {
                    return Err(invalid(
                        &format!("joint {}", joint.name),
                        format!("{:?}", joint.kind),
                        "the rapier backend drives revolute, continuous and fixed joints only",
                    ));
                }
            };
            let data = GenericJointBuilder::new(locked)
                .local_frame1(pose(&frame1))
                .local_frame2(pose(&frame2))
                .contacts_enabled(false)
                .build();
            // Kinematic: the joint's velocity is prescribed (set every step so that the joint
            // lands on the gait's angle); its reaction on the body is added in `step`.
            let handle = world
                .multibody_joints
                .insert_kinematic(bodies[joint.parent.0], bodies[joint.child.0], data, true)
                .ok_or_else(|| {
                    invalid(
                        &format!("joint {}", joint.name),
                        joint.name.clone(),
                        "rapier refused the joint (it would close a loop)",
                    )
                })?;
            if let Some((mb, link)) = world.multibody_joints.get(handle)
                && joint.is_movable()
                && let Some(l) = mb.link(link)
            {
                driven[j] = Some(Driven {
                    dof: l.assembly_id(),
                    link,
                });
            }
        }
        // A robot of one link gives rapier no multibody (and tursiops no joints to drive).
        let multibody = world
            .multibody_joints
            .rigid_body_link(bodies[0])
            .map(|link| link.multibody)
            .ok_or_else(|| {
                invalid(
                    "robot",
                    robot.name().to_string(),
                    "the rapier backend needs a robot with at least one joint",
                )
            })?;
        // Rapier damps every angular degree of freedom by default (0.1); the fluid is the
        // only damping here.
        if let Some(mb) = world.multibody_joints.get_multibody_mut(multibody) {
            mb.damping_mut().fill(0.0);
            // Rapier starts every joint at angle zero: move the driven ones to the gait's
            // starting angles (else the first step would snap them there, with a kick).
            let mut disp = vec![0.0; mb.ndofs()];
            for (j, d) in driven.iter().enumerate() {
                if let Some(d) = d {
                    disp[d.dof] = motions[j].angle_rad;
                }
            }
            mb.apply_displacements(&disp);
            mb.forward_kinematics(&world.bodies, true);
            mb.update_rigid_bodies(&mut world.bodies, false);
        }

        if let Some(tank) = options.tank {
            let c = Vec3::from(tank.centre_m);
            let [sx, sy, sz] = tank.size_m;
            let walls = world.insert_body(RigidBodyBuilder::fixed().build());
            let half = [0.5 * sx, 0.5 * sy, 0.5 * sz];
            for axis in 0..3 {
                for sign in [-1.0, 1.0] {
                    let mut h = [half[0] + WALL_M, half[1] + WALL_M, half[2] + WALL_M];
                    h[axis] = 0.5 * WALL_M;
                    let mut at = c;
                    at[axis] += sign * (half[axis] + 0.5 * WALL_M);
                    let collider = ColliderBuilder::cuboid(h[0], h[1], h[2])
                        .translation(v3(&at))
                        .friction(0.1)
                        .restitution(0.0)
                        .build();
                    world.insert_collider(collider, Some(walls));
                }
            }
        }

        // The links each joint carries: the child and everything below it.
        let subtrees: Vec<Vec<usize>> = robot
            .joints()
            .iter()
            .map(|joint| {
                (0..links.len())
                    .filter(|&i| {
                        let mut k = i;
                        loop {
                            if k == joint.child.0 {
                                return true;
                            }
                            match links[k].parent_joint {
                                Some(pj) => k = robot.joints()[pj.0].parent.0,
                                None => return false,
                            }
                        }
                    })
                    .collect()
            })
            .collect();
        let mut added = Matrix6::zeros();
        for (i, a) in robot.added_mass.diagonal.iter().enumerate() {
            added[(i, i)] = *a;
        }
        let kinematics = Kinematics::new(robot);
        let mut sim = RapierSimulator {
            robot,
            model,
            gait,
            options,
            world,
            multibody,
            bodies,
            host,
            rel,
            driven,
            subtrees,
            root_com,
            added,
            motions,
            kinematics,
            time_s: t0,
            steps: 0,
            rebuild_at,
            lin: start.linear_velocity(),
            ang: start.angular_velocity(),
        };
        if options.planar {
            sim.lin.z = 0.0;
            sim.ang.x = 0.0;
            sim.ang.y = 0.0;
        }
        sim.write_root_twist();
        Ok(sim)
    }

    /// Simulation time, s.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Steps taken.
    #[must_use]
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> &RapierOptions {
        &self.options
    }

    /// Pose of the body frame (origin at the robot's rest-pose centre of mass) in the world.
    fn origin_pose(&self) -> (Vec3, UnitQuaternion<f64>) {
        let p = self.world.bodies[self.bodies[0]].position();
        let q = unrot(p.rotation);
        let x = na(p.translation) - q * self.root_com;
        (x, q)
    }

    /// The body's state in the native layout: position and attitude of the body frame,
    /// body-frame twist at its origin.
    #[must_use]
    pub fn state(&self) -> State {
        let (x, q) = self.origin_pose();
        State::new(x, q, self.lin, self.ang)
    }

    /// World pose of link `i`'s URDF frame.
    fn link_frame(&self, i: usize) -> nalgebra::Isometry3<f64> {
        let p = self.world.bodies[self.bodies[i]].position();
        let iso = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(na(p.translation)),
            unrot(p.rotation),
        );
        let host = if self.host[i] == 0 {
            iso * nalgebra::Translation3::from(-self.root_com)
        } else {
            iso
        };
        host * self.rel[i]
    }

    /// World pose of every link frame (indexed by `LinkId`).
    #[must_use]
    pub fn link_poses(&self) -> Vec<nalgebra::Isometry3<f64>> {
        (0..self.bodies.len()).map(|i| self.link_frame(i)).collect()
    }

    /// Composite spatial inertia of the whole multibody in its current configuration,
    /// about the body origin, in body axes (6x6, ordered linear then angular).
    fn composite_inertia(&self, x: &Vec3, q: &UnitQuaternion<f64>) -> Matrix6<f64> {
        let to_body =
            nalgebra::Isometry3::from_parts(nalgebra::Translation3::from(*x), *q).inverse();
        let rb = self
            .robot
            .composite((0..self.bodies.len()).map(|i| to_body * self.link_frame(i)));
        let first = skew(&(rb.com_m * rb.mass_kg));
        let mut h = Matrix6::zeros();
        for (r, k, b) in [
            (0, 0, Matrix3::identity() * rb.mass_kg),
            (0, 3, -first),
            (3, 0, first),
            (3, 3, rb.inertia_kg_m2),
        ] {
            h.fixed_view_mut::<3, 3>(r, k).copy_from(&b);
        }
        h
    }

    /// Kinetic energy of the multibody's body twist with the composite and added mass,
    /// `nu^T (H + M_A) nu / 2`, J (the fins' motion relative to the body left out, as the
    /// native integrators' lumped body does).
    #[must_use]
    pub fn kinetic_energy_j(&self) -> f64 {
        let (x, q) = self.origin_pose();
        let h = self.composite_inertia(&x, &q) + self.added;
        let nu = Vector6::new(
            self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z,
        );
        0.5 * nu.dot(&(h * nu))
    }

    /// Writes the body twist into rapier's root degrees of freedom (velocity of the root
    /// rigid body's frame, at the body link's centre of mass, and angular velocity, world).
    fn write_root_twist(&mut self) {
        let (_, q) = self.origin_pose();
        let w = q * self.ang;
        let v = q * (self.lin + self.ang.cross(&self.root_com));
        if let Some(mb) = self
            .world
            .multibody_joints
            .get_multibody_mut(self.multibody)
        {
            let mut g = mb.generalized_velocity_mut();
            for i in 0..3 {
                g[i] = v[i];
                g[3 + i] = w[i];
            }
        }
    }

    /// Reads rapier's root degrees of freedom as a body-frame twist at the body origin.
    fn read_root_twist(&self, q: &UnitQuaternion<f64>) -> (Vec3, Vec3) {
        let mut v = Vec3::zeros();
        let mut w = Vec3::zeros();
        if let Some(mb) = self.world.multibody_joints.get_multibody(self.multibody) {
            let g = mb.generalized_velocity();
            for i in 0..3 {
                v[i] = g[i];
                w[i] = g[3 + i];
            }
        }
        let wb = q.inverse() * w;
        let vb = q.inverse() * v - wb.cross(&self.root_com);
        (vb, wb)
    }

    /// Advances one step of `dt`.
    ///
    /// # Errors
    /// [`DynamicsError::Diverged`] when the state stops being finite or runs away,
    /// naming the time and the variable.
    pub fn step(&mut self) -> Result<(), DynamicsError> {
        let dt = self.options.dt_s;
        let t = self.time_s;
        let (x0, q0) = self.origin_pose();
        // 1. The fluid's wrench at t (the paper's force model, eqs. 5-30).
        self.gait.sample(t, &mut self.motions);
        self.kinematics.update(self.robot, &self.motions);
        let body = BodyState {
            linear_velocity_m_s: self.lin,
            angular_velocity_rad_s: self.ang,
            attitude: q0,
        };
        let mut wrench: Wrench =
            self.model
                .wrench(&ForceInput::new(self.robot, &self.kinematics, &body, t));
        let nu0 = Vector6::new(
            self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z,
        );
        let fluid = self.added * nu0;
        let p_a = Vec3::new(fluid[0], fluid[1], fluid[2]);
        let h_a = Vec3::new(fluid[3], fluid[4], fluid[5]);
        if !self.options.munk_moment {
            // Eq. 48 drops p x v; the impulse balance below would produce it.
            wrench.torque -= p_a.cross(&self.lin);
        }
        {
            let root = &mut self.world.bodies[self.bodies[0]];
            root.reset_forces(false);
            root.reset_torques(false);
            root.add_force_at_point(v3(&(q0 * wrench.force)), v3(&x0), false);
            root.add_torque(v3(&(q0 * wrench.torque)), false);
        }
        // 2. Every joint's velocity set so that it lands on the gait's angle at t + dt; the
        //    momentum this change gives the appendages (at the old pose, about x0) is
        //    what their reaction takes from the body, subtracted in 4.
        self.gait.sample(t + dt, &mut self.motions);
        let (mut jump_lin, mut jump_ang) = (Vec3::zeros(), Vec3::zeros());
        for (j, joint) in self.robot.joints().iter().enumerate() {
            let Some(d) = self.driven[j] else { continue };
            let Some(mb) = self
                .world
                .multibody_joints
                .get_multibody_mut(self.multibody)
            else {
                continue;
            };
            let angle = mb.link(d.link).map_or(0.0, |l| l.joint.coords()[3]);
            let mut g = mb.generalized_velocity_mut();
            let rate = (self.motions[j].angle_rad - angle) / dt;
            let change = rate - g[d.dof];
            g[d.dof] = rate;
            if change == 0.0 {
                continue;
            }
            let parent = self.link_frame(joint.parent.0);
            let anchor = parent * nalgebra::Point3::from(joint.origin.translation.vector);
            let axis = parent.rotation * (joint.origin.rotation * joint.axis.into_inner());
            for &i in &self.subtrees[j] {
                let link = &self.robot.links()[i];
                let frame = self.link_frame(i);
                let c = (frame * nalgebra::Point3::from(link.com_m)).coords;
                let dv = axis.cross(&(c - anchor.coords)) * change;
                let r = frame.rotation.to_rotation_matrix();
                let i_world = r.matrix() * link.inertia_kg_m2 * r.matrix().transpose();
                jump_lin += dv * link.mass_kg;
                jump_ang += i_world * axis * change + (c - x0).cross(&(dv * link.mass_kg));
            }
        }
        // 3. Rapier moves the rigid multibody.
        self.world.step();
        // 4. Total impulse (body + fluid), world axes, about the new origin x1: the rigid
        //    part as rapier left it, the fluid part `M_A nu_old` carried over from x0.
        let (x1, q1) = self.origin_pose();
        let (v_r, w_r) = self.read_root_twist(&q1);
        let h = self.composite_inertia(&x1, &q1);
        let nu_r = Vector6::new(v_r.x, v_r.y, v_r.z, w_r.x, w_r.y, w_r.z);
        let k_rb = h * nu_r;
        let carried_lin = q0 * p_a - jump_lin;
        let carried_ang = q0 * h_a - jump_ang;
        let lin_w = q1 * Vec3::new(k_rb[0], k_rb[1], k_rb[2]) + carried_lin;
        let ang_w =
            q1 * Vec3::new(k_rb[3], k_rb[4], k_rb[5]) + carried_ang + (x0 - x1).cross(&carried_lin);
        let m = h + self.added;
        // 5. (H + M_A) nu = R^T K at the pose the new twist itself reaches from the old
        //    pose (semi-implicit Euler), found by one fixed-point pass from rapier's pose.
        let (xr0, qr0) = (x0 + q0 * self.root_com, q0);
        let w0_world = q0 * self.ang;
        let v0_root = q0 * (self.lin + self.ang.cross(&self.root_com));
        const P: [usize; 3] = [0, 1, 5];
        // Factorised once for the passes: the (u, v, r) block in planar mode, else all of M.
        let planar_lu = self
            .options
            .planar
            .then(|| Matrix3::from_fn(|a, b| m[(P[a], P[b])]).lu());
        let full = if self.options.planar {
            None
        } else {
            m.cholesky()
        };
        let (mut x, mut q) = (x1, q1);
        for pass in 0..PASSES {
            let qi = q.inverse();
            let lin_b = qi * lin_w;
            let ang_b = qi * (ang_w + (x1 - x).cross(&lin_w));
            let rhs = Vector6::new(lin_b.x, lin_b.y, lin_b.z, ang_b.x, ang_b.y, ang_b.z);
            let nu = if let Some(lu) = &planar_lu {
                let r = nalgebra::Vector3::new(rhs[0], rhs[1], rhs[5]);
                let s = lu.solve(&r).unwrap_or(r * f64::NAN);
                Vector6::new(s[0], s[1], 0.0, 0.0, 0.0, s[2])
            } else {
                full.as_ref()
                    .map_or(Vector6::repeat(f64::NAN), |c| c.solve(&rhs))
            };
            self.lin = Vec3::new(nu[0], nu[1], nu[2]);
            self.ang = Vec3::new(nu[3], nu[4], nu[5]);
            if pass + 1 == PASSES {
                break;
            }
            // Trapezoidal rule on the pose: second order, as the impulse is exact. The
            // composite inertia in body axes does not depend on the pose, only the
            // impulse's body components do.
            let w_world = 0.5 * (q * self.ang + w0_world);
            let v_root = 0.5 * (q * (self.lin + self.ang.cross(&self.root_com)) + v0_root);
            q = UnitQuaternion::from_scaled_axis(w_world * dt) * qr0;
            x = xr0 + v_root * dt - q * self.root_com;
            if self.options.planar {
                q = UnitQuaternion::from_axis_angle(&Vec3::z_axis(), q.euler_angles().2);
                x.z = 0.0;
            }
        }
        self.set_origin_pose(&x, &q);
        self.write_root_twist();
        self.time_s = t + dt;
        self.steps += 1;
        check_divergence(self.time_s, &self.state().0)?;
        if self.rebuild_at.is_some_and(|t_rest| self.time_s >= t_rest) {
            // The joints that have come to rest ride on their parents from now on. The
            // body's pose and twist carry over; the merged joints' rates are zero, so
            // no momentum is lost.
            let steps = self.steps;
            let rates = self.joint_rates();
            *self = Self::build(
                self.robot,
                self.model,
                self.gait,
                self.options,
                &self.state(),
                self.time_s,
            )?;
            self.steps = steps;
            // The joints still driven keep their rates: the next step's momentum jump is
            // measured from them, as without the rebuild.
            if let Some(mb) = self
                .world
                .multibody_joints
                .get_multibody_mut(self.multibody)
            {
                let mut g = mb.generalized_velocity_mut();
                for (d, rate) in self.driven.iter().zip(&rates) {
                    if let (Some(d), Some(rate)) = (d, rate) {
                        g[d.dof] = *rate;
                    }
                }
            }
        }
        Ok(())
    }

    /// Every driven joint's rate as rapier holds it (indexed by `JointId`).
    fn joint_rates(&self) -> Vec<Option<f64>> {
        let mb = self.world.multibody_joints.get_multibody(self.multibody);
        self.driven
            .iter()
            .map(|d| {
                let (d, mb) = (d.as_ref()?, mb?);
                Some(mb.generalized_velocity()[d.dof])
            })
            .collect()
    }

    /// Moves the body frame to `x`, `q` (joints unchanged).
    fn set_origin_pose(&mut self, x: &Vec3, q: &UnitQuaternion<f64>) {
        let frame = nalgebra::Isometry3::from_parts(nalgebra::Translation3::from(*x), *q)
            * nalgebra::Translation3::from(self.root_com);
        let root = self.bodies[0];
        self.world.bodies[root].set_position(pose(&frame), false);
        if let Some(mb) = self
            .world
            .multibody_joints
            .get_multibody_mut(self.multibody)
        {
            mb.forward_kinematics(&self.world.bodies, true);
            mb.update_rigid_bodies(&mut self.world.bodies, false);
        }
    }

    /// Runs `steps` steps, calling `observe(step, t, state)` after the initial state
    /// (step 0) and after every step; the state vector has the native layout.
    ///
    /// # Errors
    /// As [`step`](RapierSimulator::step).
    pub fn run<F>(&mut self, steps: usize, mut observe: F) -> Result<(), DynamicsError>
    where
        F: FnMut(usize, f64, &StateVector),
    {
        observe(self.steps, self.time_s, &self.state().0);
        for _ in 0..steps {
            self.step()?;
            observe(self.steps, self.time_s, &self.state().0);
        }
        Ok(())
    }

    /// Whether every link's frame origin lies inside the tank (`true` without a tank).
    #[must_use]
    pub fn inside_tank(&self) -> bool {
        self.options.tank.is_none_or(|tank| {
            self.link_poses()
                .iter()
                .all(|p| tank.contains(&p.translation.vector))
        })
    }
}
