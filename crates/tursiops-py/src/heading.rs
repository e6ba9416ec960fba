//! The dynamics of the gymnasium task `tursiops/DolphinHeading-v0` for one robot or many:
//! actions to joint commands, one step of each robot, observations and rewards. The
//! Python environments (`python/tursiops/gym.py`) own the spaces, the seeding and the
//! episode bookkeeping; this owns the physics, stepping many robots on Rust threads.

use std::sync::Mutex;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;
use tursiops::control::{JointCommand, angle_difference};
use tursiops::robot::JointId;

use crate::stepping::{Run, run_err};

/// Observation length: sin and cos of the heading error, yaw rate, surge, sway, head
/// angle, left and right pectoral swing angles.
const OBSERVATION: usize = 8;
/// Action length: head offset and pectoral-fin asymmetry, each in [-1, 1].
const ACTION: usize = 2;
/// The weight of the action's squared size in the reward.
const EFFORT: f64 = 0.01;

/// One robot of the task.
struct Task {
    run: Run,
    head: JointId,
    /// Left and right pectoral swing joints.
    swing: [JointId; 2],
    head_max_rad: f64,
    fin_max_rad: f64,
    target_rad: f64,
}

impl Task {
    fn new(sim: tursiops::Simulation, fin_max_rad: f64) -> PyResult<Task> {
        let run = Run::begin(sim)?;
        let head = run.joint("head_yaw")?;
        let swing = [
            run.joint("pectoral_left_swing")?,
            run.joint("pectoral_right_swing")?,
        ];
        let robot = run.borrow_owner().robot();
        let limit = |id: JointId| {
            robot.joints()[id.0]
                .limits_rad()
                .map_or(f64::INFINITY, |(lo, hi)| lo.abs().min(hi.abs()))
        };
        let head_max_rad = limit(head);
        if !head_max_rad.is_finite() {
            return Err(PyValueError::new_err(
                "head_yaw: the task needs the joint's angle limits in the robot description",
            ));
        }
        let fin_max_rad = fin_max_rad.min(limit(swing[0])).min(limit(swing[1]));
        Ok(Task {
            run,
            head,
            swing,
            head_max_rad,
            fin_max_rad,
            target_rad: 0.0,
        })
    }

    fn observe(&self, out: &mut [f64]) {
        let s = self.run.borrow_dependent();
        let state = s.state();
        let error = angle_difference(self.target_rad, state.yaw());
        let v = state.linear_velocity();
        let joints = s.joints();
        out.copy_from_slice(&[
            error.sin(),
            error.cos(),
            state.angular_velocity().z,
            v.x,
            v.y,
            joints[self.head.0].angle_rad,
            joints[self.swing[0].0].angle_rad,
            joints[self.swing[1].0].angle_rad,
        ]);
    }

    fn reset(&mut self, target_rad: f64) -> Result<(), tursiops::Error> {
        self.target_rad = target_rad;
        self.run.with_dependent_mut(|_, s| s.reset())
    }

    /// Takes `action`, steps one control interval, returns the reward and whether the run
    /// reached its duration.
    fn step(&mut self, action: &[f64]) -> Result<(f64, bool), tursiops::Error> {
        let a0 = action[0].clamp(-1.0, 1.0);
        let a1 = action[1].clamp(-1.0, 1.0);
        let (head, swing, fin) = (self.head, self.swing, self.fin_max_rad);
        let head_rad = a0 * self.head_max_rad;
        // The fin on the side of a1 turns broadside (a drag on that side), the other stays
        // level: mirror-symmetric, since both swing axes are the body's y axis.
        let left = a1.max(0.0) * fin;
        let right = (-a1).max(0.0) * fin;
        let more = self.run.with_dependent_mut(|_, s| {
            s.command(head, JointCommand::hold(head_rad))?;
            s.command(swing[0], JointCommand::hold(left))?;
            s.command(swing[1], JointCommand::hold(right))?;
            s.step()
        })?;
        let yaw = self.run.borrow_dependent().state().yaw();
        let error = angle_difference(self.target_rad, yaw);
        let reward = -error.abs() / std::f64::consts::PI - EFFORT * (a0 * a0 + a1 * a1);
        Ok((reward, !more))
    }
}

/// The task for `n` robots, stepped together.
#[pyclass(module = "tursiops._native", frozen)]
pub struct HeadingTasks {
    tasks: Mutex<Vec<Task>>,
    pool: rayon::ThreadPool,
}

impl HeadingTasks {
    fn with<T>(&self, f: impl FnOnce(&mut Vec<Task>) -> PyResult<T>) -> PyResult<T> {
        f(&mut *crate::lock(&self.tasks)?)
    }
}

#[pymethods]
impl HeadingTasks {
    /// `n` robots, each the simulation of `args` (the arguments of `tursiops simulate`),
    /// stepped on `threads` threads; the pectoral swing at full action is `fin_max_rad`
    /// (within the joints' limits).
    #[new]
    #[pyo3(signature = (n, threads, fin_max_rad, **kwargs))]
    fn new(
        n: usize,
        threads: usize,
        fin_max_rad: f64,
        kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
    ) -> PyResult<HeadingTasks> {
        if n == 0 {
            return Err(PyValueError::new_err("num_envs 0: must be at least 1"));
        }
        if !(fin_max_rad.is_finite() && fin_max_rad >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "fin_max_deg {}: must be finite and not negative",
                fin_max_rad.to_degrees()
            )));
        }
        let (case, record) = crate::load(kwargs, "HeadingTasks")?;
        let tasks = (0..n)
            .map(|_| Task::new(crate::stepping::stepped(&case, record)?, fin_max_rad))
            .collect::<PyResult<Vec<_>>>()?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.clamp(1, n))
            .build()
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(HeadingTasks {
            tasks: Mutex::new(tasks),
            pool,
        })
    }

    /// The number of robots.
    fn __len__(&self) -> PyResult<usize> {
        self.with(|t| Ok(t.len()))
    }

    /// Head and pectoral-swing angle limits used at full action, rad.
    #[getter]
    fn limits_rad(&self) -> PyResult<(f64, f64)> {
        self.with(|t| Ok((t[0].head_max_rad, t[0].fin_max_rad)))
    }

    /// Each robot's simulation time, s.
    #[getter]
    fn times_s(&self) -> PyResult<Vec<f64>> {
        self.with(|t| {
            Ok(t.iter()
                .map(|t| t.run.borrow_dependent().time_s())
                .collect())
        })
    }

    /// Resets robots `indices` to t = 0 with new heading targets (rad); the observations
    /// of every robot, row by row.
    fn reset(
        &self,
        py: Python<'_>,
        indices: Vec<usize>,
        targets_rad: Vec<f64>,
    ) -> PyResult<Vec<f64>> {
        if indices.len() != targets_rad.len() {
            return Err(PyValueError::new_err("one target per reset robot"));
        }
        py.detach(|| {
            self.with(|tasks| {
                for (&i, &t) in indices.iter().zip(&targets_rad) {
                    let task = tasks
                        .get_mut(i)
                        .ok_or_else(|| PyValueError::new_err(format!("robot {i}: out of range")))?;
                    task.reset(t).map_err(|e| run_err(&e))?;
                }
                Ok(observations(tasks))
            })
        })
    }

    /// Steps every robot with its action (row by row, `n x 2`), but those `hold` marks
    /// (just reset: they stay at their start, reward 0); the observations, the rewards and
    /// whether each robot reached the end of its run.
    #[pyo3(signature = (actions, hold=None))]
    fn step(
        &self,
        py: Python<'_>,
        actions: Vec<f64>,
        hold: Option<Vec<bool>>,
    ) -> PyResult<(Vec<f64>, Vec<f64>, Vec<bool>)> {
        py.detach(|| {
            self.with(|tasks| {
                if actions.len() != tasks.len() * ACTION {
                    return Err(PyValueError::new_err(format!(
                        "actions: {} numbers for {} robots of {ACTION}",
                        actions.len(),
                        tasks.len()
                    )));
                }
                if let Some(bad) = actions.iter().find(|a| !a.is_finite()) {
                    return Err(PyValueError::new_err(format!(
                        "action {bad}: must be finite"
                    )));
                }
                let hold = hold.unwrap_or_else(|| vec![false; tasks.len()]);
                if hold.len() != tasks.len() {
                    return Err(PyValueError::new_err(format!(
                        "hold: {} flags for {} robots",
                        hold.len(),
                        tasks.len()
                    )));
                }
                let one = |(t, (a, h)): (&mut Task, (&[f64], &bool))| {
                    if *h { Ok((0.0, false)) } else { t.step(a) }
                };
                let outcomes: Vec<Result<(f64, bool), tursiops::Error>> = if tasks.len() == 1 {
                    tasks
                        .iter_mut()
                        .zip(actions.chunks(ACTION).zip(&hold))
                        .map(one)
                        .collect()
                } else {
                    self.pool.install(|| {
                        tasks
                            .par_iter_mut()
                            .zip(actions.par_chunks(ACTION).zip(hold.par_iter()))
                            .map(one)
                            .collect()
                    })
                };
                let mut rewards = Vec::with_capacity(tasks.len());
                let mut ended = Vec::with_capacity(tasks.len());
                for o in outcomes {
                    let (r, e) = o.map_err(|e| run_err(&e))?;
                    rewards.push(r);
                    ended.push(e);
                }
                Ok((observations(tasks), rewards, ended))
            })
        })
    }
}

fn observations(tasks: &[Task]) -> Vec<f64> {
    let mut obs = vec![0.0; tasks.len() * OBSERVATION];
    for (t, o) in tasks.iter().zip(obs.chunks_mut(OBSERVATION)) {
        t.observe(o);
    }
    obs
}
