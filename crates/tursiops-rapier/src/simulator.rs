//! The simulator: its state and what it reports; the world's construction and the step
//! are in the submodules.

mod build;
mod step;

use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector6};
use rapier3d_f64::prelude::{MultibodyIndex, PhysicsWorld, RigidBodyHandle};
use tursiops_dynamics::State;
use tursiops_hydro::ForceModel;
use tursiops_robot::{JointMotion, JointTrajectory, Kinematics, Robot, Vec3};

use crate::RapierOptions;
use crate::convert::{na, skew, unrot};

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
///
/// The gait is held by value: pass `&gait` to borrow one. The world is rebuilt (with a
/// clone of the gait, which for a reference is the reference) when a joint the gait ramps
/// to a held angle comes to rest.
pub struct RapierSimulator<'a, M: ForceModel + ?Sized, G: JointTrajectory + Clone> {
    robot: &'a Robot,
    model: &'a M,
    gait: G,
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

impl<'a, M: ForceModel + ?Sized, G: JointTrajectory + Clone> RapierSimulator<'a, M, G> {
    /// The gait.
    #[must_use]
    pub fn gait(&self) -> &G {
        &self.gait
    }

    /// The gait, to change between steps (a closed-loop drive whose commands change at
    /// each control tick). The next step samples it.
    pub fn gait_mut(&mut self) -> &mut G {
        &mut self.gait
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
