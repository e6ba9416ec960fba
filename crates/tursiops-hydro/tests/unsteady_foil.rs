//! Unsteady thin-aerofoil theory against Garrick's closed forms (NACA Report 567, 1936):
//! the cycle-mean thrust of a heaving foil and of a pitching foil at small amplitude, and
//! the lift's quasi-steady limit as the reduced frequency goes to zero.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::f64::consts::{PI, TAU};

use tursiops_hydro::unsteady_foil::theodorsen;
use tursiops_hydro::{BodyState, ForceInput, ForceModel, UnsteadyFoil};
use tursiops_robot::{ElementKinematics, Kinematics, Robot, SurfaceRole, Vec3};

const RHO: f64 = 1000.0;

/// The dolphin, whose fluke's kinematics each test replaces by its own.
struct Rig {
    robot: Robot,
    fluke: usize,
}

impl Rig {
    fn new() -> Rig {
        let robot = Robot::dolphin().unwrap();
        let fluke = robot
            .surfaces()
            .iter()
            .position(|s| s.role == SurfaceRole::Caudal)
            .unwrap();
        Rig { robot, fluke }
    }

    fn half_chord(&self) -> f64 {
        0.5 * self.robot.surfaces()[self.fluke].chord_m
    }

    fn span(&self) -> f64 {
        let s = &self.robot.surfaces()[self.fluke];
        s.area_m2 / s.chord_m
    }

    /// The cycle means of the force, and the largest normal (z) force, over one period
    /// sampled at `n` points.
    fn cycle(
        &self,
        model: &UnsteadyFoil,
        u: f64,
        f: f64,
        n: usize,
        element: impl Fn(f64) -> ElementKinematics,
    ) -> (Vec3, f64) {
        let mut kin = Kinematics::new(&self.robot);
        let body = BodyState {
            linear_velocity_m_s: Vec3::new(u, 0.0, 0.0),
            ..BodyState::default()
        };
        let mut mean = Vec3::zeros();
        let mut peak: f64 = 0.0;
        for i in 0..n {
            let t = i as f64 / (n as f64 * f);
            kin.surfaces[self.fluke] = element(t);
            let w = model.wrench(&ForceInput::new(&self.robot, &kin, &body, t));
            assert!(w.is_finite());
            mean += w.force / n as f64;
            peak = peak.max(w.force.z.abs());
        }
        (mean, peak)
    }
}

/// A fluke heaving `h0 sin(omega t)` normal to itself, chord along x.
fn heaving(h0: f64, f: f64) -> impl Fn(f64) -> ElementKinematics {
    move |t| {
        let w = TAU * f;
        ElementKinematics {
            position_m: Vec3::new(-0.5, 0.0, h0 * (w * t).sin()),
            velocity_m_s: Vec3::new(0.0, 0.0, h0 * w * (w * t).cos()),
            acceleration_m_s2: Vec3::new(0.0, 0.0, -h0 * w * w * (w * t).sin()),
            normal: Vec3::z(),
            span: Vec3::y(),
            chord: Vec3::x(),
            beat_frequency_hz: f,
            ..ElementKinematics::default()
        }
    }
}

/// A fluke pitching `alpha0 sin(omega t)` nose up about the point `pivot` metres ahead of
/// mid-chord (towards the leading edge).
fn pitching(alpha0: f64, f: f64, pivot: f64) -> impl Fn(f64) -> ElementKinematics {
    move |t| {
        let w = TAU * f;
        let (a, ad, add) = (
            alpha0 * (w * t).sin(),
            alpha0 * w * (w * t).cos(),
            -alpha0 * w * w * (w * t).sin(),
        );
        let e = Vec3::new(a.cos(), 0.0, a.sin());
        let n = Vec3::new(-a.sin(), 0.0, a.cos());
        let p = Vec3::new(-0.4, 0.0, 0.0);
        ElementKinematics {
            position_m: p - pivot * e,
            velocity_m_s: -pivot * ad * n,
            acceleration_m_s2: -pivot * (add * n - ad * ad * e),
            normal: n,
            span: Vec3::y(),
            chord: e,
            // Nose up about e x n = -y.
            angular_velocity_rad_s: Vec3::new(0.0, -ad, 0.0),
            angular_acceleration_rad_s2: Vec3::new(0.0, -add, 0.0),
            beat_frequency_hz: f,
            ..ElementKinematics::default()
        }
    }
}

/// Complex numbers for the closed forms.
#[derive(Clone, Copy)]
struct C(f64, f64);
impl C {
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn scale(self, s: f64) -> C {
        C(self.0 * s, self.1 * s)
    }
    fn norm2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
}

/// Pure heave: Garrick's mean thrust `pi rho b s omega^2 h0^2 (F^2 + G^2)`, all of it
/// leading-edge suction, at reduced frequencies from 0.09 to 4.7.
#[test]
fn heaving_foil_thrust_is_garricks() {
    let rig = Rig::new();
    let model = UnsteadyFoil::default();
    let (b, s) = (rig.half_chord(), rig.span());
    for (u, f) in [(1.0, 0.2), (0.5, 1.0), (0.25, 1.5), (0.1, 1.0)] {
        let h0 = 0.002;
        let w = TAU * f;
        let k = w * b / u;
        let (ff, gg) = theodorsen(k);
        let want = PI * RHO * b * s * w * w * h0 * h0 * (ff * ff + gg * gg);
        let (mean, _) = rig.cycle(&model, u, f, 4000, heaving(h0, f));
        assert!(
            (mean.x / want - 1.0).abs() < 0.02,
            "k = {k:.3}: thrust {} N, Garrick {want} N",
            mean.x
        );
        // The mean normal force of a symmetric stroke is zero.
        assert!(mean.z.abs() < 1e-9 * want.max(1e-12) + 1e-12, "{mean}");
    }
}

/// Pure pitch about mid-chord and about the leading edge: Garrick's mean thrust, his
/// leading-edge suction `2 pi rho b s <(C w34 + q b / 2)^2>` plus the streamwise
/// projection `-<N alpha>` of Theodorsen's normal force, in complex amplitudes.
#[test]
fn pitching_foil_thrust_is_garricks() {
    let rig = Rig::new();
    let model = UnsteadyFoil::default();
    let (b, s) = (rig.half_chord(), rig.span());
    let alpha0 = 1f64.to_radians();
    for (u, f, pivot) in [
        (0.5, 1.0, 0.0),
        (0.5, 1.0, b),
        (0.25, 2.0, b),
        (1.0, 0.5, -0.5 * b),
    ] {
        let w = TAU * f;
        let k = w * b / u;
        let (ff, gg) = theodorsen(k);
        let c = C(ff, gg);
        // alpha = Re[alpha_hat e^{i omega t}] with alpha_hat = -i alpha0.
        let alpha = C(0.0, -alpha0);
        let w34 = C(-u, -w * (pivot + 0.5 * b)).mul(alpha);
        let qc = c.mul(w34);
        let lead = qc.add(C(0.0, w * 0.5 * b).mul(alpha));
        let suction = 2.0 * PI * RHO * b * s * 0.5 * lead.norm2();
        let w_dot = C(w * w * pivot, -w * u).mul(alpha);
        let normal = qc
            .scale(-2.0 * PI * RHO * u * b * s)
            .add(w_dot.scale(-PI * RHO * b * b * s));
        // <N alpha> = 1/2 Re[N conj(alpha)].
        let n_alpha = 0.5 * (normal.0 * alpha.0 + normal.1 * alpha.1);
        let want = suction - n_alpha;
        let (mean, _) = rig.cycle(&model, u, f, 4000, pitching(alpha0, f, pivot));
        assert!(
            (mean.x / want - 1.0).abs() < 0.02,
            "k = {k:.3}, pivot {pivot}: thrust {} N, Garrick {want} N",
            mean.x
        );
    }
}

/// As the reduced frequency goes to zero, the normal force of a heaving foil tends to the
/// quasi-steady thin aerofoil's `2 pi rho U b s hdot` (lift slope 2 pi at incidence
/// hdot / U): the wake's lag and the apparent mass vanish.
#[test]
fn lift_tends_to_the_quasi_steady_value_as_k_goes_to_zero() {
    let rig = Rig::new();
    let model = UnsteadyFoil::default();
    let (b, s) = (rig.half_chord(), rig.span());
    let u = 1.0;
    let mut last = f64::INFINITY;
    for k in [0.3, 0.1, 0.01, 0.001] {
        let f = k * u / (TAU * b);
        let h0 = 1e-3 / (TAU * f); // a heave speed of 1 mm/s
        let (_, peak) = rig.cycle(&model, u, f, 2000, heaving(h0, f));
        let quasi_steady = 2.0 * PI * RHO * u * b * s * 1e-3;
        let gap = (peak / quasi_steady - 1.0).abs();
        assert!(gap < last, "k = {k}: {gap} after {last}");
        last = gap;
    }
    assert!(last < 0.01, "{last}");
}
