//! The pectoral fins' added mass in the quasi-steady model (`fin_added_mass = true`): the
//! apparent-mass force `-m_a dw/dt` of a rectangular plate (DNV-RP-C205 Table A-2) and its
//! couples, against values worked by hand on the dolphin's left pectoral fin.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops_hydro::lighthill::{plate_added_mass_coefficient, plate_added_mass_kg};
use tursiops_hydro::{BodyState, ForceInput, ForceModel, QuasiSteady, Wrench};
mod support;

use support::dolphin_at_rest;
use tursiops_robot::{Kinematics, Robot, Vec3};

const RHO: f64 = 1000.0;
// The pectoral fin of robots/dolphin.hydro.toml: 0.1 m chord, 0.02 m^2, so a 0.2 m span.
const CHORD: f64 = 0.1;
const SPAN: f64 = 0.2;

fn on() -> QuasiSteady {
    QuasiSteady {
        fin_added_mass: true,
        ..QuasiSteady::default()
    }
}

/// Every component of `model` by name.
fn components(
    model: &QuasiSteady,
    robot: &Robot,
    k: &Kinematics,
    body: &BodyState,
) -> Vec<(String, Wrench)> {
    let mut out = Vec::new();
    model.for_each_component(&ForceInput::new(robot, k, body, 0.0), &mut |name, w| {
        out.push((name.to_owned(), w));
    });
    out
}

fn component(all: &[(String, Wrench)], name: &str) -> Option<Wrench> {
    all.iter().find(|(n, _)| n == name).map(|(_, w)| *w)
}

fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + b.norm())
}

#[test]
fn the_plate_added_mass_is_dnvs_rectangle() {
    let strip = RHO * std::f64::consts::PI * (CHORD / 2.0).powi(2) * SPAN;
    let m = plate_added_mass_kg(CHORD, SPAN, RHO);
    assert!(
        (m - 0.757 * strip).abs() < 1e-12 * strip,
        "{m} vs {}",
        0.757 * strip
    );
    // A long strip tends to the two-dimensional section, a square to 0.579 of it.
    let long = plate_added_mass_kg(CHORD, 1000.0 * CHORD, RHO);
    let long_strip = RHO * std::f64::consts::PI * (CHORD / 2.0).powi(2) * 1000.0 * CHORD;
    assert!((long / long_strip - 1.0).abs() < 1e-9);
    assert_eq!(plate_added_mass_coefficient(1.0), 0.579);
    assert_eq!(plate_added_mass_kg(0.0, SPAN, RHO), 0.0);
}

/// A level fin heaving: acceleration `a` along its normal relative to a body at rest
/// gives `-m_a a n` at the centroid and its moment `r x F`, and nothing else.
#[test]
fn a_heaving_fin_feels_minus_its_added_mass_times_its_acceleration() {
    let (robot, mut k, left) = dolphin_at_rest();
    let a = 3.0;
    let e = &mut k.surfaces[left];
    e.acceleration_m_s2 = e.normal * a;
    let (n, r) = (e.normal, e.position_m);
    let body = BodyState::default();
    let all = components(&on(), &robot, &k, &body);
    let got = component(&all, "pectoral_left_added_mass").expect("the component is named");
    let m = plate_added_mass_kg(CHORD, SPAN, RHO);
    let want = n * (-m * a);
    assert!(close(got.force, want, 1e-12), "{:?} vs {want:?}", got.force);
    assert!(close(got.torque, r.cross(&want), 1e-12), "{:?}", got.torque);
    // The right fin is still: its component is zero.
    let right = component(&all, "pectoral_right_added_mass").unwrap();
    assert_eq!(right.force, Vec3::zeros());
    assert_eq!(right.torque, Vec3::zeros());
}

/// The left fin's added-mass wrench when the body is at rest and the fin turns with
/// angular acceleration `axis(chord, normal) * rate` about its centroid, with the axis.
fn turning_fin(axis: fn(Vec3, Vec3) -> Vec3, rate: f64) -> (Wrench, Vec3) {
    let (robot, mut k, left) = dolphin_at_rest();
    let e = &mut k.surfaces[left];
    let axis = axis(e.chord, e.normal);
    e.angular_acceleration_rad_s2 = axis * rate;
    let all = components(&on(), &robot, &k, &BodyState::default());
    (component(&all, "pectoral_left_added_mass").unwrap(), axis)
}

/// A rotation about the chord accelerating at `p_dot`: the normal velocity grows
/// linearly along the span, and the strips' apparent-mass forces add a couple
/// `-m_a (s^2 / 12) p_dot` about the chord; the centroid does not move.
#[test]
fn a_fin_accelerating_about_its_chord_feels_the_spanwise_couple() {
    let p_dot = 5.0;
    let (got, chord) = turning_fin(|chord, _| chord, p_dot);
    let m = plate_added_mass_kg(CHORD, SPAN, RHO);
    let want = chord * (-m * SPAN * SPAN * p_dot / 12.0);
    assert_eq!(got.force, Vec3::zeros());
    assert!(
        close(got.torque, want, 1e-12),
        "{:?} vs {want:?}",
        got.torque
    );
}

/// A pitch acceleration about the span at `q_dot`, no chordwise speed: Theodorsen's
/// `-m' b^2 q_dot / 8` per unit span, nose up, summed over the span.
#[test]
fn a_fin_pitching_about_its_centroid_feels_theodorsens_couple() {
    let q_dot = 4.0;
    let (got, pitch_axis) = turning_fin(|chord, normal| chord.cross(&normal), q_dot);
    let m = plate_added_mass_kg(CHORD, SPAN, RHO);
    let b = CHORD / 2.0;
    let want = pitch_axis * (-m * b * b * q_dot / 8.0);
    assert_eq!(got.force, Vec3::zeros());
    assert!(
        close(got.torque, want, 1e-12),
        "{:?} vs {want:?}",
        got.torque
    );
}

/// Off (the default), there is no added-mass component and the model does not ask for
/// accelerations; on, the components still add up to the total, the added mass is zero
/// for a fin that does not accelerate, and the model asks for accelerations.
#[test]
fn off_by_default_and_the_components_add_up_when_on() {
    let (robot, mut k, left) = dolphin_at_rest();
    let off = QuasiSteady::default();
    assert!(!off.uses_accelerations());
    assert!(on().uses_accelerations());
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.02, 0.0),
        ..BodyState::default()
    };
    let all = components(&off, &robot, &k, &body);
    assert!(all.iter().all(|(n, _)| !n.ends_with("added_mass")));
    // Steady straight motion, no fin acceleration: the added mass is zero.
    let all = components(&on(), &robot, &k, &body);
    let still = component(&all, "pectoral_left_added_mass").unwrap();
    assert_eq!(still.force, Vec3::zeros());
    // A fin accelerating and turning while the body swims and yaws.
    let e = &mut k.surfaces[left];
    e.velocity_m_s = Vec3::new(0.1, -0.2, 0.3);
    e.acceleration_m_s2 = Vec3::new(-1.0, 2.0, 0.5);
    e.angular_velocity_rad_s = Vec3::new(0.3, 0.0, 2.0);
    e.angular_acceleration_rad_s2 = Vec3::new(1.0, -3.0, 2.0);
    let body = BodyState {
        linear_velocity_m_s: Vec3::new(0.3, 0.02, 0.0),
        angular_velocity_rad_s: Vec3::new(0.0, 0.0, 0.2),
        ..BodyState::default()
    };
    let model = on();
    let all = components(&model, &robot, &k, &body);
    let mut sum = Wrench::zero();
    for (_, w) in &all {
        sum += *w;
    }
    let total = model.wrench(&ForceInput::new(&robot, &k, &body, 0.0));
    assert!(close(sum.force, total.force, 1e-12));
    assert!(close(sum.torque, total.torque, 1e-12));
    let added = component(&all, "pectoral_left_added_mass").unwrap();
    assert!(added.force.norm() > 0.0 && added.force.iter().all(|x| x.is_finite()));
}
