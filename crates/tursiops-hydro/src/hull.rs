//! The hull's manoeuvring forces, as AUV manoeuvring models hold them (Prestero 2001 for
//! REMUS; Fossen 2021, sec. 8.4): one consistent set, each term once.
//!
//! * **Surge drag along the body axis.** The paper's bluff-body drag law (eqs. 31-32,
//!   `C_D = 15.4 Re^-0.4` on the wetted area S) acting on the axial velocity alone:
//!   `X = -1/2 rho C_D(Re_u) S |u| u`. The paper turns it along the velocity, which gives
//!   a streamlined body a sway damping 20-40 times its skin friction; here the side force
//!   is the cross-flow drag's and the lift's. The head's own drag (eqs. 27-28, on S_h)
//!   acts along the head's axis the same way.
//! * **The Munk moment** is not here: it is the dynamics' `v x (M_A v)` (Kirchhoff's
//!   equations with the robot's added mass). Nothing below repeats it: the potential force
//!   of the head acts on the head's offset only.
//! * **Viscous body lift** (Hoerner, *Fluid-Dynamic Lift*, 1985, ch. 19; Prestero 2001,
//!   sec. 4.6): the lift a body of revolution keeps because the flow separates from its
//!   afterbody, `Y = -1/2 rho c_yd d^2 |u| v_cp`, `c_yd` per radian on the squared
//!   diameter d^2 (d from the body's width and height, `sqrt(W H)`), acting at the centre
//!   of pressure `x_cp`, a fraction of the length aft of the nose, `v_cp = v + r x_cp`
//!   (heave alike, `w - q x_cp`).
//! * **Cross-flow drag by strips** on the hull's planform (the robot's `[hull]` stations,
//!   or an elliptic outline of its length, width and height): `dY = -1/2 rho C_cf h(x)
//!   |V_perp| v(x) dx`, `v(x) = v + r x` (Hoerner 1965; Fossen's `crossFlowDrag`), the
//!   heights for sway and the widths for heave. The head is one more element along its
//!   own axis, on its side area `pi/4 L_h H_0` (a half-ellipse nose of length L_h on the
//!   hull's foremost height H_0).
//! * **The head's potential force on its offset only** (Allen and Perkins, NACA Report
//!   1048, 1951, first term): `F = -1/2 rho k (pi H_0^2 / 2) [(a.V_h) V_h,perp(a) -
//!   (x.V_b) V_b,perp(x)]`, with a the head's axis, V_h the head centroid's velocity
//!   through the fluid, V_b the rigid body's velocity at the same point. With the head
//!   straight (a = x, no joint motion) it is exactly zero: the straight forebody's
//!   potential force is the forebody half of the Munk couple, which the dynamics carry.
//! * **The tail stock as a low-aspect-ratio lifting surface** (R. T. Jones, NACA Report
//!   835, 1946): a slender wing's lift depends on its span at the trailing edge alone,
//!   `Y = -(pi/4) rho k h_TE^2 |u| v_ts`, h_TE the stock's height at the fluke root, at
//!   the stock's mid-length `x_ts`, `v_ts = v + r x_ts`. Its sharp upper and lower edges
//!   shed the cross-flow's vortices, so the afterbody keeps the lift potential flow would
//!   cancel there.

use tursiops_fastmath::pow_three_fifths;
use tursiops_robot::{Robot, Vec3};

use crate::force_model::{ForceInput, ForceModel, Wrench};
use crate::quasi_steady::drag_coefficient;

/// Coefficients of the hull's manoeuvring forces (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct HullForces {
    /// Cross-flow drag coefficient of the body strips, C_cf.
    pub cross_flow: f64,
    /// Cross-flow drag coefficient of the head.
    pub head_cross_flow: f64,
    /// Viscous body lift coefficient, per radian on d^2.
    pub body_lift: f64,
    /// The body lift's centre of pressure, as a fraction of the length aft of the nose.
    pub body_lift_centre: f64,
    /// Multiple of the head offset's slender-body potential force (1: the theory).
    pub head_potential: f64,
    /// Multiple of the tail stock's slender-wing lift (1: Jones's theory).
    pub tail_stock_lift: f64,
    /// Multiple of eq. 32's drag law along the body axis (and eq. 28's along the head's).
    pub surge_drag_scale: f64,
    /// Number of body strips.
    pub strips: usize,
    pub(crate) prepared: Option<Prepared>,
}

/// One robot's geometry, folded by [`HullForces::prepare`].
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Prepared {
    robot: u64,
    geometry: Geometry,
}

/// Everything the evaluation reads of a robot.
#[derive(Clone, Debug, PartialEq)]
struct Geometry {
    /// Strips `(x, h dx, b dx)`.
    strips: Vec<[f64; 3]>,
    /// Factor of `|u|^0.6 u` in the body's surge drag.
    surge: f64,
    /// Factor of `|V_a|^0.6 V_a` in the head's axial drag.
    head_axial: f64,
    /// The head's side area, m^2.
    head_side_area: f64,
    /// The head's base height H_0, m.
    head_base_height: f64,
    /// d^2 of the body lift, m^2.
    lift_d2: f64,
    /// The nose's x, m (the body lift's centre of pressure is measured from it).
    nose_x: f64,
    /// The tail stock's `(x, h_TE^2)`, if any.
    tail_stock: Option<(f64, f64)>,
}

impl Default for HullForces {
    fn default() -> Self {
        HullForces {
            cross_flow: 0.72,
            head_cross_flow: 0.72,
            body_lift: 0.7,
            body_lift_centre: 0.7,
            head_potential: 1.0,
            tail_stock_lift: 1.0,
            surge_drag_scale: 1.0,
            strips: 20,
            prepared: None,
        }
    }
}

impl Geometry {
    fn of(robot: &Robot, strips: usize) -> Geometry {
        let fluid = robot.fluid();
        let (rho, nu) = (fluid.density_kg_m3, fluid.kinematic_viscosity_m2_s);
        let body = robot.body();
        let n = strips.max(1);
        let hull = robot.hull();
        let (x0, x1, nose) = match hull {
            Some(h) => {
                let (a, b) = h.extent_m();
                (a, b, h.nose_x_m)
            }
            None => (
                -body.length_m / 2.0,
                body.length_m / 2.0,
                body.length_m / 2.0,
            ),
        };
        let dx = (x1 - x0) / n as f64;
        let strips = (0..n)
            .map(|k| {
                let x = x0 + (k as f64 + 0.5) * dx;
                let (w, h) = match hull {
                    Some(hull) => hull.section(x),
                    None => {
                        let r = (1.0 - (2.0 * x / body.length_m).powi(2)).max(0.0).sqrt();
                        (body.width_m * r, body.height_m * r)
                    }
                };
                [x, h * dx, w * dx]
            })
            .collect();
        let head_base_height = match hull.and_then(|h| h.stations.last()) {
            Some(front) => front[2],
            None => body.height_m,
        };
        let (head_axial, head_side_area) = match robot.head() {
            Some(head) => (
                drag_coefficient(rho, head.area_m2, head.reynolds_length_m, nu, 1.0),
                std::f64::consts::FRAC_PI_4 * head.reynolds_length_m * head_base_height,
            ),
            None => (0.0, 0.0),
        };
        Geometry {
            strips,
            surge: drag_coefficient(rho, body.wetted_area_m2, body.length_m, nu, 1.0),
            head_axial,
            head_side_area,
            head_base_height,
            lift_d2: body.width_m * body.height_m,
            nose_x: nose,
            tail_stock: hull.and_then(|h| h.tail_stock).map(|t| {
                (
                    t.trailing_edge_x_m + 0.5 * t.length_m,
                    t.height_m * t.height_m,
                )
            }),
        }
    }
}

impl HullForces {
    /// Folds `robot`'s planform, areas and drag-law constants into the model, so that
    /// evaluation does no geometry; another robot is still evaluated right (its geometry
    /// computed per evaluation).
    pub fn prepare(&mut self, robot: &Robot) {
        self.prepared = Some(Prepared {
            robot: robot.id(),
            geometry: Geometry::of(robot, self.strips),
        });
    }

    #[inline]
    fn evaluate(&self, input: &ForceInput<'_>, sink: &mut impl FnMut(&'static str, Wrench)) {
        let robot = input.robot;
        let computed;
        let g = match &self.prepared {
            Some(p) if p.robot == robot.id() => &p.geometry,
            _ => {
                computed = Geometry::of(robot, self.strips);
                &computed
            }
        };
        let rho = robot.fluid().density_kg_m3;
        let body = input.body;
        let (v, w) = (body.linear_velocity_m_s, body.angular_velocity_rad_s);
        let u_abs = v.x.abs();

        // Surge drag along the body axis, eq. 32's law on the axial velocity.
        let surge = -self.surge_drag_scale * g.surge * pow_three_fifths(u_abs) * v.x;

        // Cross-flow drag by strips: strip k at (x, 0, 0) moves at (u, v + r x, w - q x);
        // its moment (x, 0, 0) x f = (0, -x f_z, x f_y).
        let k_cross = -0.5 * rho * self.cross_flow;
        let (mut fy, mut fz, mut my, mut mz) = (0.0, 0.0, 0.0, 0.0);
        if k_cross != 0.0 {
            let planar = v.z == 0.0 && w.y == 0.0;
            for &[x, h_dx, b_dx] in &g.strips {
                let vy = v.y + w.z * x;
                if planar {
                    let f_y = k_cross * h_dx * vy.abs() * vy;
                    fy += f_y;
                    mz += x * f_y;
                } else {
                    let vz = v.z - w.y * x;
                    let perp = (vy * vy + vz * vz).sqrt();
                    let f_y = k_cross * h_dx * perp * vy;
                    let f_z = k_cross * b_dx * perp * vz;
                    fy += f_y;
                    fz += f_z;
                    my -= x * f_z;
                    mz += x * f_y;
                }
            }
        }
        sink(
            "hull_surge_drag",
            Wrench {
                force: Vec3::new(surge, 0.0, 0.0),
                torque: Vec3::zeros(),
            },
        );
        sink(
            "hull_cross_flow",
            Wrench {
                force: Vec3::new(0.0, fy, fz),
                torque: Vec3::new(0.0, my, mz),
            },
        );

        // Viscous body lift at its centre of pressure.
        let x_cp = g.nose_x - self.body_lift_centre * robot.body().length_m;
        let k_lift = -0.5 * rho * self.body_lift * g.lift_d2 * u_abs;
        let lift = Vec3::new(
            0.0,
            k_lift * (v.y + w.z * x_cp),
            k_lift * (v.z - w.y * x_cp),
        );
        sink(
            "hull_lift",
            Wrench::at_point(lift, Vec3::new(x_cp, 0.0, 0.0)),
        );

        // The tail stock's slender-wing lift (sway only: it stands vertically).
        if let Some((x_ts, h2)) = g.tail_stock {
            let f = -std::f64::consts::FRAC_PI_4
                * rho
                * self.tail_stock_lift
                * h2
                * u_abs
                * (v.y + w.z * x_ts);
            sink(
                "tail_stock_lift",
                Wrench::at_point(Vec3::new(0.0, f, 0.0), Vec3::new(x_ts, 0.0, 0.0)),
            );
        }

        // The head: axial drag, cross-flow drag and the potential force of its offset.
        if let Some(k) = input.kinematics.head.as_ref() {
            let r = k.position_m;
            let rigid = v + w.cross(&r);
            let v_h = rigid + k.velocity_m_s;
            let a = k.normal; // the head link's x axis
            let v_a = a.dot(&v_h);
            let perp = v_h - a * v_a;
            let drag = a
                * (-self.surge_drag_scale * g.head_axial * pow_three_fifths(v_a.abs()) * v_a)
                + perp * (-0.5 * rho * self.head_cross_flow * g.head_side_area * perp.norm());
            sink("head_drag", Wrench::at_point(drag, r));
            // (x.V_b) V_b,perp(x) is (u_b, 0, 0)-free: (0, u_b v_b, u_b w_b).
            let offset = perp * v_a - Vec3::new(0.0, rigid.x * rigid.y, rigid.x * rigid.z);
            let h0 = g.head_base_height;
            let potential =
                offset * (-0.5 * rho * self.head_potential * std::f64::consts::FRAC_PI_2 * h0 * h0);
            sink("head_offset_potential", Wrench::at_point(potential, r));
        }
    }
}

impl ForceModel for HullForces {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let mut total = Wrench::zero();
        self.evaluate(input, &mut |_, w| total += w);
        total
    }

    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        self.evaluate(input, &mut |name, w| sink(name, w));
    }

    fn name(&self) -> &str {
        "hull"
    }
}
