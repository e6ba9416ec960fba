//! The manoeuvring forces of a streamlined vehicle as Fossen models an AUV (Fossen,
//! *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed. 2021, sec. 8.4.2;
//! the REMUS 100 of Allen et al. 2000, in Fossen's Python Vehicle Simulator,
//! `vehicles/remus100.py` and `lib/gnc.py`): linear damping from time constants, the hull's
//! lift and drag against the angle of attack, cross-flow drag by strips, control-surface
//! forces and a propeller. Each works on any robot that gives the geometry it reads; the
//! hull forces act about the centre of buoyancy (Fossen's `CO`), at that point's velocity,
//! and every wrench is returned about the body origin (the centre of mass). The equations,
//! their sources and their tests are in docs/MODEL.md, "A streamlined vehicle".
//!
//! Fossen writes them in NED axes (`y` to starboard, `z` down); the body frame here is
//! REP-103 (`y` to port, `z` up), a half turn about `x`. Every law below is written with
//! vectors (or is odd in `y` and `z` together), so it reads the same in both frames.

use tursiops_robot::{Robot, Vec3};

use crate::force_model::{ForceInput, ForceModel, Wrench};

/// The velocity through still water of the body point `c`: `v + omega x c`.
#[inline]
fn velocity_at(input: &ForceInput<'_>, c: &Vec3) -> Vec3 {
    input.body.point_velocity(c, &Vec3::zeros())
}

/// Linear damping given as time constants and damping ratios (Fossen 2021, sec. 8.4.2,
/// `remus100.py`): `D = diag(M11/T_surge, M22/T_sway, M33/T_heave,
/// 2 zeta_roll w_roll M44, 2 zeta_pitch w_pitch M55, M66/T_yaw)` about the centre of
/// buoyancy, with `M` the generalised mass matrix there and `w = sqrt(W BG / M_ii)` the
/// roll and pitch natural frequencies of the metacentric height `BG`; the surge and sway
/// terms fade as `exp(-k U)` with the speed `U`, where quadratic drag and lift take over.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearDamping {
    /// The diagonal of `D` at rest, `[N s/m x3, N m s x3]`.
    pub diagonal: [f64; 6],
    /// The fade rate `k`, s/m.
    pub fade_s_m: f64,
    /// Where it acts: the centre of buoyancy, body frame, m.
    pub centre_m: Vec3,
}

/// The time constants and damping ratios of [`LinearDamping`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampingTimes {
    /// Surge, sway and heave time constants, s.
    pub translation_s: [f64; 3],
    /// Roll and pitch damping ratios.
    pub roll_pitch_ratio: [f64; 2],
    /// Yaw time constant, s.
    pub yaw_s: f64,
    /// The fade rate of the surge and sway terms, s/m.
    pub fade_s_m: f64,
}

impl LinearDamping {
    /// The damping of `robot` from its mass matrix about its centre of buoyancy. `None`
    /// when a roll or pitch ratio is positive but the centre of buoyancy is not above the
    /// centre of mass (no restoring moment, so no natural frequency).
    #[must_use]
    pub fn for_robot(robot: &Robot, times: DampingTimes) -> Option<LinearDamping> {
        let c = robot.body().centre_of_buoyancy_m;
        let m = robot.mass_matrix_about(&c);
        let weight = robot.rigid_body().mass_kg * robot.fluid().gravity_m_s2;
        let bg = c.z;
        let mut d = [0.0; 6];
        for (i, t) in times.translation_s.iter().enumerate() {
            d[i] = m[(i, i)] / t;
        }
        for (k, zeta) in times.roll_pitch_ratio.iter().enumerate() {
            let i = 3 + k;
            if *zeta > 0.0 {
                if bg <= 0.0 {
                    return None;
                }
                let w = (weight * bg / m[(i, i)]).sqrt();
                d[i] = 2.0 * zeta * w * m[(i, i)];
            }
        }
        d[5] = m[(5, 5)] / times.yaw_s;
        Some(LinearDamping {
            diagonal: d,
            fade_s_m: times.fade_s_m,
            centre_m: c,
        })
    }
}

impl ForceModel for LinearDamping {
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let c = &self.centre_m;
        let v = velocity_at(input, c);
        let w = input.body.angular_velocity_rad_s;
        let d = &self.diagonal;
        let fade = (-self.fade_s_m * v.norm()).exp();
        let force = -Vec3::new(d[0] * fade * v.x, d[1] * fade * v.y, d[2] * v.z);
        let moment = -Vec3::new(d[3] * w.x, d[4] * w.y, d[5] * w.z);
        Wrench {
            force,
            torque: moment + c.cross(&force),
        }
    }

    fn name(&self) -> &str {
        "linear-damping"
    }
}

/// The hull's lift and drag against the angle of attack in its vertical plane, as a
/// wing of span `b` and area `S` (Beard and McLain, *Small Unmanned Aircraft*, 2012, as
/// Fossen's `forceLiftDrag` takes it): `alpha = atan2(w, u)`,
/// `C_L = C_L_alpha alpha` with `C_L_alpha = pi A / (1 + sqrt(1 + (A/2)^2))`,
/// `A = b^2 / S`, `C_D = C_D0 + C_L^2 / (pi e A)`, lift and drag `rho U^2 S C / 2` turned
/// from flow to body axes by `alpha`, at the centre of buoyancy.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyLiftDrag {
    /// Span `b` (the hull's width), m.
    pub span_m: f64,
    /// Area `S`, m^2.
    pub area_m2: f64,
    /// Parasitic drag coefficient `C_D0` on `S`.
    pub parasitic_drag: f64,
    /// Oswald efficiency `e`.
    pub oswald_efficiency: f64,
    /// Where it acts: the centre of buoyancy, body frame, m.
    pub centre_m: Vec3,
}

impl BodyLiftDrag {
    /// The hull of `robot` with `S` a fraction of its length times its width and the
    /// drag coefficient `C_d` given on the frontal disc `pi d^2 / 4`
    /// (`C_D0 = C_d pi d^2 / 4 / S`, as `remus100.py` sets it).
    #[must_use]
    pub fn for_robot(
        robot: &Robot,
        planform_fraction: f64,
        frontal_drag_coefficient: f64,
        oswald_efficiency: f64,
    ) -> BodyLiftDrag {
        let body = robot.body();
        let d = body.width_m;
        let s = planform_fraction * body.length_m * d;
        BodyLiftDrag {
            span_m: d,
            area_m2: s,
            parasitic_drag: frontal_drag_coefficient * std::f64::consts::PI * d * d / 4.0 / s,
            oswald_efficiency,
            centre_m: body.centre_of_buoyancy_m,
        }
    }
}

impl ForceModel for BodyLiftDrag {
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let rho = input.robot.fluid().density_kg_m3;
        let v = velocity_at(input, &self.centre_m);
        let alpha = v.z.atan2(v.x);
        let aspect = self.span_m * self.span_m / self.area_m2;
        let slope = std::f64::consts::PI * aspect / (1.0 + (1.0 + 0.25 * aspect * aspect).sqrt());
        let cl = slope * alpha;
        let cd = self.parasitic_drag
            + cl * cl / (std::f64::consts::PI * self.oswald_efficiency * aspect);
        let q = 0.5 * rho * v.norm_squared() * self.area_m2;
        let (drag, lift) = (q * cd, q * cl);
        let (s, c) = alpha.sin_cos();
        let force = Vec3::new(-c * drag + s * lift, 0.0, -s * drag - c * lift);
        Wrench::at_point(force, self.centre_m)
    }

    fn name(&self) -> &str {
        "body-lift-drag"
    }
}

/// Where [`CrossFlowDrag`] puts its strips.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StripRule {
    /// `n` strips of width `L/n` at their midpoints: the integral over the length.
    Midpoint,
    /// `n + 1` strips of width `L/n` at `-L/2, -L/2 + L/n, ..., L/2`, as Fossen's
    /// `crossFlowDrag` sums them (the two ends add half a strip each, so the sum is the
    /// integral over `L (1 + 1/n)`).
    Fossen,
}

/// Cross-flow drag by strips along the hull (Hoerner, *Fluid-Dynamic Drag*, 1965; strip
/// theory as Fossen's `crossFlowDrag`): each strip of height `T` at `x` (from the centre
/// of buoyancy) meets the lateral flow `v + x r` with the two-dimensional coefficient
/// `C_d`: `dY = -rho T C_d |v + x r| (v + x r) dx / 2`, `dN = x dY`.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossFlowDrag {
    /// Hull length `L`, m.
    pub length_m: f64,
    /// Strip height `T`, m.
    pub height_m: f64,
    /// Two-dimensional drag coefficient.
    pub section_drag_coefficient: f64,
    /// Number of strips `n`.
    pub strips: usize,
    /// How the strips are placed.
    pub rule: StripRule,
    /// The hull's centre (the centre of buoyancy), body frame, m.
    pub centre_m: Vec3,
}

impl ForceModel for CrossFlowDrag {
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let rho = input.robot.fluid().density_kg_m3;
        let c = &self.centre_m;
        let v = velocity_at(input, c).y;
        let r = input.body.angular_velocity_rad_s.z;
        let n = self.strips as f64;
        let dx = self.length_m / n;
        let (first, count) = match self.rule {
            StripRule::Midpoint => (-0.5 * self.length_m + 0.5 * dx, self.strips),
            StripRule::Fossen => (-0.5 * self.length_m, self.strips + 1),
        };
        let k = -0.5 * rho * self.height_m * self.section_drag_coefficient * dx;
        let (mut y, mut yaw) = (0.0, 0.0);
        for i in 0..count {
            let x = first + i as f64 * dx;
            let flow = v + x * r;
            let dy = k * flow.abs() * flow;
            y += dy;
            yaw += x * dy;
        }
        let force = Vec3::new(0.0, y, 0.0);
        Wrench {
            force,
            torque: Vec3::new(0.0, 0.0, yaw) + c.cross(&force),
        }
    }

    fn name(&self) -> &str {
        "cross-flow-drag"
    }
}

/// The robot's control surfaces (Fossen 2021, sec. 8.4.2, `remus100.py`): a surface of
/// area `A` and lift slope `C_L_delta` deflected by `delta` (its joint's angle) feels the
/// lift `rho U^2 A C_L_delta delta / 2` along `a x e_x` (`a`, its hinge axis) and the drag
/// `rho U^2 A C_L_delta delta^2 / 2` against `e_x`, at its centre, where `U` is the
/// vehicle's speed through the water (at the centre of buoyancy) in the plane normal to
/// the hinge. The lift is linear in the deflection alone: the flow's own incidence at
/// the surface (the sway and yaw it sees) belongs to the hull's damping, as in Fossen's
/// model, and so does the local speed (docs/MODEL.md measures what it would change).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlSurfaceForces;

impl ForceModel for ControlSurfaceForces {
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let rho = input.robot.fluid().density_kg_m3;
        // Every surface meets the vehicle's speed at the centre of buoyancy.
        let v = velocity_at(input, &input.robot.body().centre_of_buoyancy_m);
        let mut total = Wrench::zero();
        for s in input.robot.control_surfaces() {
            let delta = input.kinematics.joint_motion(s.joint).angle_rad;
            let along = v.dot(&s.hinge_axis);
            let u2 = (v.norm_squared() - along * along).max(0.0);
            let q = 0.5 * rho * u2 * s.area_m2 * s.lift_slope_per_rad;
            let lift_axis = s.hinge_axis.cross(&Vec3::x());
            let norm = lift_axis.norm();
            let lift = if norm > 0.0 {
                lift_axis * (q * delta / norm)
            } else {
                Vec3::zeros()
            };
            let force = lift - Vec3::x() * (q * delta * delta);
            total += Wrench::at_point(force, s.centre_m);
        }
        total
    }

    fn name(&self) -> &str {
        "control-surfaces"
    }
}

/// The robot's propeller (Fossen 2021, sec. 8.4.2, `remus100.py`; Allen et al. 2000):
/// with the shaft rate `n` (rev/s), the diameter `D` and the advance ratio
/// `J = V_a / (n D)` at the advance speed `V_a = (1 - w) U` (`U`, the vehicle's speed
/// through the water at the centre of buoyancy), the thrust
/// `T = rho D^4 K_T(J) |n| n` and torque `Q = rho D^5 K_Q(J) |n| n` with `K_T` and `K_Q`
/// linear in `J` through the file's two points (a Wageningen B-series fit); in reverse
/// (`n < 0`) the bollard values alone. The hull feels `(1 - t) T` along the shaft at the
/// propeller and a share of `Q` about the shaft.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PropellerForces;

impl ForceModel for PropellerForces {
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let Some(p) = input.robot.propeller() else {
            return Wrench::zero();
        };
        let rho = input.robot.fluid().density_kg_m3;
        let n = input.kinematics.joint_motion(p.joint).rate_rad_s / std::f64::consts::TAU;
        let speed = velocity_at(input, &input.robot.body().centre_of_buoyancy_m).norm();
        let va = (1.0 - p.wake_fraction) * speed;
        let d = p.diameter_m;
        let n2 = n.abs() * n;
        // K(J) |n| n = K_0 |n| n + slope (V_a / D) |n| forward (the J of K(J) times n^2),
        // the bollard value alone in reverse.
        let coefficient = |at_rest: f64, at_fit: f64| {
            if n > 0.0 {
                let slope = (at_fit - at_rest) / p.advance_ratio_fit;
                at_rest * n2 + slope * (va / d) * n.abs()
            } else {
                at_rest * n2
            }
        };
        let thrust = rho
            * d.powi(4)
            * coefficient(p.thrust_coefficient_at_rest, p.thrust_coefficient_at_fit);
        let torque = rho
            * d.powi(5)
            * coefficient(p.torque_coefficient_at_rest, p.torque_coefficient_at_fit);
        let force = p.axis * ((1.0 - p.thrust_deduction) * thrust);
        let mut w = Wrench::at_point(force, p.position_m);
        w.torque += p.axis * (p.torque_factor * torque);
        w
    }

    fn name(&self) -> &str {
        "propeller"
    }
}
