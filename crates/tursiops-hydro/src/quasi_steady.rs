//! The quasi-steady hydrofoil model of the source paper (Section III.B, eqs. 5-33), with
//! the errata of `docs/MODEL.md` decided. Every fin is a flat plate at its centroid, the
//! head and the body are bluff bodies; forces act at the element centroids and their
//! moments are `r x F` about the centre of mass (eqs. 17, 26, 29).

use tursiops_fastmath::{exp_non_positive, pow_three_fifths};
use tursiops_robot::{ElementKinematics, Robot, Side, Surface, SurfaceRole, Vec3};

use crate::force_model::{BodyState, FinMotion, ForceInput, ForceModel, Wrench};

/// How a fin's pressure force depends on its angle of attack.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LiftLaw {
    /// A plate at every incidence (default), the force a flapping plate feels: a normal
    /// force `C_N = a sin(alpha) cos(alpha) + C_N90 sin^2(alpha)` along the fin's normal
    /// (Polhamus's potential-plus-separated-flow form, NASA TN D-3767, 1966; the resultant
    /// on flapping plates is nearly normal to them, Dickinson, Lehmann and Sane, Science
    /// 284, 1999), with `a = 2 pi AR / (AR + 2)` (Helmbold) times the Wagner factor and
    /// `C_N90` the broadside coefficient; plus leading-edge suction
    /// `C_S = eta a sin^2(alpha) cos^2(alpha)` along the chord towards the leading edge
    /// while the leading edge meets the flow (none when the trailing edge leads). With
    /// `eta = 1` and small `alpha` the resultant is the thin wing's lift `a alpha`
    /// perpendicular to the inflow; at 90 degrees the lift vanishes and the force is the
    /// broadside drag `C_N90`. Continuous in the angle and in the velocity.
    #[default]
    Plate,
    /// Thin finite wing: `L = 1/2 rho C_L S |V|^2`,
    /// `C_L = 2 pi sin(alpha) AR / (AR + 2)` (Helmbold's low-aspect-ratio correction of
    /// the thin-aerofoil slope), times the Wagner factor on pectoral fins (eq. 20), at
    /// every incidence: no stall, so an upright fin's lift follows the sign of a small
    /// sideways inflow.
    ThinWing,
    /// Flat plate with normal-force stall: `C_L = 2 pi sin(alpha) cos(alpha)`, which
    /// vanishes smoothly at 90 degrees.
    FlatPlate,
    /// The paper's literal eq. 5 for the caudal fin, `2 pi rho C_l L_t S |V|^2 sin(alpha)`
    /// with `C_l` the chord and `L_t` the aspect ratio (not dimensionally a force; kept to
    /// reproduce the paper); pectoral fins keep eqs. 18/20.
    PaperEq5,
}

/// Which velocity the lift sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LiftInflow {
    /// The chordwise inflow: the fin's velocity with its spanwise part removed (default).
    /// Lift is perpendicular to it, in the plane of the normal and the inflow.
    #[default]
    Chordwise,
    /// The paper's eqs. 11-14 literally: the full velocity. A fin moving sideways then
    /// gets lift along its own motion (negative yaw damping).
    Full,
}

/// Which velocity a fin's profile drag (eqs. 6, 9, 19, 23) sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DragInflow {
    /// The fin's full velocity, as eqs. 6 and 19 are written (default).
    #[default]
    Full,
    /// The chordwise velocity, the spanwise part removed as for the lift: strip theory's
    /// independence principle (a section's forces depend on the flow normal to its span;
    /// R. T. Jones, NACA Report 863, 1947; W. R. Sears, J. Aero. Sci. 15, 1948), so that
    /// a fin sliding along its span meets no section drag.
    Chordwise,
}

/// The caudal fin's pressure term, eqs. 15-16.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PressureLaw {
    /// `F_p = -1/2 rho S |V| (V . n) n` (default): eq. 15 with `sgn(-cos<n,V>)` replaced by
    /// `-cos<n,V>`, so the force is continuous and vanishes for in-plane motion.
    #[default]
    Cosine,
    /// Eq. 15 literally: `1/2 rho |V|^2 S sgn(-cos<n,V>) n`.
    Sign,
    /// No pressure term.
    Off,
}

/// Time variable of the Wagner-type factor of eq. 20.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WagnerTime {
    /// `s = 2 |V| t / c`, chords in semichords travelled since the stroke began (Jones's
    /// approximation of Wagner's function, for which the coefficients of eq. 20 were made).
    #[default]
    Semichords,
    /// The paper's literal `|V| t` (m).
    Paper,
    /// No unsteady factor.
    Off,
    /// No restart: the wake's lag for motion at the fin's beat frequency, Theodorsen's
    /// function `C(k) = F + i G` (the frequency-domain form of Wagner's function; NACA
    /// Report 496, 1935) applied to the circulatory normal velocity of the
    /// [`LiftLaw::Plate`] law as `F u_n + (G / omega) du_n/dt`, `k = omega b / |u_t|`.
    /// Continuous in time, unlike a factor that restarts at every stroke reversal. Fins
    /// without a beat frequency, and the other lift laws, see no lag.
    Theodorsen,
}

/// Which velocity the head drag sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HeadVelocity {
    /// The head centroid's own velocity, eq. 1 applied to the head (default), which makes
    /// the head damp yaw like every other element.
    #[default]
    Local,
    /// The body's velocity `V`, as eq. 27 is written.
    Body,
}

/// The paper's quasi-steady hydrofoil model.
#[derive(Clone, Debug, PartialEq)]
pub struct QuasiSteady {
    /// Lift law (eq. 5 / 18, 20).
    pub lift_law: LiftLaw,
    /// Lift inflow (eqs. 11-14).
    pub lift_inflow: LiftInflow,
    /// The fins' profile-drag inflow (eqs. 6, 9, 19, 23).
    pub drag_inflow: DragInflow,
    /// Caudal pressure term (eqs. 15-16).
    pub pressure_law: PressureLaw,
    /// Unsteady factor time (eq. 20).
    pub wagner_time: WagnerTime,
    /// Head drag velocity (eq. 27).
    pub head_velocity: HeadVelocity,
    /// Moment damping coefficients `K_D` of eq. 33 about x, y, z, N m s^2 (not given by
    /// the paper; calibrated).
    pub moment_damping_n_m_s2: Vec3,
    /// Multiplier of the empirical drag law `C_D = 15.4 Re^-0.4` (eqs. 9, 23, 28, 32);
    /// 1 reproduces the paper.
    pub drag_scale: f64,
    /// Oswald efficiency e of the induced drag of lifting fins,
    /// `C_Di = C_L^2 / (pi AR e)` along the inflow (Prandtl's lifting-line result); 0 (the
    /// paper) leaves it out.
    pub induced_drag_efficiency: f64,
    /// Broadside normal-force coefficient `C_N90` of the [`LiftLaw::Plate`] law: the
    /// drag of a plate normal to the flow (1.17-1.2 for plates of aspect ratio 1-5, 2.0
    /// in two dimensions; Hoerner, Fluid-Dynamic Drag, 1965, ch. 3).
    pub normal_force_coefficient: f64,
    /// Leading-edge suction efficiency `eta` of the [`LiftLaw::Plate`] law, 0 (a sharp
    /// edge: the force stays normal to the plate, as on flapping plates) to 1 (attached
    /// flow round a rounded leading edge, thin-aerofoil theory).
    pub leading_edge_suction: f64,
    /// Rotational circulation of a fin that turns about its span while it moves (the
    /// [`LiftLaw::Plate`] law only; Sane and Dickinson, J. Exp. Biol. 205, 2002): the
    /// circulatory normal force `a |u_t| u_n` takes `u_n` at the three-quarter-chord point,
    /// `u_n - (c/4) n.(omega x t)` with `omega` the fin's angular velocity through the
    /// water (Pistolesi's theorem of thin-aerofoil theory). For a plate pitching at
    /// `alpha-dot` about the point `x0` chords behind its leading edge this adds Sane and
    /// Dickinson's `C_rot rho |U| alpha-dot c^2 s`, `C_rot = pi (3/4 - x0)`, to the normal
    /// force. Off by default.
    pub rotational_circulation: bool,
    /// The pectoral fins' added mass (the acceleration reaction of the water a fin carries
    /// with it; Sane and Dickinson, J. Exp. Biol. 205, 2002, eq. 5): the apparent-mass
    /// normal force `-m_a dw/dt` at the centroid and couples, with `m_a` the added mass of
    /// a rectangular plate accelerating normal to itself, `C_A rho pi a^2 b / 4`
    /// ([`crate::lighthill::plate_added_mass_coefficient`], DNV-RP-C205 Table A-2). Off by default.
    pub fin_added_mass: bool,
    /// The head's and body's drag of eqs. 27-32 (true, the paper); false when a hull
    /// component owns the hull's forces.
    pub head_and_body_drag: bool,
    /// Blade elements along each fin's span (default 1: the whole fin at its centroid, as
    /// the paper writes eqs. 3-26). With `n > 1` each fin is cut into `n` strips of equal
    /// width across its span, each with its own velocity (the fin's rotation about its
    /// root makes the tip faster than the centroid) and its force at its own centre
    /// (blade-element theory; Blake 1979). A strip keeps the whole fin's chord, aspect
    /// ratio (Helmbold's slope) and stroke time.
    pub blade_elements: usize,
    /// Skin friction of a fin's faces against the spanwise flow, on both faces
    /// (`-1/2 rho C_f 2 S |V_s| V_s` along the span; default 0). With
    /// [`DragInflow::Chordwise`] the spanwise flow meets no section drag, only this.
    pub skin_friction_coefficient: f64,
    /// Whether the caudal fin gets these forces (default true); false when another
    /// theory's component owns the fluke (Lighthill's, thin-aerofoil theory's), so that
    /// models differing in the fluke alone share the pectoral fins' law.
    pub include_caudal: bool,
}

/// The constants of one drag or lift element that depend only on the robot and the fluid:
/// what every evaluation would otherwise divide again.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ElementConstants {
    /// The drag law's factor, `1/2 rho S 15.4 (nu/l)^0.4`: the drag is
    /// `-factor |V|^0.6 V` (eqs. 9, 23, 28, 32; see [`drag_coefficient`]).
    drag: f64,
    /// `1/2 rho S`, the dynamic pressure's factor.
    half_rho_area: f64,
    /// Helmbold's `AR / (AR + 2)`.
    helmbold: f64,
    /// `2 / c`, semichords per metre (eq. 20).
    semichords_per_m: f64,
    /// `1 / (pi AR)` (induced drag).
    inv_pi_ar: f64,
    /// Half the chord, m, the span `S / c`, m, and the plate's added mass normal to
    /// itself, kg ([`crate::lighthill::plate_added_mass_kg`]).
    half_chord: f64,
    span: f64,
    added_mass: f64,
}

impl ElementConstants {
    #[inline]
    fn of_surface(s: &Surface, rho: f64, nu: f64) -> Self {
        let (area, l, chord, ar) = (s.area_m2, s.reynolds_length_m, s.chord_m, s.aspect_ratio);
        ElementConstants {
            // 1/2 rho S 15.4 (nu/l) (l/nu)^0.6, the factor of |V|^0.6 in drag_coefficient.
            drag: drag_coefficient(rho, area, l, nu, 1.0),
            half_rho_area: 0.5 * rho * area,
            helmbold: ar / (ar + 2.0),
            semichords_per_m: 2.0 / chord,
            inv_pi_ar: 1.0 / (std::f64::consts::PI * ar),
            half_chord: 0.5 * chord,
            span: area / chord,
            added_mass: crate::lighthill::plate_added_mass_kg(chord, area / chord, rho),
        }
    }
}

/// The drag-law factor of a bluff element (head, body).
#[derive(Clone, Copy, Debug, PartialEq)]
struct BluffConstants {
    drag: f64,
}

impl BluffConstants {
    fn new(area: f64, reynolds_length: f64, rho: f64, nu: f64) -> Self {
        BluffConstants {
            drag: drag_coefficient(rho, area, reynolds_length, nu, 1.0),
        }
    }

    /// The factor of `|V|^0.6` in the drag, from the table when there is one.
    #[inline]
    fn lookup(
        prepared: Option<&BluffConstants>,
        area: f64,
        reynolds_length: f64,
        rho: f64,
        nu: f64,
    ) -> f64 {
        match prepared {
            Some(c) => c.drag,
            None => drag_coefficient(rho, area, reynolds_length, nu, 1.0),
        }
    }
}

/// The constants of one robot's fins, head and body for one fluid, as
/// [`QuasiSteady::prepared_for`] folds them into the model.
#[derive(Clone, Debug, Default, PartialEq)]
struct PreparedConstants {
    /// [`Robot::id`] of the robot they belong to (`None`: not prepared).
    robot: Option<u64>,
    surfaces: Vec<ElementConstants>,
    head: Option<BluffConstants>,
    body: Option<BluffConstants>,
}

impl Default for QuasiSteady {
    fn default() -> Self {
        QuasiSteady {
            lift_law: LiftLaw::default(),
            lift_inflow: LiftInflow::default(),
            drag_inflow: DragInflow::default(),
            pressure_law: PressureLaw::default(),
            wagner_time: WagnerTime::default(),
            head_velocity: HeadVelocity::default(),
            moment_damping_n_m_s2: Vec3::new(0.05, 0.5, 0.5),
            drag_scale: 1.0,
            induced_drag_efficiency: 0.0,
            normal_force_coefficient: 1.17,
            leading_edge_suction: 1.0,
            rotational_circulation: false,
            fin_added_mass: false,
            head_and_body_drag: true,
            blade_elements: 1,
            skin_friction_coefficient: 0.0,
            include_caudal: true,
        }
    }
}

/// The empirical drag law of eqs. 9, 23, 28 and 32, `C_D = 15.4 Re^-0.4`, `Re = l V / nu`,
/// folded into the drag magnitude so that it is finite everywhere:
/// returns `1/2 rho C_D |V|^2 S / |V| = 1/2 rho S 15.4 Re^-0.4 |V| = 1/2 rho S 15.4 (nu/l) Re^0.6`,
/// the factor that multiplies `-V` to give the drag vector. It is exactly 0 at `|V| = 0`
/// (the force tends to zero while `C_D` diverges).
///
/// ```
/// use tursiops_hydro::quasi_steady::drag_coefficient;
/// // The caudal fin: S = 0.0184 m^2, l = 0.085 m, in water at 1 m/s.
/// let k = drag_coefficient(1000.0, 0.0184, 0.085, 1.0e-6, 1.0);
/// let re: f64 = 0.085 * 1.0 / 1.0e-6;
/// let c_d = 15.4 * re.powf(-0.4);
/// assert!((k - 0.5 * 1000.0 * c_d * 0.0184).abs() < 1e-12 * k);
/// assert_eq!(drag_coefficient(1000.0, 0.0184, 0.085, 1.0e-6, 0.0), 0.0);
/// ```
#[inline]
#[must_use]
pub fn drag_coefficient(rho: f64, area: f64, length: f64, nu: f64, speed: f64) -> f64 {
    if speed <= 0.0 {
        return 0.0;
    }
    0.5 * rho * area * 15.4 * (nu / length) * pow_three_fifths(length * speed / nu)
}

/// The Wagner-type growth of lift after a stroke starts, eq. 20:
/// `1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s)` (0.5 at `s = 0`, tending to 1).
#[inline(always)]
#[must_use]
pub fn wagner_factor(s: f64) -> f64 {
    if !s.is_finite() {
        return 1.0;
    }
    let s = s.max(0.0);
    1.0 - 0.165 * exp_non_positive(-0.0455 * s) - 0.335 * exp_non_positive(-0.3 * s)
}

/// What the wake's lag of [`WagnerTime::Theodorsen`] needs: the rate of the normal velocity
/// the circulation sees, m/s^2, and the beat's angular frequency, rad/s (positive).
#[derive(Clone, Copy, Debug)]
struct WakeLag {
    rate: f64,
    beat: f64,
}

/// What a fin's circulation depends on beyond its own kinematics: the body's angular
/// velocity (rotational circulation) and the wake's lag, if any.
#[derive(Clone, Copy, Debug)]
struct Circulation {
    omega_body: Vec3,
    lag: Option<WakeLag>,
}

/// Lift, drag and (caudal) pressure of one flat fin.
struct FinForces {
    lift: Vec3,
    drag: Vec3,
    pressure: Vec3,
}

impl QuasiSteady {
    /// Precomputes the constants of `robot`'s fins, head and body (areas, Reynolds
    /// lengths, chords, aspect ratios and the fluid folded into the drag and lift
    /// factors), so that evaluation divides by none of them. Model files built with a
    /// robot are prepared for it. Evaluating another robot stays correct: the constants
    /// are used for the robot they were prepared for ([`Robot::id`]) and computed per
    /// element for any other.
    #[must_use]
    pub fn prepared_for(self, robot: &Robot) -> PreparedQuasiSteady {
        let rho = robot.fluid().density_kg_m3;
        let nu = robot.fluid().kinematic_viscosity_m2_s;
        let b = robot.body();
        let constants = PreparedConstants {
            robot: Some(robot.id()),
            surfaces: robot
                .surfaces()
                .iter()
                .map(|s| ElementConstants::of_surface(s, rho, nu))
                .collect(),
            head: robot
                .head()
                .map(|h| BluffConstants::new(h.area_m2, h.reynolds_length_m, rho, nu)),
            body: Some(BluffConstants::new(b.wetted_area_m2, b.length_m, rho, nu)),
        };
        PreparedQuasiSteady {
            model: self,
            constants,
        }
    }

    /// The drag of a bluff element of `area` and Reynolds length `l` moving at `v`
    /// (eqs. 27-28, 31-32): `-c |V|^0.6 V` times the drag scale, `c` from the table when
    /// it matches.
    #[inline(always)]
    fn bluff_drag(
        &self,
        table: Option<&BluffConstants>,
        area: f64,
        l: f64,
        v: Vec3,
        rho: f64,
        nu: f64,
    ) -> Vec3 {
        let c = BluffConstants::lookup(table, area, l, rho, nu);
        v * (-c * pow_three_fifths(v.norm()) * self.drag_scale)
    }

    // `fin` and `plate` are always inlined: called once per fin per evaluation, where a
    // call's prologue and its results through memory cost tens of instructions
    // (callgrind).
    #[inline(always)]
    fn fin<const FRICTION: bool>(
        &self,
        surface: &Surface,
        c: &ElementConstants,
        k: &ElementKinematics,
        v: Vec3,
        circulation: Circulation,
        inv_e: f64,
    ) -> FinForces {
        let speed = v.norm();
        let chordwise = v - k.span * k.span.dot(&v);
        // Drag opposes the fin's velocity (eqs. 6, 10, 19, 25 corrected), with the drag
        // law of eq. 23 (see `drag_coefficient`); or its chordwise part.
        let drag = match self.drag_inflow {
            DragInflow::Full => v * (-c.drag * pow_three_fifths(speed) * self.drag_scale),
            DragInflow::Chordwise => {
                chordwise * (-c.drag * pow_three_fifths(chordwise.norm()) * self.drag_scale)
            }
        };
        // Lift: perpendicular to the inflow, in the plane of n and the inflow, on the
        // pressure side (eqs. 11-14 corrected).
        let inflow = match self.lift_inflow {
            LiftInflow::Chordwise => chordwise,
            LiftInflow::Full => v,
        };
        let u2 = inflow.norm_squared();
        let mut lift = Vec3::zeros();
        let mut induced = Vec3::zeros();
        if self.lift_law == LiftLaw::Plate {
            if u2 > 0.0 {
                let (lift_plate, cl) = self.plate(surface, c, k, inflow, u2, circulation);
                lift = lift_plate;
                if self.induced_drag_efficiency > 0.0 {
                    // C_Di = C_L^2 / (pi AR e) along -U^, with C_L the circulatory
                    // normal force's coefficient.
                    let cdi = cl * cl * c.inv_pi_ar * inv_e;
                    induced = inflow * (-c.half_rho_area * u2.sqrt() * cdi);
                }
            }
        } else if u2 > 0.0 {
            // With a = n.U, w = |U|^2 n - a U is |U|^2 (n - (n.U^) U^): the lift's direction
            // (perpendicular to U, in the plane of n and U) unnormalised. Two short chains
            // of a square root and a division each, one for |w| and one for |U|, instead of
            // normalising U before projecting n (the step is latency-bound here).
            let a = k.normal.dot(&inflow);
            let w = k.normal * u2 - inflow * a;
            let w2 = w.norm_squared();
            // |n - (n.U^) U^|^2 = w2 / u2^2 > 1e-24: U is not along n.
            if w2 > 1e-24 * u2 * u2 {
                let u = u2.sqrt();
                // Reciprocals once; vectors are scaled by multiplication.
                let inv_u = 1.0 / u;
                // Angle of attack, eq. 7/21: alpha = |pi/2 - <n, V>|, so
                // sin(alpha) = |cos<n,V>| = |a| / |U|.
                let sin_a = (a.abs() * inv_u).min(1.0);
                let w_norm = w2.sqrt();
                let wagner = self.wagner(surface, c, k, u);
                let tau = std::f64::consts::TAU;
                let q = c.half_rho_area * u2;
                // Lift coefficient C_L (eqs. 5, 18, 20 as decided in docs/MODEL.md).
                let cl = match self.lift_law {
                    // Handled by `plate` before this branch.
                    LiftLaw::ThinWing | LiftLaw::Plate => tau * sin_a * c.helmbold * wagner,
                    // cos(alpha) = |n - (n.U^) U^| = |w| / |U|^2.
                    LiftLaw::FlatPlate => tau * sin_a * (w_norm / u2) * wagner,
                    LiftLaw::PaperEq5 => {
                        if surface.role == SurfaceRole::Caudal {
                            // eq. 5 literally, 2 pi rho C_l L_t S V^2 sin(alpha), over q.
                            2.0 * tau * surface.chord_m * surface.aspect_ratio * sin_a
                        } else {
                            tau * sin_a * wagner
                        }
                    }
                };
                // Along -sgn(cos<n,V>) w / |w|, on the pressure side.
                lift = w * (-a.signum() * q * cl / w_norm);
                if self.induced_drag_efficiency > 0.0 {
                    // C_Di = C_L^2 / (pi AR e), along -U^.
                    let cdi = cl * cl * c.inv_pi_ar * inv_e;
                    induced = inflow * (-q * cdi * inv_u);
                }
            }
        }
        // Pressure, eqs. 15-16, on the caudal fin only.
        let pressure = if surface.role == SurfaceRole::Caudal {
            let vn = k.normal.dot(&v);
            let half_rho_area = c.half_rho_area;
            match self.pressure_law {
                PressureLaw::Cosine => k.normal * (-half_rho_area * speed * vn),
                PressureLaw::Sign => {
                    if vn == 0.0 {
                        Vec3::zeros()
                    } else {
                        k.normal * (-half_rho_area * speed * speed * vn.signum())
                    }
                }
                PressureLaw::Off => Vec3::zeros(),
            }
        } else {
            Vec3::zeros()
        };
        let mut drag = drag + induced;
        // Skin friction of both faces against the spanwise flow.
        if FRICTION && self.skin_friction_coefficient > 0.0 {
            let vs = k.span.dot(&v);
            let factor = -2.0 * c.half_rho_area * self.skin_friction_coefficient * vs.abs();
            drag += k.span * (factor * vs);
        }
        FinForces {
            lift,
            drag,
            pressure,
        }
    }

    /// The lift, drag and pressure wrenches of one fin in [`QuasiSteady::blade_elements`]
    /// strips across its span (with `SPLIT` false, the total in the first).
    #[inline(always)]
    fn blade_elements<const SPLIT: bool>(
        &self,
        surface: &Surface,
        c: &ElementConstants,
        k: &ElementKinematics,
        body: &BodyState,
        circulation: Circulation,
        inv_e: f64,
    ) -> [Wrench; 3] {
        // The plate law on the chordwise inflow without the wake's lag: the batched
        // kernel (`crate::kernels`), tested against `blade_elements_reference`.
        if self.lift_law == LiftLaw::Plate
            && self.lift_inflow == LiftInflow::Chordwise
            && circulation.lag.is_none()
        {
            let parts = crate::kernels::plate_strips(&self.plate_fin(
                surface,
                c,
                k,
                body,
                circulation,
                inv_e,
            ));
            return if SPLIT {
                parts
            } else {
                let [a, b, p] = parts;
                [a + b + p, Wrench::zero(), Wrench::zero()]
            };
        }
        self.blade_elements_reference::<SPLIT>(surface, c, k, body, circulation, inv_e)
    }

    /// What the blade-element kernel needs of one plate-law fin (see `plate` and `fin`).
    #[inline(always)]
    fn plate_fin(
        &self,
        surface: &Surface,
        c: &ElementConstants,
        k: &ElementKinematics,
        body: &BodyState,
        circulation: Circulation,
        inv_e: f64,
    ) -> crate::kernels::PlateFin {
        let n = self.blade_elements.max(1);
        let inv_n = 1.0 / n as f64;
        crate::kernels::PlateFin {
            normal: k.normal,
            chord: k.chord,
            span: k.span,
            centroid: k.position_m,
            velocity: body.point_velocity(&k.position_m, &k.velocity_m_s),
            omega: circulation.omega_body + k.angular_velocity_rad_s,
            span_m: c.span,
            strips: n,
            half_rho_area: c.half_rho_area * inv_n,
            drag: c.drag * inv_n * self.drag_scale,
            chordwise_drag: self.drag_inflow == DragInflow::Chordwise,
            slope: std::f64::consts::TAU * c.helmbold,
            wagner_per_m: self.wagner_per_m(surface, c),
            stroke_time_s: k.stroke_time_s,
            normal_force: self.normal_force_coefficient,
            suction: self.leading_edge_suction,
            circulation_offset: self.circulation_offset(surface, k, circulation),
            induced: if self.induced_drag_efficiency > 0.0 {
                c.inv_pi_ar * inv_e
            } else {
                0.0
            },
            friction: 2.0 * self.skin_friction_coefficient.max(0.0),
            pressure: match (surface.role, self.pressure_law) {
                (SurfaceRole::Caudal, PressureLaw::Cosine) => 1,
                (SurfaceRole::Caudal, PressureLaw::Sign) => 2,
                _ => 0,
            },
        }
    }

    /// The scalar reference of the blade-element kernel: each strip as a fin of its own
    /// (`fin`), its forces taken about the centre of mass at the strip's centre. Every
    /// option of the model, the wake's lag included.
    #[inline(always)]
    fn blade_elements_reference<const SPLIT: bool>(
        &self,
        surface: &Surface,
        c: &ElementConstants,
        k: &ElementKinematics,
        body: &BodyState,
        circulation: Circulation,
        inv_e: f64,
    ) -> [Wrench; 3] {
        let n = self.blade_elements;
        let inv_n = 1.0 / n as f64;
        let strip = ElementConstants {
            drag: c.drag * inv_n,
            half_rho_area: c.half_rho_area * inv_n,
            ..*c
        };
        let mut out = [Wrench::zero(); 3];
        for j in 0..n {
            let offset = k.span * (c.span * ((j as f64 + 0.5) * inv_n - 0.5));
            let kj = ElementKinematics {
                position_m: k.position_m + offset,
                velocity_m_s: k.velocity_m_s + k.angular_velocity_rad_s.cross(&offset),
                ..*k
            };
            let v = body.point_velocity(&kj.position_m, &kj.velocity_m_s);
            let f = self.fin::<true>(surface, &strip, &kj, v, circulation, inv_e);
            if SPLIT {
                out[0] += Wrench::at_point(f.lift, kj.position_m);
                out[1] += Wrench::at_point(f.drag, kj.position_m);
                out[2] += Wrench::at_point(f.pressure, kj.position_m);
            } else {
                out[0] += Wrench::at_point(f.lift + f.drag + f.pressure, kj.position_m);
            }
        }
        out
    }

    /// Whether this component gives fins of `role` their forces ([`QuasiSteady::include_caudal`]).
    #[inline]
    fn covers(&self, role: SurfaceRole) -> bool {
        role != SurfaceRole::Caudal || self.include_caudal
    }

    /// Whether the pectoral fins' circulation lags at the beat frequency
    /// ([`WagnerTime::Theodorsen`], the [`LiftLaw::Plate`] law only).
    fn lags(&self) -> bool {
        self.wagner_time == WagnerTime::Theodorsen && self.lift_law == LiftLaw::Plate
    }

    /// The Wagner-type growth of a pectoral fin's lift (eq. 20) at inflow speed `u`,
    /// with the time variable the model names; 1 on other fins.
    #[inline(always)]
    fn wagner(
        &self,
        surface: &Surface,
        c: &ElementConstants,
        k: &ElementKinematics,
        u: f64,
    ) -> f64 {
        let per_m = self.wagner_per_m(surface, c);
        if per_m == 0.0 {
            1.0
        } else {
            wagner_factor(per_m * u * k.stroke_time_s)
        }
    }

    /// The factor of `|U| t_stroke` in the Wagner growth's time variable (eq. 20):
    /// semichords per metre, 1 for the paper's `|V| t`, and 0 where the lift does not grow
    /// (fins other than the pectoral ones, `off`, `theodorsen`).
    #[inline(always)]
    fn wagner_per_m(&self, surface: &Surface, c: &ElementConstants) -> f64 {
        if surface.role != SurfaceRole::Pectoral {
            return 0.0;
        }
        match self.wagner_time {
            WagnerTime::Semichords => c.semichords_per_m,
            WagnerTime::Paper => 1.0,
            WagnerTime::Off | WagnerTime::Theodorsen => 0.0,
        }
    }

    /// With rotational circulation, how much less normal velocity the circulation sees
    /// than the centroid has: the fin's rotation a quarter chord behind it; 0 without.
    #[inline(always)]
    fn circulation_offset(
        &self,
        surface: &Surface,
        k: &ElementKinematics,
        circulation: Circulation,
    ) -> f64 {
        if self.rotational_circulation {
            let omega = circulation.omega_body + k.angular_velocity_rad_s;
            0.25 * surface.chord_m * k.normal.dot(&omega.cross(&k.chord))
        } else {
            0.0
        }
    }

    /// The [`LiftLaw::Plate`] force of a fin whose chordwise inflow is `inflow`
    /// (`u2 = |inflow|^2 > 0`), and the coefficient `a sin(alpha) cos(alpha)` of its
    /// circulatory normal force.
    ///
    /// With `u_n = U.n` and `u_t = U.t` (`t` towards the leading edge; `U` the fin's
    /// velocity through the water, so `u_t > 0` when the leading edge meets the flow),
    /// `|U|^2 sin(alpha) cos(alpha) = |u_n| |u_t|` and `|U|^2 sin^2(alpha) = u_n^2`:
    ///
    /// `F = -1/2 rho S (a |u_t| u_n + C_N90 |u_n| u_n) n + 1/2 rho S eta a u_n^2
    /// (u_t^2 / |U|^2) t` (the last term only for `u_t > 0`).
    #[inline(always)]
    fn plate(
        &self,
        surface: &Surface,
        c: &ElementConstants,
        k: &ElementKinematics,
        inflow: Vec3,
        u2: f64,
        circulation: Circulation,
    ) -> (Vec3, f64) {
        let un = k.normal.dot(&inflow);
        let ut = k.chord.dot(&inflow);
        let wagner = self.wagner(surface, c, k, u2.sqrt());
        // Circulatory slope a (Helmbold) with the Wagner growth (eq. 20).
        let slope = std::f64::consts::TAU * c.helmbold * wagner;
        // The normal velocity the circulation sees: at the centroid, or with rotational
        // circulation at the three-quarter-chord point, a quarter chord behind it.
        let un_circulation = un - self.circulation_offset(surface, k, circulation);
        // The wake's lag at the beat frequency (`WagnerTime::Theodorsen`).
        let un_circulation = match circulation.lag {
            Some(WakeLag { rate, beat }) => {
                crate::unsteady_foil::wake_response(un_circulation, rate, beat, c.half_chord, ut)
            }
            None => un_circulation,
        };
        let normal = -c.half_rho_area
            * (slope * ut.abs() * un_circulation + self.normal_force_coefficient * un.abs() * un);
        let suction = if ut > 0.0 {
            c.half_rho_area * self.leading_edge_suction * slope * un * un * (ut * ut / u2)
        } else {
            0.0
        };
        let cl = slope * (un.abs() * ut.abs() / u2);
        (k.normal * normal + k.chord * suction, cl)
    }

    /// Evaluates every component and hands it to `sink`; generic so that the total is
    /// summed without dynamic dispatch. With `SPLIT` false (the total only) each fin's
    /// forces are summed before their moment is taken, one `r x F` per fin instead of
    /// three.
    #[inline]
    fn evaluate<const SPLIT: bool>(
        &self,
        prepared: Option<&PreparedConstants>,
        input: &ForceInput<'_>,
        sink: &mut impl FnMut(&'static str, Wrench),
    ) {
        // Decided once per evaluation, so that the whole-fin loop is compiled without the
        // strips' and the friction's branches, and their loop out of line.
        if self.blade_elements > 1 || self.skin_friction_coefficient > 0.0 {
            self.evaluate_in_strips::<SPLIT>(prepared, input, sink);
        } else {
            self.evaluate_fins::<SPLIT, false>(prepared, input, sink);
        }
    }

    /// [`QuasiSteady::evaluate`] with the fins in blade elements (one for a whole fin)
    /// and their faces' skin friction.
    #[inline(never)]
    fn evaluate_in_strips<const SPLIT: bool>(
        &self,
        prepared: Option<&PreparedConstants>,
        input: &ForceInput<'_>,
        sink: &mut impl FnMut(&'static str, Wrench),
    ) {
        self.evaluate_fins::<SPLIT, true>(prepared, input, sink);
    }

    /// [`QuasiSteady::evaluate`] with the fins whole at their centroids, or (`STRIPS`) in
    /// blade elements with skin friction.
    #[inline(always)]
    fn evaluate_fins<const SPLIT: bool, const STRIPS: bool>(
        &self,
        prepared: Option<&PreparedConstants>,
        input: &ForceInput<'_>,
        sink: &mut impl FnMut(&'static str, Wrench),
    ) {
        let robot = input.robot;
        let rho = robot.fluid().density_kg_m3;
        let nu = robot.fluid().kinematic_viscosity_m2_s;
        let body = input.body;
        // The prepared constants, when they are this robot's (one compare per evaluation).
        let prepared = prepared.filter(|p| p.robot == Some(robot.id()));
        // One division per evaluation, not one per fin.
        let inv_e = if self.induced_drag_efficiency > 0.0 {
            1.0 / self.induced_drag_efficiency
        } else {
            0.0
        };
        // The options that need the fins' motion, decided once per evaluation.
        let lagging = self.lags();
        let added_mass = self.fin_added_mass;
        for (i, (surface, k)) in robot
            .surfaces()
            .iter()
            .zip(&input.kinematics.surfaces)
            .enumerate()
        {
            if !self.covers(surface.role) {
                continue;
            }
            let computed;
            let c = match prepared.and_then(|p| p.surfaces.get(i)) {
                Some(c) => c,
                None => {
                    computed = ElementConstants::of_surface(surface, rho, nu);
                    &computed
                }
            };
            let v = body.point_velocity(&k.position_m, &k.velocity_m_s);
            let pectoral = surface.role == SurfaceRole::Pectoral;
            // The wake's lag (`WagnerTime::Theodorsen`) needs the rate of the normal
            // velocity the circulation sees: at the three-quarter chord with rotational
            // circulation, at the centroid without.
            // Each option takes the fin's motion in its own branch: carrying it between
            // them as an `Option` costs the default, which uses neither, 230 instructions
            // per RK4 step (callgrind); with both on the motion is computed twice.
            let lag = if pectoral && lagging && k.beat_frequency_hz > 0.0 {
                let m = FinMotion::of(body, k);
                Some(WakeLag {
                    rate: if self.rotational_circulation {
                        m.w_dot - 0.5 * c.half_chord * m.q_dot
                    } else {
                        m.w_dot
                    },
                    beat: std::f64::consts::TAU * k.beat_frequency_hz,
                })
            } else {
                None
            };
            let circulation = Circulation {
                omega_body: body.angular_velocity_rad_s,
                lag,
            };
            // The pectoral fins' added mass (see `fin_added_mass`), the whole fin's.
            if pectoral && added_mass {
                let m = FinMotion::of(body, k);
                let u = m.velocity.dot(&k.chord);
                let name = if SPLIT { labels(surface)[3] } else { "" };
                sink(
                    name,
                    m.apparent_mass(c.added_mass, c.half_chord, c.span, u, k),
                );
            }
            let r = k.position_m;
            if STRIPS {
                // Blade elements: the fin in strips across its span (see `blade_elements`).
                let [lift, drag, pressure] =
                    self.blade_elements::<SPLIT>(surface, c, k, body, circulation, inv_e);
                if SPLIT {
                    let [lift_name, drag_name, pressure_name, _] = labels(surface);
                    sink(lift_name, lift);
                    sink(drag_name, drag);
                    if surface.role == SurfaceRole::Caudal && self.pressure_law != PressureLaw::Off
                    {
                        sink(pressure_name, pressure);
                    }
                } else {
                    sink("", lift);
                }
                continue;
            }
            let f = self.fin::<false>(surface, c, k, v, circulation, inv_e);
            if !SPLIT {
                sink("", Wrench::at_point(f.lift + f.drag + f.pressure, r));
                continue;
            }
            let [lift, drag, pressure, _] = labels(surface);
            sink(lift, Wrench::at_point(f.lift, r));
            sink(drag, Wrench::at_point(f.drag, r));
            if surface.role == SurfaceRole::Caudal && self.pressure_law != PressureLaw::Off {
                sink(pressure, Wrench::at_point(f.pressure, r));
            }
        }
        // Head drag and its moment, eqs. 27-30.
        // Off when a hull component owns them (eq. 33's moment damping stays).
        if self.head_and_body_drag
            && let (Some(head), Some(k)) = (robot.head(), input.kinematics.head.as_ref())
        {
            let v = match self.head_velocity {
                HeadVelocity::Local => body.point_velocity(&k.position_m, &k.velocity_m_s),
                HeadVelocity::Body => body.linear_velocity_m_s,
            };
            let head_table = prepared.and_then(|p| p.head.as_ref());
            let f = self.bluff_drag(head_table, head.area_m2, head.reynolds_length_m, v, rho, nu);
            sink("head_drag", Wrench::at_point(f, k.position_m));
        }
        // Body drag at the centre of mass, eqs. 31-32, with the wetted area S.
        if self.head_and_body_drag {
            let v = body.linear_velocity_m_s;
            let b = robot.body();
            let body_table = prepared.and_then(|p| p.body.as_ref());
            sink(
                "body_drag",
                Wrench {
                    force: self.bluff_drag(body_table, b.wetted_area_m2, b.length_m, v, rho, nu),
                    torque: Vec3::zeros(),
                },
            );
        }
        // Moment damping, eq. 33: M = -K_D omega^2 sgn(omega), per axis.
        let w = body.angular_velocity_rad_s;
        let kd = self.moment_damping_n_m_s2;
        sink(
            "moment_damping",
            Wrench {
                force: Vec3::zeros(),
                torque: Vec3::new(
                    -kd.x * w.x * w.x.abs(),
                    -kd.y * w.y * w.y.abs(),
                    -kd.z * w.z * w.z.abs(),
                ),
            },
        );
    }
}

/// Component names of one fin: lift, drag, pressure (caudal), added mass (pectoral).
fn labels(s: &Surface) -> [&'static str; 4] {
    match (s.role, s.side) {
        (SurfaceRole::Caudal, _) => ["caudal_lift", "caudal_drag", "caudal_pressure", ""],
        (SurfaceRole::Pectoral, Some(Side::Left)) => [
            "pectoral_left_lift",
            "pectoral_left_drag",
            "",
            "pectoral_left_added_mass",
        ],
        (SurfaceRole::Pectoral, Some(Side::Right)) => [
            "pectoral_right_lift",
            "pectoral_right_drag",
            "",
            "pectoral_right_added_mass",
        ],
        (SurfaceRole::Pectoral, None) => {
            ["pectoral_lift", "pectoral_drag", "", "pectoral_added_mass"]
        }
        (SurfaceRole::Dorsal, _) => ["dorsal_lift", "dorsal_drag", "", ""],
    }
}

/// A [`QuasiSteady`] model with one robot's constants folded in
/// ([`QuasiSteady::prepared_for`]): the same forces as the model's, with fewer divisions
/// for that robot (any other robot is evaluated element by element, as the model does).
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedQuasiSteady {
    model: QuasiSteady,
    constants: PreparedConstants,
}

impl PreparedQuasiSteady {
    /// `model` with no robot's constants: evaluated element by element, as the model is.
    pub(crate) fn unprepared(model: QuasiSteady) -> PreparedQuasiSteady {
        PreparedQuasiSteady {
            model,
            constants: PreparedConstants::default(),
        }
    }

    /// The model's coefficients.
    #[must_use]
    pub fn model(&self) -> &QuasiSteady {
        &self.model
    }
}

impl ForceModel for QuasiSteady {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let mut total = Wrench::zero();
        self.evaluate::<false>(None, input, &mut |_, w| total += w);
        total
    }

    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        self.evaluate::<true>(None, input, &mut |name, w| sink(name, w));
    }

    fn name(&self) -> &str {
        "quasi-steady"
    }

    fn uses_accelerations(&self) -> bool {
        self.fin_added_mass || self.lags()
    }

    /// Quasi-steady theory assumes each fin's force follows its inflow at once: it fails
    /// above a reduced frequency of 0.05. The attached-flow laws (all but `plate`) also
    /// fail above the stall incidence.
    fn validity(
        &self,
        _robot: &tursiops_robot::Robot,
        flow: &crate::validity::FlowConditions,
        note: &mut dyn FnMut(String),
    ) {
        let theory = match self.lift_law {
            LiftLaw::Plate => "quasi-steady",
            LiftLaw::ThinWing => "quasi-steady (thin-wing lift)",
            LiftLaw::FlatPlate => "quasi-steady (flat-plate lift)",
            LiftLaw::PaperEq5 => "quasi-steady (paper eq. 5 lift)",
        };
        for (role, fin, f) in [
            (SurfaceRole::Caudal, "caudal", &flow.caudal),
            (SurfaceRole::Pectoral, "pectoral", &flow.pectoral),
        ] {
            let Some(f) = f else { continue };
            if !self.covers(role) {
                continue;
            }
            f.note_reduced_frequency(theory, fin, note);
            if self.lift_law != LiftLaw::Plate {
                f.note_incidence(theory, fin, note);
            }
        }
    }
}

impl ForceModel for PreparedQuasiSteady {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let mut total = Wrench::zero();
        self.model
            .evaluate::<false>(Some(&self.constants), input, &mut |_, w| total += w);
        total
    }

    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        self.model
            .evaluate::<true>(Some(&self.constants), input, &mut |name, w| sink(name, w));
    }

    fn name(&self) -> &str {
        self.model.name()
    }

    fn uses_accelerations(&self) -> bool {
        self.model.uses_accelerations()
    }

    fn validity(
        &self,
        robot: &tursiops_robot::Robot,
        flow: &crate::validity::FlowConditions,
        note: &mut dyn FnMut(String),
    ) {
        self.model.validity(robot, flow, note);
    }
}

#[cfg(test)]
mod kernel_tests {
    //! The blade-element kernel (`crate::kernels::plate_strips`) against its scalar
    //! reference, `QuasiSteady::blade_elements_reference`, on every fin of the dolphin.
    #![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

    use proptest::prelude::*;
    use tursiops_robot::Kinematics;

    use super::*;

    fn vec3() -> impl Strategy<Value = Vec3> {
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn close(a: &Wrench, b: &Wrench) -> bool {
        let scale = 1e-300 + b.force.norm() + b.torque.norm();
        (a.force - b.force).norm() <= 1e-12 * scale && (a.torque - b.torque).norm() <= 1e-12 * scale
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn the_kernel_matches_the_scalar_strips(
            linear in vec3(), angular in vec3(), fin_velocity in vec3(), fin_omega in vec3(),
            strips in 1usize..20, stroke in 0.0..3.0f64,
            wagner in 0usize..3, drag_inflow in 0usize..2, pressure in 0usize..3,
            induced in prop_oneof![Just(0.0), 0.5..1.0f64], friction in prop_oneof![Just(0.0), 0.001..0.01f64],
            rotational in any::<bool>(),
        ) {
            let robot = Robot::dolphin().unwrap();
            let model = QuasiSteady {
                lift_law: LiftLaw::Plate,
                lift_inflow: LiftInflow::Chordwise,
                drag_inflow: [DragInflow::Full, DragInflow::Chordwise][drag_inflow],
                pressure_law: [PressureLaw::Off, PressureLaw::Cosine, PressureLaw::Sign][pressure],
                wagner_time: [WagnerTime::Semichords, WagnerTime::Paper, WagnerTime::Off][wagner],
                induced_drag_efficiency: induced,
                skin_friction_coefficient: friction,
                rotational_circulation: rotational,
                drag_scale: 1.3,
                blade_elements: strips,
                ..QuasiSteady::default()
            };
            let body = BodyState {
                linear_velocity_m_s: linear,
                angular_velocity_rad_s: angular,
                ..BodyState::default()
            };
            let kinematics = Kinematics::new(&robot);
            let (rho, nu) = (robot.fluid().density_kg_m3, robot.fluid().kinematic_viscosity_m2_s);
            let circulation = Circulation { omega_body: angular, lag: None };
            for (surface, k) in robot.surfaces().iter().zip(&kinematics.surfaces) {
                let k = ElementKinematics {
                    velocity_m_s: fin_velocity,
                    angular_velocity_rad_s: fin_omega,
                    stroke_time_s: stroke,
                    ..*k
                };
                let c = ElementConstants::of_surface(surface, rho, nu);
                let fast = model.blade_elements::<true>(surface, &c, &k, &body, circulation, 0.8);
                let slow = model.blade_elements_reference::<true>(surface, &c, &k, &body, circulation, 0.8);
                for (a, b) in fast.iter().zip(&slow) {
                    prop_assert!(close(a, b), "{:?}: {a:?} against {b:?}", surface.role);
                }
                let fast = model.blade_elements::<false>(surface, &c, &k, &body, circulation, 0.8);
                let slow = model.blade_elements_reference::<false>(surface, &c, &k, &body, circulation, 0.8);
                prop_assert!(close(&fast[0], &slow[0]), "total: {:?} against {:?}", fast[0], slow[0]);
            }
        }
    }
}
