//! Directional stability of steady swimming: the surge-sway-yaw equations averaged over
//! one gait cycle, linearised about their equilibrium.
//!
//! With the body velocity `nu = (u, v, r)` held over a cycle, the cycle mean of the
//! generalised force `G(nu) = F(nu, t) + C(nu) nu` (the fluid forces plus the Kirchhoff
//! equations' Coriolis and Munk terms, eq. 47 as corrected in docs/MODEL.md) defines the
//! averaged planar dynamics `M nu' = G(nu)` (the classic averaging of a periodic forcing
//! much faster than the manoeuvre). Its equilibrium is the steady swimming state; the
//! eigenvalues of `M^-1 dG/dnu` there decide stability. For straight swimming the sway-yaw
//! pair decouples from surge, and the criterion of manoeuvring theory is
//! `C = Y_v N_r - N_v Y_r > 0` with the dimensional derivatives of `G`, `Y_r` including
//! `-m_x u` and `N_v` the Munk moment's `(m_x - m_y) u` (Abkowitz, Stability and Motion
//! Control of Ocean Vehicles, 1969; Fossen, Handbook of Marine Craft Hydrodynamics and
//! Motion Control, 2011, sec. 7.3).

use nalgebra::{Matrix3, Vector3};
use tursiops_dynamics::BodyDynamics;
use tursiops_gait::PatternGait;
use tursiops_hydro::{BodyState, ForceInput, ForceModel, Wrench};
use tursiops_robot::{JointMotion, JointTrajectory, Kinematics, Vec3};

use super::Simulation;
use crate::error::Error;

/// Samples of the gait per cycle in the averages.
const SAMPLES: usize = 96;

/// The linearised cycle-averaged dynamics about steady swimming
/// ([`Simulation::stability`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// The equilibrium `(u, v, r)` of the averaged equations, m/s, m/s, rad/s.
    pub equilibrium: [f64; 3],
    /// Eigenvalues `[re, im]` of `M^-1 dG/dnu`, 1/s, by decreasing real part.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Whether every eigenvalue's real part is negative (a perturbation decays).
    pub stable: bool,
    /// Dimensional derivatives of the cycle-mean sway force and yaw moment,
    /// `[Y_v, Y_r, N_v, N_r]` (N s/m, N s, N s, N m s), inertial terms included.
    pub derivatives: [f64; 4],
    /// The manoeuvring stability criterion `C = Y_v N_r - N_v Y_r`, N^2 s^2; with
    /// `Y_v < 0` and `N_r < 0`, the sway-yaw motion is stable when `C > 0`.
    pub criterion: f64,
    /// The same four derivatives per force component (and `inertia`, the Coriolis and
    /// Munk terms of the equations of motion), so a user sees what stabilises the robot
    /// and what does not.
    pub components: Vec<ComponentDerivatives>,
    /// The gait cycle averaged over, s.
    pub period_s: f64,
}

/// One component's share of [`Stability::derivatives`].
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentDerivatives {
    /// The component's name (as in the force breakdown), or `inertia`.
    pub name: String,
    /// `[Y_v, Y_r, N_v, N_r]` of this component.
    pub derivatives: [f64; 4],
}

/// The cycle-averaged planar generalised force at `nu`, total and per component.
struct Averager<'a> {
    sim: &'a Simulation,
    dynamics: BodyDynamics,
    kinematics: Vec<Kinematics>,
    times: Vec<f64>,
}

impl<'a> Averager<'a> {
    fn new(sim: &'a Simulation, gait: &dyn JointTrajectory, t0: f64) -> Result<Self, Error> {
        let dynamics = BodyDynamics::from_robot(&sim.robot, sim.dynamics)?;
        let period = gait.period_s();
        let mut motions = vec![JointMotion::default(); sim.robot.joints().len()];
        let mut kinematics = Vec::with_capacity(SAMPLES);
        let mut times = Vec::with_capacity(SAMPLES);
        for k in 0..SAMPLES {
            let t = t0 + period * (k as f64 + 0.5) / SAMPLES as f64;
            gait.sample(t, &mut motions);
            let mut kin = Kinematics::new(&sim.robot);
            kin.update(&sim.robot, &motions);
            kinematics.push(kin);
            times.push(t);
        }
        Ok(Averager {
            sim,
            dynamics,
            kinematics,
            times,
        })
    }

    fn body(nu: &Vector3<f64>) -> BodyState {
        BodyState {
            linear_velocity_m_s: Vec3::new(nu[0], nu[1], 0.0),
            angular_velocity_rad_s: Vec3::new(0.0, 0.0, nu[2]),
            ..BodyState::default()
        }
    }

    /// The planar part `(X, Y, N)` of a wrench.
    fn planar(w: &Wrench) -> Vector3<f64> {
        Vector3::new(w.force.x, w.force.y, w.torque.z)
    }

    /// `M` times the averaged planar acceleration: fluid forces plus inertial terms.
    fn generalised(&self, nu: &Vector3<f64>) -> Vector3<f64> {
        let body = Averager::body(nu);
        let mut sum = Wrench::zero();
        for (kin, &t) in self.kinematics.iter().zip(&self.times) {
            sum += self
                .sim
                .model
                .wrench(&ForceInput::new(&self.sim.robot, kin, &body, t));
        }
        let mean = Averager::planar(&sum) / SAMPLES as f64;
        mean + self.inertial(nu)
    }

    /// The Coriolis and Munk terms at `nu`: `M a - F` for a zero external wrench.
    fn inertial(&self, nu: &Vector3<f64>) -> Vector3<f64> {
        let body = Averager::body(nu);
        let (a, alpha) = self.dynamics.accelerations(
            &body.linear_velocity_m_s,
            &body.angular_velocity_rad_s,
            &Wrench::zero(),
        );
        self.mass() * Vector3::new(a.x, a.y, alpha.z)
    }

    fn mass(&self) -> Matrix3<f64> {
        let m = self.dynamics.mass_matrix();
        let idx = [0, 1, 5];
        Matrix3::from_fn(|i, j| m[(idx[i], idx[j])])
    }

    /// Per-component cycle means of `(X, Y, N)` at `nu`, in the model's order.
    fn components(&self, nu: &Vector3<f64>) -> Vec<(String, Vector3<f64>)> {
        let body = Averager::body(nu);
        let mut out: Vec<(String, Vector3<f64>)> = Vec::new();
        for (kin, &t) in self.kinematics.iter().zip(&self.times) {
            let input = ForceInput::new(&self.sim.robot, kin, &body, t);
            self.sim.model.for_each_component(&input, &mut |name, w| {
                let v = Averager::planar(&w) / SAMPLES as f64;
                match out.iter_mut().find(|(n, _)| n == name) {
                    Some((_, sum)) => *sum += v,
                    None => out.push((name.to_string(), v)),
                }
            });
        }
        out
    }
}

/// Central-difference steps in `(u, v, r)`.
const STEP: [f64; 3] = [1e-5, 1e-5, 1e-5];

fn jacobian(f: &dyn Fn(&Vector3<f64>) -> Vector3<f64>, nu: &Vector3<f64>) -> Matrix3<f64> {
    let mut j = Matrix3::zeros();
    for c in 0..3 {
        let mut hi = *nu;
        let mut lo = *nu;
        hi[c] += STEP[c];
        lo[c] -= STEP[c];
        j.set_column(c, &((f(&hi) - f(&lo)) / (2.0 * STEP[c])));
    }
    j
}

impl Simulation {
    /// The robot's directional stability under this simulation's gait: runs it, takes the
    /// cycle means of the last steady cycles as the starting guess, finds the equilibrium
    /// of the cycle-averaged surge-sway-yaw equations and linearises them there (see the
    /// module's equations). The linearisation is of the planar surge, sway and yaw, so
    /// the simulation must be planar; its integrator, step and duration give only the
    /// starting guess.
    ///
    /// ```
    /// use tursiops::Simulation;
    /// let s = Simulation::dolphin()?.duration_s(40.0).stability()?;
    /// assert_eq!(s.eigenvalues.len(), 3);
    /// assert!(s.equilibrium[0] > 0.0); // it swims forward
    /// # Ok::<(), tursiops::Error>(())
    /// ```
    pub fn stability(&self) -> Result<Stability, Error> {
        if self.custom_gait.is_some() {
            return Err(Error::InvalidValue {
                key: "gait".into(),
                value: "custom".into(),
                reason: "stability needs one of the built-in patterns".into(),
            });
        }
        if !self.dynamics.planar {
            return Err(Error::InvalidValue {
                key: "dynamics".into(),
                value: "six-dof".into(),
                reason: "stability linearises the planar surge-sway-yaw equations (eq. 50); \
                         run it planar"
                    .into(),
            });
        }
        if !self.holds.is_empty() || self.robot.propeller().is_some() {
            return Err(Error::InvalidValue {
                key: "holds".into(),
                value: format!("{}", self.holds.len()),
                reason: "the stability analysis averages the gait alone; held joints and propellers are not linearised".into(),
            });
        }
        let run = self.run()?;
        let tr = &run.trajectory;
        let period = run.period_s;
        // Starting guess: the mean of the last cycle.
        let t_end = tr.t_s.last().copied().unwrap_or(0.0);
        let from = tr.t_s.partition_point(|&t| t < t_end - period);
        let mean = |v: &[f64]| {
            let s = &v[from.min(v.len().saturating_sub(1))..];
            s.iter().sum::<f64>() / s.len().max(1) as f64
        };
        let mut nu = Vector3::new(mean(&tr.u_m_s), mean(&tr.v_m_s), mean(&tr.r_rad_s));
        let gait = PatternGait::with_joints(&self.robot, self.gait, &self.joint_names)?;
        let avg = Averager::new(self, &gait, t_end)?;
        let g = |nu: &Vector3<f64>| avg.generalised(nu);
        // Newton on the averaged equilibrium G(nu) = 0.
        let scale = avg.mass().diagonal().norm();
        for _ in 0..30 {
            let r = g(&nu);
            if r.norm() < 1e-11 * scale {
                break;
            }
            let j = jacobian(&g, &nu);
            let Some(step) = j.lu().solve(&r) else {
                break;
            };
            nu -= step;
            if !nu.iter().all(|x| x.is_finite()) {
                return Err(Error::InvalidValue {
                    key: "stability".into(),
                    value: "equilibrium".into(),
                    reason: "the averaged equations have no equilibrium near the simulated \
                             steady state"
                        .into(),
                });
            }
        }
        let dg = jacobian(&g, &nu);
        let a = avg
            .mass()
            .try_inverse()
            .map(|mi| mi * dg)
            .ok_or_else(|| Error::InvalidValue {
                key: "mass matrix".into(),
                value: "singular".into(),
                reason: "the planar mass matrix cannot be inverted".into(),
            })?;
        let mut eigenvalues: Vec<[f64; 2]> = a
            .complex_eigenvalues()
            .iter()
            .map(|z| [z.re, z.im])
            .collect();
        eigenvalues.sort_by(|x, y| y[0].total_cmp(&x[0]).then(y[1].total_cmp(&x[1])));
        let stable = eigenvalues.iter().all(|z| z[0] < 0.0);
        let sway_yaw = |j: &Matrix3<f64>| [j[(1, 1)], j[(1, 2)], j[(2, 1)], j[(2, 2)]];
        let derivatives = sway_yaw(&dg);
        let criterion = derivatives[0] * derivatives[3] - derivatives[2] * derivatives[1];
        // Per component: the same central differences on each cycle mean.
        let mut components: Vec<ComponentDerivatives> = Vec::new();
        let mut cols: Vec<(String, [Vector3<f64>; 3])> = Vec::new();
        for c in 0..3 {
            let mut hi = nu;
            let mut lo = nu;
            hi[c] += STEP[c];
            lo[c] -= STEP[c];
            let (ch, cl) = (avg.components(&hi), avg.components(&lo));
            for ((name, vh), (_, vl)) in ch.into_iter().zip(cl) {
                let d = (vh - vl) / (2.0 * STEP[c]);
                match cols.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, cs)) => cs[c] = d,
                    None => {
                        let mut cs = [Vector3::zeros(); 3];
                        cs[c] = d;
                        cols.push((name, cs));
                    }
                }
            }
        }
        for (name, cs) in cols {
            let j = Matrix3::from_columns(&cs);
            components.push(ComponentDerivatives {
                name,
                derivatives: sway_yaw(&j),
            });
        }
        let inertia = jacobian(&|nu: &Vector3<f64>| avg.inertial(nu), &nu);
        components.push(ComponentDerivatives {
            name: "inertia".into(),
            derivatives: sway_yaw(&inertia),
        });
        Ok(Stability {
            equilibrium: [nu[0], nu[1], nu[2]],
            eigenvalues,
            stable,
            derivatives,
            criterion,
            components,
            period_s: period,
        })
    }
}
