//! One step: the fluid's wrench, rapier's step, the added-mass impulse balance.

use nalgebra::{Matrix3, UnitQuaternion, Vector6};
use tursiops_dynamics::{DynamicsError, StateVector, check_divergence};
use tursiops_hydro::{BodyState, ForceInput, ForceModel, Wrench};
use tursiops_robot::{JointTrajectory, Vec3};

use super::RapierSimulator;
use crate::convert::{pose, v3};

const PASSES: usize = 3;

impl<'a, M: ForceModel + ?Sized, G: JointTrajectory + Clone> RapierSimulator<'a, M, G> {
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
            self.rebuild()?;
        }
        Ok(())
    }

    /// Rebuilds the world at the current time from the gait as it now is: the joints it
    /// holds still from now on ride on their parents, the others are driven. The body's
    /// pose and twist and the driven joints' rates carry over. [`step`](Self::step) calls
    /// it when a ramped joint comes to rest; call it after changing the gait through
    /// [`gait_mut`](Self::gait_mut) so that joints it held start to move.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn rebuild(&mut self) -> Result<(), DynamicsError> {
        // The joints that have come to rest ride on their parents from now on. The
        // body's pose and twist carry over; the merged joints' rates are zero, so
        // no momentum is lost.
        let steps = self.steps;
        let rates = self.joint_rates();
        *self = Self::build(
            self.robot,
            self.model,
            self.gait.clone(),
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
}
