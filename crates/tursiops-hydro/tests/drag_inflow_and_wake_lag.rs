//! Two options of the quasi-steady fins, against values worked by hand on the dolphin's
//! left pectoral fin held level (normal +z, chord +x towards the leading edge, span +y):
//! the profile drag on the chordwise inflow (`drag_inflow = "chordwise"`, strip theory's
//! independence principle) and the wake's lag at the beat frequency
//! (`wagner_time = "theodorsen"`), which does not restart at a stroke reversal.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops_hydro::quasi_steady::{DragInflow, WagnerTime, drag_coefficient};
use tursiops_hydro::unsteady_foil::theodorsen;
use tursiops_hydro::{BodyState, ForceModel, QuasiSteady};
mod support;

use support::dolphin_at_rest;
use tursiops_robot::{Kinematics, Robot, Vec3};

const RHO: f64 = 1000.0;
const NU: f64 = 1.0e-6;
// robots/dolphin.hydro.toml: 0.02 m^2, 0.1 m chord, aspect ratio 2, Reynolds length 0.2 m.
const AREA: f64 = 0.02;
const CHORD: f64 = 0.1;
const AR: f64 = 2.0;
const RE_LENGTH: f64 = 0.2;

fn component(
    model: &QuasiSteady,
    robot: &Robot,
    k: &Kinematics,
    body: &BodyState,
    name: &str,
) -> Vec3 {
    support::component(model, robot, k, body, name).force
}

fn moving(v: Vec3) -> BodyState {
    BodyState {
        linear_velocity_m_s: v,
        ..BodyState::default()
    }
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).norm() <= 1e-12 * (1.0 + b.norm())
}

#[test]
fn chordwise_drag_ignores_sliding_along_the_span() {
    let (robot, k, left) = dolphin_at_rest();
    let full = QuasiSteady::default();
    let chordwise = QuasiSteady {
        drag_inflow: DragInflow::Chordwise,
        ..QuasiSteady::default()
    };
    assert_eq!(full.drag_inflow, DragInflow::Full);
    assert_eq!(k.surfaces[left].span, Vec3::new(0.0, 1.0, 0.0));
    // Sliding along the span: the full law drags, the chordwise law does not.
    let along = moving(Vec3::new(0.0, 0.2, 0.0));
    let drag = |m: &QuasiSteady, b: &BodyState| component(m, &robot, &k, b, "pectoral_left_drag");
    assert_eq!(drag(&chordwise, &along), Vec3::zeros());
    let v = Vec3::new(0.0, 0.2, 0.0);
    let want = v * -drag_coefficient(RHO, AREA, RE_LENGTH, NU, v.norm());
    assert!(
        close(drag(&full, &along), want),
        "{:?}",
        drag(&full, &along)
    );
    // Oblique: the chordwise law drags the chordwise part, with its own speed.
    let v = Vec3::new(0.3, 0.2, -0.05);
    let vc = Vec3::new(0.3, 0.0, -0.05);
    let got = drag(&chordwise, &moving(v));
    let want = vc * -drag_coefficient(RHO, AREA, RE_LENGTH, NU, vc.norm());
    assert!(close(got, want), "{got:?} vs {want:?}");
    // Within the chord plane the two agree.
    assert!(close(
        drag(&full, &moving(vc)),
        drag(&chordwise, &moving(vc))
    ));
}

/// The plate law's force on the fin moving forward at `u_t` and down at `-u_n` while its
/// normal velocity changes at `rate`, beating at 1 Hz: Theodorsen's `C(k)` on the
/// circulatory part, `k = omega b / |u_t|`.
#[test]
fn the_wake_lag_is_theodorsens_function_at_the_beat_frequency() {
    let (robot, mut k, left) = dolphin_at_rest();
    let (ut, un, rate) = (0.3, -0.03, 0.4);
    let e = &mut k.surfaces[left];
    e.beat_frequency_hz = 1.0;
    e.acceleration_m_s2 = e.normal * rate;
    let (n, t) = (e.normal, e.chord);
    assert_eq!(t, Vec3::new(1.0, 0.0, 0.0));
    let lagged = QuasiSteady {
        wagner_time: WagnerTime::Theodorsen,
        ..QuasiSteady::default()
    };
    assert!(lagged.uses_accelerations());
    let body = moving(Vec3::new(ut, 0.0, un));
    let got = component(&lagged, &robot, &k, &body, "pectoral_left_lift");
    let omega = std::f64::consts::TAU;
    let (f, g) = theodorsen(omega * CHORD / 2.0 / ut);
    let slope = std::f64::consts::TAU * AR / (AR + 2.0);
    let q = 0.5 * RHO * AREA;
    let circulatory = f * un + g / omega * rate;
    let normal = -q * (slope * ut * circulatory + lagged.normal_force_coefficient * un.abs() * un);
    let u2 = ut * ut + un * un;
    let suction = q * lagged.leading_edge_suction * slope * un * un * (ut * ut / u2);
    let want = n * normal + t * suction;
    assert!(close(got, want), "{got:?} vs {want:?}");
    // The lag is no restart: the time since the stroke began does not matter, while the
    // Wagner factor of eq. 20 halves the circulation at a reversal.
    let semichords = QuasiSteady::default();
    let at = |m: &QuasiSteady, stroke: f64| {
        let mut k = k.clone();
        k.surfaces[left].stroke_time_s = stroke;
        component(m, &robot, &k, &body, "pectoral_left_lift")
    };
    assert_eq!(at(&lagged, 0.0), at(&lagged, 10.0));
    assert!((at(&semichords, 0.0) - at(&semichords, 10.0)).norm() > 1e-3 * want.norm());
    // A fin that does not beat sees no lag: the force of the quasi-steady plate.
    k.surfaces[left].beat_frequency_hz = 0.0;
    let still = component(&lagged, &robot, &k, &body, "pectoral_left_lift");
    let off = QuasiSteady {
        wagner_time: WagnerTime::Off,
        ..QuasiSteady::default()
    };
    assert!(close(
        still,
        component(&off, &robot, &k, &body, "pectoral_left_lift")
    ));
}
