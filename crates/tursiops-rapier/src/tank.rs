//! The tank: a rectangular water volume whose walls, floor and lid are fixed colliders.

use rapier3d_f64::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder};
use tursiops_dynamics::{DynamicsError, State};
use tursiops_robot::{Robot, Vec3};

use crate::convert::v3;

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

    pub(crate) fn validate(&self) -> Result<(), DynamicsError> {
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let s = self.size_m[i];
            if !(s.is_finite() && s > 0.0) {
                return Err(DynamicsError::InvalidValue {
                    key: format!("tank size {axis}"),
                    value: tursiops_robot::shown_number(s),
                    reason: "must be finite and positive".into(),
                });
            }
            if !self.centre_m[i].is_finite() {
                return Err(DynamicsError::InvalidValue {
                    key: format!("tank centre {axis}"),
                    value: tursiops_robot::shown_number(self.centre_m[i]),
                    reason: "must be finite".into(),
                });
            }
        }
        Ok(())
    }

    /// Checks that the robot fits around its start point: half a body length of water
    /// between the start point and each side wall (a turning robot sweeps its length in
    /// any horizontal direction), half the body's height to the floor and the lid.
    pub(crate) fn holds(&self, robot: &Robot, start: &State) -> Result<(), DynamicsError> {
        let p = start.position();
        let length = robot.body_length_m();
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let need = if i < 2 {
                0.5 * length
            } else {
                0.5 * robot.body().height_m
            };
            let room = 0.5 * self.size_m[i] - (p[i] - self.centre_m[i]).abs();
            if room < need {
                return Err(DynamicsError::InvalidValue {
                    key: format!("tank size {axis}"),
                    value: format!("{} m", tursiops_robot::shown_number(self.size_m[i])),
                    reason: format!(
                        "the robot ({length:.3} m long, {:.3} m high) does not fit: it needs {need:.3} m of water on each side of its start point along {axis}, and has {room:.3} m",
                        robot.body().height_m
                    ),
                });
            }
        }
        Ok(())
    }

    /// Inserts the walls, floor and lid into `world`, each [`WALL_M`] thick.
    pub(crate) fn add_walls(&self, world: &mut PhysicsWorld) {
        let tank = self;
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
}

/// Wall thickness of the tank colliders, m.
const WALL_M: f64 = 0.5;
