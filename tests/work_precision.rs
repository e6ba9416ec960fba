//! Work-precision ladders: the observed order of each fixed-step integrator, a user's
//! integrator on the same ladder, and the adaptive method's error against its tolerance.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use tursiops::hydro::ModelSpec;
use tursiops::work_precision::{Ladder, WorkPrecision, observed_order};
use tursiops::{GaitParams, Pattern, Simulation};

#[path = "../examples/custom_integrator.rs"]
mod example;

/// Lighthill's elongated-body theory at the fluke with slender-body theory's virtual mass,
/// Taylor's resistive drag on the fins, body and head (quadratic laws, smooth once the
/// robot swims), and hydrostatics. Not the shipped `models/lighthill-slender.toml`: its
/// shared hull's laws (the drag law's `|u|^0.6 u` along the axis, the body lift's
/// `|u| v`) are rougher from rest, and the 3/8 rule's observed order drops to 2.5 on it.
const LIGHTHILL: &str = r#"
name = "lighthill-resistive"
description = "Lighthill at the fluke, resistive drag elsewhere"

[[component]]
type = "lighthill"
virtual_mass = "slender-body"
virtual_mass_scale = 1.0

[[component]]
type = "resistive"
fin_normal_drag_coefficient = 1.28
fin_tangential_drag_coefficient = 0.02
body_cross_flow_coefficient = 1.2
body_axial_friction_coefficient = 0.004
strips = 20
include_caudal = false

[[component]]
type = "hydrostatics"
"#;

/// The dolphin under [`LIGHTHILL`], swimming `pattern` for 20 s (Pattern IV: pectoral
/// fins at 1 Hz, head at 30 deg).
///
/// A fixed-step method's observed order is that of the roughest term of the right-hand
/// side it crosses: the quasi-steady model's stroke-restarting Wagner factor and its
/// `|u| u` laws hold RK4 near 1, and in a turn the hull strips' `|v| v` cross-flow drag,
/// whose second derivative jumps where a strip's cross-flow changes sign twice a beat,
/// holds it near 3 (docs/MODEL.md). Swimming straight under this model the forces are
/// smooth along the motion, and the orders are the methods' own.
fn lighthill_case(pattern: Pattern) -> Result<Simulation, tursiops::Error> {
    let sim = Simulation::dolphin()?;
    let spec = ModelSpec::from_toml(LIGHTHILL, std::path::Path::new("lighthill-resistive.toml"))?;
    let model = spec.build(sim.robot())?;
    let head = if pattern == Pattern::HeadAndFins {
        30f64
    } else {
        0.0
    };
    Ok(sim
        .model(Box::new(model))
        .gait(GaitParams {
            pattern,
            pectoral_frequency_hz: 1.0,
            head_offset_rad: head.to_radians(),
            ..GaitParams::default()
        })
        .duration_s(20.0))
}

fn swimming() -> Result<Simulation, tursiops::Error> {
    lighthill_case(Pattern::Straight)
}

fn turning() -> Result<Simulation, tursiops::Error> {
    lighthill_case(Pattern::HeadAndFins)
}

#[test]
fn fixed_step_orders_are_four_for_rk4_and_one_for_euler_on_the_swimming_dolphin() {
    let wp = WorkPrecision::new(&swimming).unwrap();
    let rk4 = wp.ladder(&Ladder::rk4(&[0.04, 0.02, 0.01, 0.005])).unwrap();
    let euler = wp
        .ladder(&Ladder::euler(&[0.004, 0.002, 0.001, 0.0005]))
        .unwrap();
    let o4 = observed_order(&rk4).unwrap();
    let o1 = observed_order(&euler).unwrap();
    assert!((3.5..4.5).contains(&o4), "RK4 order {o4}: {rk4:?}");
    assert!((0.8..1.2).contains(&o1), "Euler order {o1}: {euler:?}");
    for r in rk4.iter().chain(&euler) {
        assert_eq!(
            r.evaluations,
            r.steps as u64 * if r.integrator == "rk4" { 4 } else { 1 }
        );
    }
}

#[test]
fn dormand_prince_error_falls_as_its_tolerance_falls() {
    // Turning, where the step the tolerance sets is below the gait's resolution limit.
    let wp = WorkPrecision::new(&turning).unwrap();
    let rows = wp.ladder(&Ladder::dopri5(&[1e-4, 1e-6, 1e-8])).unwrap();
    assert!(
        rows[2].position_error_m < rows[0].position_error_m,
        "{rows:?}"
    );
    assert!(rows[2].evaluations > rows[0].evaluations, "{rows:?}");
}

/// The example's user-written 3/8-rule method, through the public API only, converges
/// with the order of the classical RK4 it is a sibling of.
#[test]
fn a_user_integrator_joins_the_ladder_with_its_order() {
    // On the turning case: swimming straight, the 3/8 rule's errors are small and
    // erratic between rungs (slopes 7.4, 2.1 and 3.3 over dt 0.04-0.005 s).
    let (custom, rk4) = example::ladders(&turning, &[0.005, 0.0025, 0.00125, 0.000625]).unwrap();
    assert_eq!(custom.len(), 4);
    assert!(custom.iter().all(|r| r.integrator == "rk-3/8"));
    let (oc, o4) = (
        observed_order(&custom).unwrap(),
        observed_order(&rk4).unwrap(),
    );
    assert!(
        (3.3..4.7).contains(&oc),
        "3/8 rule {oc}, RK4 {o4}: {custom:?}"
    );
    assert!((oc - o4).abs() < 0.5, "3/8 rule {oc}, RK4 {o4}");
    assert_eq!(custom[0].evaluations, 4 * custom[0].steps as u64);
}
