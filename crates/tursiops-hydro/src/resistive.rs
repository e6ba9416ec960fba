//! Taylor's resistive theory (G. I. Taylor, "Analysis of the swimming of long and narrow
//! animals", Proc. R. Soc. A 214, 1952): every element feels a quadratic drag, resolved
//! into a normal and a tangential part with their own coefficients,
//! `F = -1/2 rho [C_N |V_n| V_n A_n + C_T |V_t| V_t A_t]`.
//!
//! * Fins: flat plates, `V_n = (V.n) n`, `V_t = V - V_n`, both on the planform area.
//! * Body: `strips` slices along x over the body length with an elliptic outline of the
//!   robot's width W and height H; slice k at x_k moves at `v + omega x (x_k, 0, 0)`; the
//!   cross-flow `V_perp = (0, V_y, V_z)` gives `-1/2 rho C_cf |V_perp| (h_k V_y, b_k V_z) dx`
//!   (the cross-flow principle), the axial flow friction `-1/2 rho C_f P_k |V_x| V_x dx`
//!   with the perimeters P_k scaled so that they add up to the wetted area S.
//! * Head: a slender segment along its own axis a (it yaws with the head): cross-flow drag
//!   on its side area (head length x body height), friction on S_h along a.

use tursiops_robot::{SurfaceRole, Vec3};

use crate::model::{ForceInput, ForceModel, Wrench};

/// Coefficients of the resistive model.
#[derive(Clone, Debug, PartialEq)]
pub struct Resistive {
    /// Normal drag coefficient of a fin (flat plate broadside: 1.28, Hoerner 1965).
    pub fin_normal: f64,
    /// Tangential (friction) coefficient of a fin.
    pub fin_tangential: f64,
    /// Cross-flow drag coefficient of the body (circular cylinder, subcritical Re: ~1.2).
    pub body_cross_flow: f64,
    /// Axial friction coefficient of the body on its wetted area.
    pub body_axial: f64,
    /// Number of body strips.
    pub strips: usize,
    /// Whether the caudal fin gets resistive forces (off when a reactive model owns it).
    pub include_caudal: bool,
    /// Whether the head gets resistive forces.
    pub include_head: bool,
    /// Cross-flow drag coefficient of the head (its side area meets the flow when it is
    /// yawed: the yawed head's larger frontal area).
    pub head_cross_flow: f64,
    /// Strip geometry `(x, h dx, b dx, P dx)` precomputed by [`Resistive::prepare`] for
    /// one robot; computed on the fly when empty.
    pub strip_geometry: Vec<[f64; 4]>,
}

impl Default for Resistive {
    fn default() -> Self {
        Resistive {
            fin_normal: 1.28,
            fin_tangential: 0.02,
            body_cross_flow: 1.2,
            body_axial: 0.004,
            strips: 20,
            include_caudal: true,
            include_head: true,
            head_cross_flow: 1.2,
            strip_geometry: Vec::new(),
        }
    }
}

/// The body strips of `body`: `(x, h dx, b dx, P dx)` with the perimeters scaled so that
/// they add up to the wetted area.
fn strips(body: &tursiops_robot::BodyData, n: usize) -> Vec<[f64; 4]> {
    let n = n.max(1);
    let dx = body.length_m / n as f64;
    // Perimeter of an ellipse (Ramanujan's first approximation).
    let perimeter = |w: f64, h: f64| {
        let (a, c) = (w / 2.0, h / 2.0);
        std::f64::consts::PI * (3.0 * (a + c) - ((3.0 * a + c) * (a + 3.0 * c)).sqrt())
    };
    let raw: Vec<[f64; 4]> = (0..n)
        .map(|k| {
            let x = -body.length_m / 2.0 + (k as f64 + 0.5) * dx;
            let r = (1.0 - (2.0 * x / body.length_m).powi(2)).max(0.0).sqrt();
            let (w, h) = (body.width_m * r, body.height_m * r);
            [x, h * dx, w * dx, perimeter(w, h) * dx]
        })
        .collect();
    let total: f64 = raw.iter().map(|s| s[3]).sum();
    let scale = if total > 0.0 {
        body.wetted_area_m2 / total
    } else {
        0.0
    };
    raw.into_iter()
        .map(|[x, h, w, p]| [x, h, w, p * scale])
        .collect()
}

impl Resistive {
    /// Precomputes the body strips for `robot`, so that evaluation does no geometry.
    pub fn prepare(&mut self, robot: &tursiops_robot::Robot) {
        self.strip_geometry = strips(&robot.body, self.strips);
    }
}

#[inline]
fn quad(c: f64, area: f64, rho: f64, v: Vec3) -> Vec3 {
    -0.5 * rho * c * area * v.norm() * v
}

impl Resistive {
    #[inline]
    fn evaluate(&self, input: &ForceInput<'_>, sink: &mut impl FnMut(&'static str, Wrench)) {
        let robot = input.robot;
        let rho = robot.fluid.density_kg_m3;
        let body = input.body;
        // Fins with both coefficients zero (a model that keeps the resistive theory for
        // the head or body only) contribute nothing: skip them.
        let fins: &[_] = if self.fin_normal != 0.0 || self.fin_tangential != 0.0 {
            &robot.surfaces
        } else {
            &[]
        };
        for (surface, k) in fins.iter().zip(&input.kinematics.surfaces) {
            if surface.role == SurfaceRole::Caudal && !self.include_caudal {
                continue;
            }
            let v = body.point_velocity(&k.position_m, &k.velocity_m_s);
            let vn = k.normal * k.normal.dot(&v);
            let vt = v - vn;
            let f = quad(self.fin_normal, surface.area_m2, rho, vn)
                + quad(self.fin_tangential, surface.area_m2, rho, vt);
            let name = match (surface.role, surface.side) {
                (SurfaceRole::Caudal, _) => "caudal_resistive",
                (SurfaceRole::Pectoral, Some(tursiops_robot::Side::Left)) => {
                    "pectoral_left_resistive"
                }
                (SurfaceRole::Pectoral, Some(tursiops_robot::Side::Right)) => {
                    "pectoral_right_resistive"
                }
                (SurfaceRole::Pectoral, None) => "pectoral_resistive",
                (SurfaceRole::Dorsal, _) => "dorsal_resistive",
            };
            sink(name, Wrench::at_point(f, k.position_m));
        }
        if self.include_head
            && let (Some(head), Some(k)) = (robot.head.as_ref(), input.kinematics.head.as_ref())
        {
            let v = body.point_velocity(&k.position_m, &k.velocity_m_s);
            let axis = k.normal; // the head link's x axis
            let va = axis * axis.dot(&v);
            let side_area = head.reynolds_length_m * robot.body.height_m;
            let f = quad(self.head_cross_flow, side_area, rho, v - va)
                + quad(self.body_axial, head.area_m2, rho, va);
            sink("head_resistive", Wrench::at_point(f, k.position_m));
        }
        if self.body_cross_flow == 0.0 && self.body_axial == 0.0 {
            return;
        }
        let computed;
        let geometry: &[[f64; 4]] = if self.strip_geometry.is_empty() {
            computed = strips(&robot.body, self.strips);
            &computed
        } else {
            &self.strip_geometry
        };
        let mut w_body = Wrench::zero();
        for &[x, h_dx, b_dx, p_dx] in geometry {
            let r = Vec3::new(x, 0.0, 0.0);
            let v = body.point_velocity(&r, &Vec3::zeros());
            let perp = v.y.hypot(v.z);
            let f = Vec3::new(
                -0.5 * rho * self.body_axial * p_dx * v.x.abs() * v.x,
                -0.5 * rho * self.body_cross_flow * h_dx * perp * v.y,
                -0.5 * rho * self.body_cross_flow * b_dx * perp * v.z,
            );
            w_body += Wrench::at_point(f, r);
        }
        sink("body_resistive", w_body);
    }
}

impl ForceModel for Resistive {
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
        "resistive"
    }
}
