//! Waypoint following by line-of-sight guidance.

use super::{Commands, ControlInput, Controller, HeadingController};

/// Where a [`WaypointController`] stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaypointStatus {
    /// Waypoints reached so far (in order).
    pub reached: usize,
    /// Waypoints in the course.
    pub total: usize,
    /// The largest distance from the current leg seen so far, m.
    pub max_cross_track_m: f64,
    /// When the last waypoint was reached, s.
    pub finished_at_s: Option<f64>,
}

/// Follows a course of waypoints in the horizontal plane: each leg runs from the last
/// waypoint reached (the start point for the first) to the next, and the course to steer
/// is given by lookahead-based line-of-sight guidance (Fossen, "Handbook of Marine Craft
/// Hydrodynamics and Motion Control", 2011, sec. 10.3.2): with the leg's direction
/// `alpha` and the signed cross-track error `e`, `chi_d = alpha + atan(-e / Delta)`, so
/// the robot aims at a point `Delta` ahead on the leg. A waypoint is reached inside the
/// acceptance circle around it. The heading is held by a [`HeadingController`] (head
/// offset, with the fins flapping in hard turns); after the last waypoint it holds the
/// last leg's direction.
///
/// ```
/// use tursiops::control::{HeadingGains, WaypointController};
/// use tursiops::Simulation;
/// let sim = Simulation::dolphin()?.duration_s(40.0);
/// let mut control = WaypointController::new(sim.robot(), &[[3.0, 1.0]], 0.3, 1.0, HeadingGains::default())?;
/// sim.run_controlled(&mut control)?;
/// assert_eq!(control.status().reached, 1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct WaypointController {
    waypoints: Vec<[f64; 2]>,
    acceptance_m: f64,
    lookahead_m: f64,
    heading: HeadingController,
    /// Where the current leg starts (the start point until the first tick sets it).
    from: Option<[f64; 2]>,
    status: WaypointStatus,
}

impl WaypointController {
    /// A controller for `robot` through `waypoints` (world x, y, m), reached within
    /// `acceptance_m`, steering at a point `lookahead_m` ahead on each leg.
    ///
    /// # Errors
    /// [`GaitError`](tursiops_gait::GaitError) for an empty course, a waypoint that is
    /// not finite, an acceptance radius or lookahead that is not positive, or a robot the
    /// heading controller cannot drive.
    pub fn new(
        robot: &tursiops_robot::Robot,
        waypoints: &[[f64; 2]],
        acceptance_m: f64,
        lookahead_m: f64,
        gains: super::HeadingGains,
    ) -> Result<WaypointController, tursiops_gait::GaitError> {
        let bad = |key: &str, value: String, reason: &str| tursiops_gait::GaitError::InvalidValue {
            key: key.into(),
            value,
            reason: reason.into(),
        };
        if waypoints.is_empty() {
            return Err(bad("waypoints", "[]".into(), "the course needs a waypoint"));
        }
        if let Some((i, w)) = waypoints
            .iter()
            .enumerate()
            .find(|(_, w)| !(w[0].is_finite() && w[1].is_finite()))
        {
            return Err(bad(
                &format!("waypoints[{i}]"),
                format!("{},{}", w[0], w[1]),
                "must be finite",
            ));
        }
        for (key, v) in [("acceptance_m", acceptance_m), ("lookahead_m", lookahead_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(key, format!("{v}"), "must be finite and positive"));
            }
        }
        Ok(WaypointController {
            waypoints: waypoints.to_vec(),
            acceptance_m,
            lookahead_m,
            heading: HeadingController::new(robot, 0.0, gains)?,
            from: None,
            status: WaypointStatus {
                reached: 0,
                total: waypoints.len(),
                max_cross_track_m: 0.0,
                finished_at_s: None,
            },
        })
    }

    /// Steers with `heading` instead of the default heading controller: its joint names,
    /// gains and fin stroke (see [`HeadingController::with_joints`]); its target is set
    /// by this controller at every tick.
    #[must_use]
    pub fn steered_by(mut self, heading: HeadingController) -> WaypointController {
        self.heading = heading;
        self
    }

    /// Where the course stands.
    #[must_use]
    pub fn status(&self) -> WaypointStatus {
        self.status
    }

    /// Whether every waypoint has been reached.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.status.reached == self.status.total
    }

    /// The course to steer from `p` on the leg `from -> to`, rad, and the cross-track
    /// error (m, positive to the left of the leg).
    fn line_of_sight(&self, p: [f64; 2], from: [f64; 2], to: [f64; 2]) -> (f64, f64) {
        let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
        let alpha = dy.atan2(dx);
        let (s, c) = alpha.sin_cos();
        let e = -(p[0] - from[0]) * s + (p[1] - from[1]) * c;
        (alpha + (-e / self.lookahead_m).atan(), e)
    }
}

impl Controller for WaypointController {
    fn command(&mut self, input: &ControlInput<'_>, commands: &mut Commands) {
        let p = input.position_xy_m();
        let from = *self.from.get_or_insert(p);
        // Every waypoint inside its acceptance circle is passed (several at one tick
        // when they lie close together).
        while let Some(w) = self.waypoints.get(self.status.reached) {
            if (p[0] - w[0]).hypot(p[1] - w[1]) > self.acceptance_m {
                break;
            }
            let start = self.from.unwrap_or(from);
            if start != *w {
                // The leg's direction: what to hold should this be the last waypoint.
                self.heading
                    .set_target_rad((w[1] - start[1]).atan2(w[0] - start[0]));
            }
            self.from = Some(*w);
            self.status.reached += 1;
            if self.is_done() {
                self.status.finished_at_s = Some(input.time_s);
            }
        }
        let from = self.from.unwrap_or(from);
        let k = self.status.reached;
        if let Some(&to) = self.waypoints.get(k) {
            let (chi, e) = self.line_of_sight(p, from, to);
            self.status.max_cross_track_m = self.status.max_cross_track_m.max(e.abs());
            self.heading.set_target_rad(chi);
        }
        // Done: the target stays the last leg's direction.
        self.heading.command(input, commands);
    }

    fn reset(&mut self) {
        self.heading.reset();
        self.from = None;
        self.status = WaypointStatus {
            reached: 0,
            total: self.waypoints.len(),
            max_cross_track_m: 0.0,
            finished_at_s: None,
        };
    }
}
