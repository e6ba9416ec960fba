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
//!   on its side area (head length x body height), friction on S_h along a, and optionally
//!   the potential (slender-body) normal force of an inclined body, the first term of
//!   Allen and Perkins's model (H. J. Allen and E. W. Perkins, "A study of effects of
//!   viscosity on flow over slender inclined bodies of revolution", NACA Report 1048,
//!   1951), whose second term is the cross-flow drag above:
//!   `F = -1/2 rho k (pi H^2 / 2) (a.V) V_perp`, of magnitude
//!   `1/2 rho |V|^2 (pi H^2 / 2) sin(alpha) cos(alpha)` with H the body height (the
//!   lateral added mass `rho pi H^2 / 4` of the head's base section, twice), normal to
//!   the head's axis, reversing with the axial flow.

use tursiops_robot::{SurfaceRole, Vec3};

use crate::force_model::{ForceInput, ForceModel, Wrench};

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
    /// Multiple of the slender-body (potential) normal force of the inclined head
    /// (Allen and Perkins 1951): 0 leaves it out (Taylor's theory), 1 is the theory.
    pub head_potential: f64,
    /// Strip geometry `(x, h dx, b dx, P dx)` precomputed by [`Resistive::prepare`] for
    /// one robot; computed on the fly when empty.
    pub strip_geometry: Vec<[f64; 4]>,
    /// Prefix sums over the strips, `(x_k, sum_{j<k} h_j dx x_j^m for m = 0..3,
    /// sum_{j<k} P_j dx)`, one row
    /// more than the strips, precomputed by [`Resistive::prepare`] with `strip_geometry`:
    /// they let planar motion sum the cross-flow in closed form. Empty: the strips are
    /// summed one by one.
    pub strip_moments: Vec<[f64; 6]>,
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
            head_potential: 0.0,
            strip_geometry: Vec::new(),
            strip_moments: Vec::new(),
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
        self.strip_geometry = strips(robot.body(), self.strips);
        let mut row = [0.0; 6];
        self.strip_moments = Vec::with_capacity(self.strip_geometry.len() + 1);
        for &[x, h_dx, _, p_dx] in &self.strip_geometry {
            row[0] = x;
            self.strip_moments.push(row);
            row[1] += h_dx;
            row[2] += h_dx * x;
            row[3] += h_dx * x * x;
            row[4] += h_dx * x * x * x;
            row[5] += p_dx;
        }
        row[0] = f64::INFINITY;
        self.strip_moments.push(row);
    }

    /// The body's sway force and yaw moment in planar motion (no heave, no pitch rate):
    /// the strips' `sum_k K h_k |v_k| v_k` and `sum_k K h_k x_k |v_k| v_k` with
    /// `v_k = a + b x_k`, in closed form. `v_k` keeps one sign on either side of
    /// `x_0 = -a/b`, so each side is `+-(a^2 S_0 + 2ab S_1 + b^2 S_2)` (and
    /// `a^2 S_1 + 2ab S_2 + b^2 S_3` for the moment) over the prefix sums `S_m` of
    /// `h_k x_k^m`: the same sum as the strip loop's, in a dozen operations instead of
    /// twenty strips.
    #[inline]
    fn planar_cross_flow(&self, k: f64, a: f64, b: f64) -> (f64, f64) {
        let m = &self.strip_moments;
        let n = m.len() - 1;
        // The strips with v_k < 0 come first when b > 0, last when b < 0; at b = 0 all
        // have the sign of a.
        let split = if b == 0.0 {
            if a < 0.0 { n } else { 0 }
        } else {
            let x0 = -a / b;
            split_index(m, n, x0)
        };
        let (mid, total) = (&m[split], &m[n]);
        let sums = |from: &[f64; 6], to: &[f64; 6]| {
            let s = [
                to[1] - from[1],
                to[2] - from[2],
                to[3] - from[3],
                to[4] - from[4],
            ];
            (
                a * a * s[0] + 2.0 * a * b * s[1] + b * b * s[2],
                a * a * s[1] + 2.0 * a * b * s[2] + b * b * s[3],
            )
        };
        let (f_lo, m_lo) = sums(&m[0], mid);
        let (f_hi, m_hi) = sums(mid, total);
        // Below the split v_k < 0 and above it v_k >= 0 when b >= 0; the reverse when b < 0.
        let below = if b < 0.0 { k } else { -k };
        (below * (f_lo - f_hi), below * (m_lo - m_hi))
    }
}

/// The number of strips with `x_k < x0`, `m[..n].partition_point(|row| row[0] < x0)`:
/// guessed from the spacing of the first two strips (the strips of [`Resistive::prepare`]
/// are evenly spaced) and checked against the rows on either side, so that the answer is
/// the binary search's exactly; the search runs only when the check fails (strips set by
/// hand, unevenly). About 45 instructions per evaluation against the search's 73
/// (callgrind, standard case).
#[inline]
fn split_index(m: &[[f64; 6]], n: usize, x0: f64) -> usize {
    let first = m[0][0];
    let dx = m[1.min(n)][0] - first;
    // In [0, n], NaN to 0 (`max` drops it); integers through i64, which convert in one
    // instruction where usize does not.
    let t = ((x0 - first) / dx).max(0.0).min(n as i64 as f64);
    let k = t as i64;
    // The least integer >= t, in 0..=n.
    let guess = (k + i64::from((k as f64) < t)) as usize;
    // The search's predicate, for the check and the fallback alike.
    let below = |row: &[f64; 6]| row[0] < x0;
    if (guess == 0 || below(&m[guess - 1])) && (guess == n || !below(&m[guess])) {
        guess
    } else {
        m[..n].partition_point(below)
    }
}

/// `-1/2 rho C A |v| v` for `v = v_along axis` along a unit `axis`: `|v| v` is
/// `v_along |v_along| axis`, no square root.
#[inline]
fn quad_along(c: f64, area: f64, rho: f64, axis: Vec3, v_along: f64) -> Vec3 {
    axis * (-0.5 * rho * c * area * v_along * v_along.abs())
}

#[inline]
fn quad(c: f64, area: f64, rho: f64, v: Vec3) -> Vec3 {
    // A zero coefficient (the default model's axial friction, say) costs no square root.
    if c == 0.0 {
        return Vec3::zeros();
    }
    -0.5 * rho * c * area * v.norm() * v
}

impl Resistive {
    #[inline]
    fn evaluate(&self, input: &ForceInput<'_>, sink: &mut impl FnMut(&'static str, Wrench)) {
        let robot = input.robot;
        let rho = robot.fluid().density_kg_m3;
        let body = input.body;
        // Fins with both coefficients zero (a model that keeps the resistive theory for
        // the head or body only) contribute nothing: skip them.
        let fins: &[_] = if self.fin_normal != 0.0 || self.fin_tangential != 0.0 {
            robot.surfaces()
        } else {
            &[]
        };
        for (surface, k) in fins.iter().zip(&input.kinematics.surfaces) {
            if surface.role == SurfaceRole::Caudal && !self.include_caudal {
                continue;
            }
            let v = body.point_velocity(&k.position_m, &k.velocity_m_s);
            // Normal part, along the unit normal.
            let v_n = k.normal.dot(&v);
            let mut f = quad_along(self.fin_normal, surface.area_m2, rho, k.normal, v_n);
            if self.fin_tangential != 0.0 {
                f += quad(
                    self.fin_tangential,
                    surface.area_m2,
                    rho,
                    v - k.normal * v_n,
                );
            }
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
            && let (Some(head), Some(k)) = (robot.head(), input.kinematics.head.as_ref())
        {
            let v = body.point_velocity(&k.position_m, &k.velocity_m_s);
            let axis = k.normal; // the head link's x axis
            let v_axial = axis.dot(&v);
            let v_perp = v - axis * v_axial;
            let side_area = head.reynolds_length_m * robot.body().height_m;
            let h = robot.body().height_m;
            let mut f = quad(self.head_cross_flow, side_area, rho, v_perp)
                + quad_along(self.body_axial, head.area_m2, rho, axis, v_axial);
            // Allen and Perkins's potential term: twice the base section's lateral
            // apparent area pi H^2 / 4, times (a.V) V_perp. Off (Taylor's theory alone,
            // the default) it costs nothing.
            if self.head_potential != 0.0 {
                f += v_perp
                    * (-0.5
                        * rho
                        * self.head_potential
                        * std::f64::consts::FRAC_PI_2
                        * h
                        * h
                        * v_axial);
            }
            sink("head_resistive", Wrench::at_point(f, k.position_m));
        }
        if self.body_cross_flow == 0.0 && self.body_axial == 0.0 {
            return;
        }
        let computed;
        let geometry: &[[f64; 4]] = if self.strip_geometry.is_empty() {
            computed = strips(robot.body(), self.strips);
            &computed
        } else {
            &self.strip_geometry
        };
        // A strip at (x, 0, 0) moves at v + omega x (x, 0, 0) = (v_x, v_y + omega_z x,
        // v_z - omega_y x); its moment (x, 0, 0) x f = (0, -x f_z, x f_y). Written out in
        // scalars: this loop runs 20 times per force evaluation.
        let (v0, w) = (body.linear_velocity_m_s, body.angular_velocity_rad_s);
        let (k_axial, k_cross) = (
            -0.5 * rho * self.body_axial,
            -0.5 * rho * self.body_cross_flow,
        );
        let (mut fx, mut fy, mut fz, mut my, mut mz) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let planar = v0.z == 0.0 && w.y == 0.0 && self.strip_moments.len() == geometry.len() + 1;
        if planar {
            (fy, mz) = self.planar_cross_flow(k_cross, v0.y, w.z);
            fx = k_axial * self.strip_moments[geometry.len()][5];
        } else {
            for &[x, h_dx, b_dx, p_dx] in geometry {
                let vy = v0.y + w.z * x;
                let vz = v0.z - w.y * x;
                // sqrt rather than hypot: the components are velocities, far from overflow.
                let perp = (vy * vy + vz * vz).sqrt();
                let f_y = k_cross * h_dx * perp * vy;
                let f_z = k_cross * b_dx * perp * vz;
                fx += k_axial * p_dx;
                fy += f_y;
                fz += f_z;
                my -= x * f_z;
                mz += x * f_y;
            }
        }
        // The axial friction is the same on every strip: sum_k P_k dx |v_x| v_x.
        let w_body = Wrench {
            force: Vec3::new(fx * v0.x.abs() * v0.x, fy, fz),
            torque: Vec3::new(0.0, my, mz),
        };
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

    /// Resistive theory keeps a fin's drag and leaves out its added-mass (reactive) force.
    /// For a fin of chord c beating with trailing-edge excursion A (amplitude A/2), the
    /// ratio of the two terms of Morison's equation, inertia `rho (pi c^2 / 4) omega^2
    /// A/2` over drag `1/2 rho C_D c (omega A/2)^2`, is `pi c / (C_D A)` (J. R. Morison et
    /// al., Petroleum Trans. AIME 189, 1950; its Keulegan-Carpenter number `pi A / c`): the
    /// theory fails where it exceeds 1.
    fn validity(
        &self,
        _robot: &tursiops_robot::Robot,
        flow: &crate::validity::FlowConditions,
        note: &mut dyn FnMut(String),
    ) {
        use crate::validity::shown;
        if self.fin_normal <= 0.0 {
            return;
        }
        let fins = [
            ("caudal", flow.caudal.filter(|_| self.include_caudal)),
            ("pectoral", flow.pectoral),
        ];
        for (fin, f) in fins {
            let Some(f) = f else { continue };
            let ratio = std::f64::consts::PI * f.chord_m / (self.fin_normal * f.excursion_m);
            if ratio > 1.0 {
                note(format!(
                    "resistive: the {fin} fin's added-mass force, which the theory leaves out, is {} times its drag (pi c / (C_D A) with chord {} m, excursion {} m, C_D {}; Keulegan-Carpenter number {})",
                    shown(ratio),
                    shown(f.chord_m),
                    shown(f.excursion_m),
                    shown(self.fin_normal),
                    shown(std::f64::consts::PI * f.excursion_m / f.chord_m)
                ));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows `(x_k, ..)` for the strips at `xs`, with the closing row at infinity.
    fn rows(xs: &[f64]) -> Vec<[f64; 6]> {
        let mut m: Vec<[f64; 6]> = xs.iter().map(|&x| [x, 0.0, 0.0, 0.0, 0.0, 0.0]).collect();
        m.push([f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0]);
        m
    }

    /// The guessed split is the binary search's, on the prepared (even) strips of the
    /// dolphin, on uneven strips, on one strip, at the strip centres exactly, next to
    /// them, beyond both ends, and at infinities and NaN.
    #[test]
    fn split_index_is_the_binary_search() {
        let robot = tursiops_robot::Robot::dolphin().expect("embedded dolphin");
        let mut r = Resistive::default();
        r.prepare(&robot);
        let even = r.strip_moments.clone();
        let uneven = rows(&[-0.5, -0.49, -0.2, 0.0, 0.01, 0.3, 0.45]);
        let single = rows(&[0.1]);
        for m in [&even, &uneven, &single] {
            let n = m.len() - 1;
            let mut probes = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -10.0, 10.0, 0.0];
            for row in &m[..n] {
                let x = row[0];
                probes.extend([
                    x,
                    f64::from_bits(x.to_bits() + 1),
                    f64::from_bits(x.to_bits().wrapping_sub(1)),
                    x + 1e-3,
                    x - 1e-3,
                ]);
            }
            for x0 in probes {
                let want = m[..n].partition_point(|row| row[0] < x0);
                assert_eq!(split_index(m, n, x0), want, "x0 = {x0:e}, {n} strips");
            }
        }
    }
}
