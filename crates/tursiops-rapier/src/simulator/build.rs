//! Building the rapier world: one rigid body per link, multibody joints, the tank.

use nalgebra::{Matrix6, UnitQuaternion};
use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::{
    ColliderBuilder, GenericJointBuilder, JointAxesMask, MassProperties, PhysicsWorld,
    RigidBodyBuilder, RigidBodyHandle,
};
use tursiops_dynamics::{DynamicsError, State, check_divergence};
use tursiops_hydro::ForceModel;
use tursiops_robot::{
    CollisionShape, JointKind, JointMotion, JointTrajectory, Kinematics, Robot, Vec3,
};

use super::{Driven, RapierSimulator};
use crate::RapierOptions;
use crate::convert::{pose, v3, x_to};

impl<'a, M: ForceModel + ?Sized, G: JointTrajectory + Clone> RapierSimulator<'a, M, G> {
    /// Builds the rapier world: one rigid body per link, multibody joints, the tank.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidValue`] for a bad time step or tank, a joint kind rapier
    /// cannot drive (prismatic, floating), or a state that is not finite.
    pub fn new(
        robot: &'a Robot,
        model: &'a M,
        gait: G,
        options: RapierOptions,
        start: &State,
    ) -> Result<Self, DynamicsError> {
        if let Some(tank) = &options.tank {
            tank.validate()?;
            tank.holds(robot, start)?;
        }
        let a = robot.added_mass();
        if a.centre_m != tursiops_robot::Vec3::zeros() || a.zero_munk_terms {
            return Err(DynamicsError::InvalidValue {
                key: "added_mass".into(),
                value: tursiops_robot::shown_text(robot.name()),
                reason: "the rapier backend takes a diagonal added mass about the centre of mass with every Kirchhoff term; this robot's is about another point or drops the Munk terms (use a native integrator)".into(),
            });
        }
        Self::build(robot, model, gait, options, start, 0.0)
    }

    /// The world at time `t0` with the body in `start`: joints at the gait's angles of
    /// `t0`, and merged into their parents the links of joints held still from `t0` on.
    /// When more joints will be held later (a ramped offset), `step` rebuilds the world
    /// then (`rebuild_at`).
    pub(super) fn build(
        robot: &'a Robot,
        model: &'a M,
        gait: G,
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
            tank.add_walls(&mut world);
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
        for (i, a) in robot.added_mass().diagonal.iter().enumerate() {
            added[(i, i)] = *a;
        }
        let mut kinematics = Kinematics::new(robot);
        kinematics.set_accelerations(model.uses_accelerations());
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
}
